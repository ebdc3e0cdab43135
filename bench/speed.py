#!/usr/bin/env python3
"""Whole-process speed of glint against other ways of turning a mesh into a PNG on this machine (issue 11.5).

A benchmark, never a pass/fail test. Each measurement is one process from exec to exit: wall time and peak RSS
(ru_maxrss from wait4); R timed runs after a warm-up run (shader caches), median and min-max. Tools:
  glint     glint render MESH -W W -H H --msaa 4 -o out.png           (4x MSAA, RGBA32F, PNG at zlib level 1)
  floor     the floor probe (/work/shared/tools/floor-probe, built into --cache): `floor_probe 4 1 1`, its own
            12-triangle cube at a fixed 800x600, so it has only that cell
  floor1    the same without anti-aliasing, `floor_probe 1 1 1`: the bar of issue 11.1
  f3d       f3d --dry-run --quiet --bg-color=0,0,0 --resolution=W,H --output=out.png MESH, under one Xvfb started
            (untimed) for the whole run; F3D's own anti-aliasing defaults (1.3.1 has no MSAA option)
  moderngl  /usr/bin/python3 speed.py --moderngl-worker MESH W H out.png: moderngl on EGL, 4x MSAA RGBA32F,
            resolve, float readback, exact sRGB in numpy, Pillow PNG at compress_level=1
  povray    povray +Iscene.pov +Oout.png +WW +HH +FN -D +A0.3 +R2: ray traced, adaptive 2x2 (4 samples) where
            neighbours differ, the nearest to 4x MSAA; the glTF -> mesh2 text conversion is untimed and cached,
            POV-Ray's parse of it is timed
Cells: triangles {12, 100k, 1M} at 800x600 and pixels {800x600, 1920x1080, 3840x2160} at 12 triangles; 12 is a
cube written here, 100k and 1M are bench/make_large_gltf.py grids (100,352 and 1,002,528 triangles).
Framing: glint auto-frames (bounding sphere, 50 degree vertical FOV, down -Z); the moderngl and POV-Ray scenes copy
that camera with a headlight; F3D frames the file its own way. Shading differs: this compares the cost of an image,
not the images (the first cell's image of each tool is kept as OUT/image-TOOL.png for a look).

Writes OUT/speed.csv, OUT/speed.png (time against triangles and against pixels, one line per tool) and OUT/speed.md
(machine and table, also printed). A tool that is missing is skipped with a note.
Usage: /usr/bin/python3 bench/speed.py [--repeat 5] [--out speed-results]
         [--tools glint,floor,floor1,f3d,moderngl,povray]
         [--triangles 12,100k,1M] [--sizes 800x600,1920x1080,3840x2160] [--timeout 120] [--smoke]
--smoke (CI): one run per tool of the smallest cell, no warm-up.
"""
import argparse
import csv
import json
import math
import os
import platform
import shutil
import signal
import statistics
import struct
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = ["glint", "floor", "floor1", "f3d", "moderngl", "povray"]
NOTES = {"floor": "its own cube, fixed 800x600", "floor1": "its own cube, no MSAA",
         "f3d": "own framing and AA; Xvfb untimed",
         "povray": "ray traced, AA 0.3 2x2; mesh2 conversion untimed"}


# ---- meshes -------------------------------------------------------------------------------------------------------

def write_cube_glb(path):
    """A unit cube, 12 triangles, 24 vertices with flat normals, turned so three faces face the -Z viewer."""
    import numpy as np
    c, s, ay, ax = math.cos, math.sin, math.radians(35), math.radians(25)
    turn = np.array([[1, 0, 0], [0, c(ax), -s(ax)], [0, s(ax), c(ax)]]) @ \
        np.array([[c(ay), 0, s(ay)], [0, 1, 0], [-s(ay), 0, c(ay)]])
    normals = np.vstack([np.eye(3), -np.eye(3)])
    quads = []
    for n in normals:
        u = np.roll(abs(n), 1)
        w = np.cross(n, u)  # u x w = n: counter-clockwise seen from outside
        quads += [0.5 * (n + a * u + b * w) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    positions = np.array(quads) @ turn.T
    pos = positions.astype("<f4").tobytes()
    nor = np.repeat(normals @ turn.T, 4, axis=0).astype("<f4").tobytes()
    ind = (np.arange(6)[:, None] * 4 + [0, 1, 2, 0, 2, 3]).astype("<u4").tobytes()
    binary = pos + nor + ind
    doc = {"asset": {"version": "2.0", "generator": "glint bench/speed.py"},
           "buffers": [{"byteLength": len(binary)}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
                           {"buffer": 0, "byteOffset": len(pos), "byteLength": len(nor), "target": 34962},
                           {"buffer": 0, "byteOffset": len(pos) + len(nor), "byteLength": len(ind), "target": 34963}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": 24, "type": "VEC3",
                          "min": positions.min(axis=0).tolist(), "max": positions.max(axis=0).tolist()},
                         {"bufferView": 1, "componentType": 5126, "count": 24, "type": "VEC3"},
                         {"bufferView": 2, "componentType": 5125, "count": 36, "type": "SCALAR"}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
           "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def read_glb(path):
    """Positions, normals and u32 indices of the default scene's first mesh; only what this script and
    make_large_gltf.py write (tightly packed, no node transforms)."""
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    jlen = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jlen])
    bin_start = 20 + jlen + 8

    def accessor(i, dtype, width):
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        offset = bin_start + view.get("byteOffset", 0) + a.get("byteOffset", 0)
        return np.frombuffer(data, dtype, a["count"] * width, offset).reshape(-1, width)
    node = doc["nodes"][doc["scenes"][doc.get("scene", 0)]["nodes"][0]]
    prim = doc["meshes"][node["mesh"]]["primitives"][0]
    return (accessor(prim["attributes"]["POSITION"], "<f4", 3), accessor(prim["attributes"]["NORMAL"], "<f4", 3),
            accessor(prim["indices"], "<u4", 1).ravel())


def auto_camera(positions, width, height):
    """glint's auto-framing (renderer/loaders/gltf/cameras_lights.cpp): eye on +Z of the bounds' centre, at the
    distance where the bounding sphere fits both fields of view of a 50 degree vertical FOV."""
    lo, hi = positions.min(axis=0).astype(float), positions.max(axis=0).astype(float)
    center, radius = (lo + hi) / 2, max(float(((hi - lo) ** 2).sum()) ** 0.5 / 2, 1e-6)
    half_y = math.radians(25)
    half_x = math.atan(math.tan(half_y) * width / height)
    distance = radius / math.sin(min(half_x, half_y))
    return center, radius, distance, half_x, half_y


def mesh_path(cache, triangles):
    path = os.path.join(cache, f"mesh-{triangles}.glb")
    if not os.path.exists(path):
        if triangles == 12:
            write_cube_glb(path)
        else:
            n = math.ceil(math.sqrt(triangles / 2))  # 100k -> 224 (100,352), 1M -> 708
            subprocess.run([sys.executable, os.path.join(HERE, "make_large_gltf.py"), path + ".tmp", str(n)],
                           check=True, stdout=subprocess.DEVNULL)
            os.replace(path + ".tmp", path)
    return path


def pov_scene(cache, glb, width, height):
    """mesh2 include per mesh, a small camera file per size; POV-Ray is left-handed, so z is negated."""
    import numpy as np
    p, n, idx = read_glb(glb)
    base = os.path.splitext(os.path.basename(glb))[0]
    inc = os.path.join(cache, base + ".inc")
    if not os.path.exists(inc):
        flip = np.array([1, 1, -1], "f4")
        with open(inc + ".tmp", "w") as f:
            for name, rows in (("vertex_vectors", p * flip), ("normal_vectors", n * flip)):
                f.write(f"{name} {{ {len(rows)},\n")
                np.savetxt(f, rows, fmt="<%.7g,%.7g,%.7g>", delimiter="", newline=",\n")
                f.write("}\n")
            f.write(f"face_indices {{ {len(idx) // 3},\n")
            np.savetxt(f, idx.reshape(-1, 3), fmt="<%d,%d,%d>", newline=",\n")
            f.write("}\n")
        os.replace(inc + ".tmp", inc)
    center, _, distance, half_x, _ = auto_camera(p, width, height)
    cx, cy, cz = center
    pov = os.path.join(cache, f"{base}-{width}x{height}.pov")
    with open(pov, "w") as f:
        f.write(f"""#version 3.7;
global_settings {{ assumed_gamma 1.0 }}
background {{ rgb 0 }}
camera {{ perspective location <{cx},{cy},{-(cz + distance)}> look_at <{cx},{cy},{-cz}>
         right x*{width / height} up y angle {math.degrees(2 * half_x)} }}
light_source {{ <{cx},{cy},{-(cz + distance)}> rgb 1 }}
mesh2 {{ #include "{os.path.basename(inc)}"
        texture {{ pigment {{ rgb 0.8 }} finish {{ ambient 0 diffuse 1 specular 0.2 }} }} }}
""")
    return os.path.basename(pov)


# ---- the moderngl worker (a process of its own, timed like the others) ----------------------------------------------

def moderngl_worker(glb, width, height, out):
    import moderngl
    import numpy as np
    from PIL import Image
    p, n, idx = read_glb(glb)
    center, radius, distance, _, half_y = auto_camera(p, width, height)
    eye = center + np.array([0, 0, distance])
    near, far = max(distance - radius, distance * 1e-3) * 0.9, (distance + radius) * 1.1
    f = 1 / math.tan(half_y)
    proj = np.array([[f * height / width, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)], [0, 0, -1, 0]])
    view = np.eye(4)
    view[:3, 3] = -eye
    ctx = moderngl.create_standalone_context(backend="egl")
    prog = ctx.program(
        vertex_shader="#version 330\nin vec3 p; in vec3 n; uniform mat4 mvp; uniform vec3 eye; out vec3 vn, vd;"
                      "void main(){ vn = n; vd = eye - p; gl_Position = mvp * vec4(p, 1); }",
        fragment_shader="#version 330\nin vec3 vn, vd; out vec4 o; void main(){"
                        "vec3 N = normalize(vn), L = normalize(vd); float d = max(dot(N, L), 0.0);"
                        "o = vec4(vec3(0.8 * d + 0.2 * pow(d, 64.0)), 1); }")
    prog["mvp"].write((proj @ view).astype("f4").T.tobytes())
    prog["eye"].value = tuple(eye)
    vao = ctx.vertex_array(prog, [(ctx.buffer(p.tobytes()), "3f", "p"), (ctx.buffer(n.tobytes()), "3f", "n")],
                           ctx.buffer(idx.tobytes()), index_element_size=4)
    fbo = ctx.framebuffer(ctx.renderbuffer((width, height), 4, samples=4, dtype="f4"),
                          ctx.depth_renderbuffer((width, height), samples=4))
    resolved = ctx.framebuffer(ctx.renderbuffer((width, height), 4, dtype="f4"))
    fbo.use()
    fbo.clear(0, 0, 0, 1)
    ctx.enable(moderngl.DEPTH_TEST)
    vao.render()
    ctx.copy_framebuffer(resolved, fbo)
    px = np.frombuffer(resolved.read(components=3, dtype="f4"), "f4").reshape(height, width, 3)
    c = np.clip(px, 0, 1)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    Image.fromarray((s * 255 + 0.5).astype(np.uint8)[::-1]).save(out, compress_level=1)


# ---- timing -------------------------------------------------------------------------------------------------------

def run_once(command, cwd, env, timeout, image):
    """(wall seconds, peak RSS MiB, error or None). wait4 gives the child's own peak RSS, not ours."""
    if os.path.exists(image):
        os.remove(image)
    log = open(os.path.join(cwd, "last.log"), "w+")
    start = time.perf_counter()
    proc = subprocess.Popen(command, cwd=cwd, env=env, stdout=log, stderr=log, start_new_session=True)
    fired = []

    def kill():
        fired.append(1)
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the group, so a tool's own children go too
        except ProcessLookupError:  # it exited just now
            pass
    timer = threading.Timer(timeout, kill)
    timer.start()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    log.seek(0)
    tail = " ".join(log.read().split())[-200:]
    log.close()
    if fired and wall >= timeout:
        return wall, None, f"timeout (> {timeout:g} s)"
    if proc.returncode != 0 or not os.path.exists(image):
        return wall, None, f"failed (exit {proc.returncode}): {tail}"
    return wall, usage.ru_maxrss / 1024, None


def start_xvfb(width, height):
    """One X server for the whole run, so F3D's timings do not include it; -displayfd picks a free display."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", f"{width}x{height}x24",
                             "-nolisten", "tcp"], pass_fds=[write_fd], stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        display = f.readline().strip()
    if not display:
        proc.kill()
        return None, None
    return proc, ":" + display


def first_line(command, needle):
    """The first output line of COMMAND containing NEEDLE (a version), or None when it fails or cannot run."""
    try:
        out = subprocess.run(command, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    lines = (out.stdout + out.stderr).splitlines()
    return next((l.strip() for l in lines if needle in l), None) if out.returncode == 0 else None


def find_tools(args, work):
    """{tool: version string} for the tools that can run here; the floor probe is built on first use."""
    glint = os.path.abspath(args.glint)
    floor = args.floor_probe or os.path.join(work, "floor_probe")
    build = os.path.join(args.floor_probe_src, "build.sh")
    if not args.floor_probe and not os.path.exists(floor) and os.path.exists(build):
        subprocess.run(["sh", build, floor], stdout=subprocess.DEVNULL)
    found = {"glint": first_line([glint, "--version"], "glint"),
             "floor": os.access(floor, os.X_OK) and "floor probe",
             "floor1": os.access(floor, os.X_OK) and "floor probe without MSAA",
             "f3d": shutil.which("Xvfb") and first_line(["f3d", "--version"], "f3d"),
             "moderngl": first_line(["/usr/bin/python3", "-c", "import moderngl, numpy, PIL; "
                                     "print('moderngl', moderngl.__version__)"], "moderngl"),
             "povray": first_line(["povray", "--version"], "POV-Ray")}
    return {t: v for t, v in found.items() if v}, glint, os.path.abspath(floor)


def machine_lines(glint, work):
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    mem = next((int(l.split()[1]) for l in open("/proc/meminfo") if l.startswith("MemTotal")), 0) / 2 ** 20
    osname = next((l.split("=", 1)[1].strip().strip('"') for l in open("/etc/os-release")
                   if l.startswith("PRETTY_NAME")), platform.system())
    try:
        out = subprocess.run([glint, "render", "--json", "-o", os.path.join(work, "info.png")],
                             capture_output=True, text=True, timeout=60).stdout
        gl = json.loads(out)["gl"]
        gl = f'{gl["renderer"]}, OpenGL {gl["version"]}'
    except (OSError, subprocess.SubprocessError, ValueError, KeyError):
        gl = "?"
    return [f"Machine: {cpu}, {os.cpu_count()} cores, {mem:.0f} GiB, {osname}, Linux {platform.release()}",
            f"GL: {gl}; load average at start {os.getloadavg()[0]:.2f} (other work skews the times)"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--moderngl-worker", nargs=4, metavar=("GLB", "W", "H", "OUT"), help=argparse.SUPPRESS)
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per tool and cell [5]")
    ap.add_argument("--warmup", type=int, default=1, help="untimed runs before them (shader caches) [1]")
    ap.add_argument("--tools", default=",".join(TOOLS), help="comma-separated [all]")
    ap.add_argument("--triangles", default="12,100k,1M", help="at the smallest size [12,100k,1M]")
    ap.add_argument("--sizes", default="800x600,1920x1080,3840x2160", help="WxH,... at the fewest triangles")
    ap.add_argument("--timeout", type=float, default=120, help="seconds per process before it is killed [120]")
    ap.add_argument("--smoke", action="store_true", help="CI: 1 run of the smallest cell per tool, no warm-up")
    ap.add_argument("--out", default="speed-results", help="CSV, plot and table [./speed-results]")
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "glint-bench")
    ap.add_argument("--cache", default=cache, help="meshes, scenes, floor probe, scratch images [~/.cache/glint-bench]")
    ap.add_argument("--glint", default=os.path.join(HERE, "..", "build", "glint"), help="[build/glint]")
    ap.add_argument("--floor-probe", help="floor_probe binary [built from --floor-probe-src into --cache]")
    ap.add_argument("--floor-probe-src", default="/work/shared/tools/floor-probe")
    args = ap.parse_args()
    try:
        import numpy  # noqa: F401  (the mesh code needs it)
    except ImportError:
        # A pyenv or venv python3 first on PATH often lacks Debian's numpy/matplotlib/moderngl: use the system one.
        if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
        raise
    if args.moderngl_worker:
        glb, w, h, out = args.moderngl_worker
        return moderngl_worker(glb, int(w), int(h), out)

    triangles = sorted({int(float(t.lower().rstrip("km")) * {"k": 1e3, "m": 1e6}.get(t.lower()[-1], 1))
                        for t in args.triangles.split(",")})
    sizes = sorted({tuple(int(v) for v in s.lower().split("x")) for s in args.sizes.split(",")},
                   key=lambda s: s[0] * s[1])
    if args.smoke:
        triangles, sizes, args.repeat, args.warmup = triangles[:1], sizes[:1], 1, 0
    # Triangles scale at the smallest size, pixels at the fewest triangles; the corner cell is shared.
    cells = [(t, *sizes[0]) for t in triangles] + [(triangles[0], *s) for s in sizes[1:]]
    work = os.path.abspath(args.cache)
    os.makedirs(work, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)

    versions, glint, floor = find_tools(args, work)
    tools = []
    for tool in args.tools.split(","):
        if tool in versions:
            tools.append(tool)
        else:
            print(f"note: skipping {tool}: not installed or not runnable here", file=sys.stderr)
    header = machine_lines(glint, work) + ["Tools: " + ", ".join(versions[t] for t in tools),
                                           "Command: " + " ".join(["python3", "bench/speed.py"] + sys.argv[1:])]
    xvfb, env = None, dict(os.environ)
    if "f3d" in tools:
        xvfb, display = start_xvfb(max(s[0] for s in sizes), max(s[1] for s in sizes))
        if display:
            env["DISPLAY"] = display
        else:
            print("note: skipping f3d: Xvfb did not start", file=sys.stderr)
            tools.remove("f3d")

    def command(tool, glb, w, h, image):
        if tool == "glint":
            return [glint, "render", glb, "-W", str(w), "-H", str(h), "--msaa", "4", "-o", image]
        if tool in ("floor", "floor1"):
            return [floor, "4" if tool == "floor" else "1", "1", "1"]
        if tool == "f3d":
            return ["f3d", "--dry-run", "--quiet", "--bg-color=0,0,0", f"--resolution={w},{h}", f"--output={image}",
                    glb]
        if tool == "moderngl":
            return ["/usr/bin/python3", os.path.abspath(__file__), "--moderngl-worker", glb, str(w), str(h), image]
        # Relative paths: POV-Ray's default I/O security lets it write only below its working folder and /tmp.
        return ["povray", "+I" + pov_scene(work, glb, w, h), "+O" + os.path.basename(image), f"+W{w}", f"+H{h}",
                "+FN", "-D", "+A0.3", "+R2"]

    rows = []
    try:
        for t, w, h in cells:
            glb = mesh_path(work, t)
            actual = len(read_glb(glb)[2]) // 3
            for tool in tools:
                if tool.startswith("floor") and (actual, w, h) != (12, 800, 600):
                    continue  # the probe draws only its own cube at 800x600
                image = os.path.join(work, "floor.png" if tool.startswith("floor") else f"out-{tool}.png")
                argv = command(tool, glb, w, h, image)
                times, rss, note = [], [], NOTES.get(tool, "")
                print(f"{tool:9} {actual:>9} triangles {w}x{h} ...", end=" ", flush=True, file=sys.stderr)
                for i in range(args.warmup + args.repeat):
                    wall, peak, error = run_once(argv, work, env, args.timeout, image)
                    if error:
                        note = error
                        break
                    if i >= args.warmup:
                        times.append(wall)
                        rss.append(peak)
                print(f"{statistics.median(times):.3f} s" if times else note, file=sys.stderr)
                if times and (t, w, h) == cells[0]:
                    shutil.copy(image, os.path.join(args.out, f"image-{tool}.png"))
                rows.append({"tool": tool, "triangles": actual, "width": w, "height": h, "repeats": len(times),
                             "median_s": statistics.median(times) if times else None,
                             "min_s": min(times, default=None), "max_s": max(times, default=None),
                             "median_rss_mib": statistics.median(rss) if rss else None, "note": note})
    finally:
        if xvfb:
            xvfb.terminate()
            xvfb.wait()
    report(rows, header, args, sizes[0])


def report(rows, header, args, base_size):
    glint_time = {(r["triangles"], r["width"], r["height"]): r["median_s"] for r in rows if r["tool"] == "glint"}
    for r in rows:
        base = glint_time.get((r["triangles"], r["width"], r["height"]))
        r["ratio_to_glint"] = r["median_s"] / base if r["median_s"] and base else None
    fields = ["tool", "triangles", "width", "height", "repeats", "median_s", "min_s", "max_s", "median_rss_mib",
              "ratio_to_glint", "note"]
    with open(os.path.join(args.out, "speed.csv"), "w", newline="") as f:
        out = csv.DictWriter(f, fields)
        out.writeheader()
        out.writerows({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows)

    def fmt(v, spec):
        return "—" if v is None else format(v, spec)
    table = [f"Median of {args.repeat} whole-process runs after {args.warmup} warm-up, wall from exec to exit; "
             "× glint = the tool's median / glint's in the same cell.", "",
             "| triangles | size | tool | median s | min–max s | peak RSS MiB | × glint | note |",
             "|---:|---|---|---:|---:|---:|---:|---|"]
    for r in rows:
        spread = f'{r["min_s"]:.3f}–{r["max_s"]:.3f}' if r["min_s"] is not None else "—"
        table.append(f'| {r["triangles"]:,} | {r["width"]}×{r["height"]} | {r["tool"]} | {fmt(r["median_s"], ".3f")} '
                     f'| {spread} | {fmt(r["median_rss_mib"], ".0f")} | {fmt(r["ratio_to_glint"], ".2f")} '
                     f'| {r["note"]} |')
    text = "\n".join(header + [""] + table)
    print(text)
    with open(os.path.join(args.out, "speed.md"), "w") as f:
        f.write(text + "\n")
    if rows:
        plot(rows, base_size, os.path.join(args.out, "speed.png"), header[0])
    print(f"\nwrote speed.csv, speed.md, speed.png and image-*.png in {os.path.abspath(args.out)}", file=sys.stderr)


def plot(rows, base_size, path, title):
    base_tris = min(r["triangles"] for r in rows)  # the pixel axis is at the fewest triangles
    try:
        import matplotlib
    except ImportError:
        print("note: no matplotlib, no plot", file=sys.stderr)
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    for tool in dict.fromkeys(r["tool"] for r in rows):
        mine = [r for r in rows if r["tool"] == tool and r["median_s"]]
        by_tris = sorted((r["triangles"], r["median_s"]) for r in mine if (r["width"], r["height"]) == base_size)
        by_pixels = sorted((r["width"] * r["height"] / 1e6, r["median_s"]) for r in mine
                           if r["triangles"] == base_tris)
        for axes, points in ((left, by_tris), (right, by_pixels)):
            if points:
                axes.plot(*zip(*points), marker="o", label=tool)
    left.set(xscale="log", yscale="log", xlabel=f"triangles (at {base_size[0]}×{base_size[1]})",
             ylabel="time to first image, s (median, whole process)")
    right.set(xscale="log", yscale="log", xlabel=f"pixels (at {base_tris} triangles)")
    sizes = sorted({(r["width"], r["height"]) for r in rows if r["triangles"] == base_tris}, key=lambda s: s[0] * s[1])
    right.set_xticks([w * h / 1e6 for w, h in sizes], [f"{w}×{h}" for w, h in sizes])
    right.xaxis.set_minor_locator(ticker.NullLocator())
    for axes in (left, right):
        # Log axes label only powers of ten; these times span less than two decades.
        axes.yaxis.set_major_locator(ticker.LogLocator(subs=(1, 2, 5)))
        axes.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        axes.yaxis.set_minor_formatter(ticker.NullFormatter())
        axes.grid(True, which="both", alpha=0.3)
        if axes.lines:
            axes.legend()
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
