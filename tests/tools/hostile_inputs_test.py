#!/usr/bin/env python3
"""Hostile files through the real binary (docs/robustness.md, "Bad and hostile files"; issue 28): each case is an input
an attacker would hand glint, and the exit code and message it must get. Every case here failed on fc9935d: a NUL that
escaped the working folder, a FIFO that hung, a read error called an internal error, a JSON document followed by
garbage that was accepted, a node chain that crashed, an error line that repeated a 10 MB string, raw bytes on
stderr.

Usage: hostile_inputs_test.py GLINT WORK [CHECK...]. Each check is a function below; none judges a time (the
subprocess timeouts only turn a hang into a failure instead of a stuck test).
"""
import json
import os
import subprocess
import sys

from script_checks import check, failures, fresh_folder

glint, work = sys.argv[1], sys.argv[2]
only = sys.argv[3:]
HANG = 60  # seconds after which a command counts as hung


def fresh(name):
    return fresh_folder(work, name)


def run(args, cwd=None, stdin=None):
    try:
        return subprocess.run([glint, *args], capture_output=True, cwd=cwd, input=stdin, timeout=HANG)
    except subprocess.TimeoutExpired:
        return None


def text(data):
    return data.decode("utf-8", "replace")


def scene_with_texture(folder, texture_file, name="scene.json"):
    scene = {
        "glint": 1,
        "image": {"width": 32, "height": 24},
        "camera": {"position": [0, 0, 5]},
        "textures": {"wood": {"file": texture_file}},
        "materials": {"m": {"texture": "wood"}},
        "meshes": {"cube": {"builtin": "cube"}},
        "instances": [{"mesh": "cube", "material": "m"}],
    }
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as out:
        json.dump(scene, out)
    return path


def plain_scene(folder, name="scene.json"):
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as out:
        json.dump({"glint": 1, "image": {"width": 16, "height": 12}, "camera": {"position": [0, 0, 5]}, "meshes": {"cube": {"builtin": "cube"}},
                   "materials": {"m": {}}, "instances": [{"mesh": "cube", "material": "m"}]}, out)
    return path


def nul_in_manifest_paths():
    """A NUL inside a manifest's path: checked as written, it would be opened cut at the NUL (outside the folder)."""
    top = fresh("nul")
    inside = os.path.join(top, "work")
    os.makedirs(inside)
    plain_scene(inside)
    plain_scene(top, "outside_scene.json")
    os.symlink(top, os.path.join(inside, "linkout"))
    cases = [
        ({"scene": "scene.json", "outputs": ["../escaped_nul.png\u0000/../work/z.png"]}, "/outputs/0"),
        ({"scene": "scene.json", "outputs": ["linkout/escaped_link.png\u0000/../../z3.png"]}, "/outputs/0"),
        ({"scene": "../outside_scene.json\u0000/../work/scene.json", "outputs": ["x.png"]}, "/scene"),
        ({"scene": "scene.json", "outputs": ["ok{index}.png\u0000"]}, "/outputs/0"),
    ]
    for job, pointer in cases:
        for extra in ([], ["--allow-external"]):
            with open(os.path.join(inside, "jobs.jsonl"), "w", encoding="utf-8") as out:
                out.write(json.dumps(job) + "\n")
            result = run(["batch", "jobs.jsonl", *extra], cwd=inside)
            err = text(result.stderr) if result else "hung"
            check(result is not None and result.returncode == 3, f"NUL {job} {extra}: exit {result and result.returncode}: {err}")
            check(f"jobs.jsonl:1: {pointer}: the path holds a NUL byte" in err, f"NUL {job} {extra}: message: {err}")
    # The scene loaders refuse one the same way: a JSON scene's file (also as a file: URL, which is not confined) and a
    # glTF URI once percent-decoded.
    for texture in ("wood.png\u0000/../../x.png", "file:///tmp/x.png\u0000"):
        scene = scene_with_texture(inside, texture, "nul_texture.json")
        result = run(["info", scene, "--allow-external"])
        err = text(result.stderr) if result else "hung"
        check(result is not None and result.returncode == 3 and
              "nul_texture.json: /textures/wood/file: the path holds a NUL byte" in err, f"NUL texture {texture!r}: {err}")
    gltf = os.path.join(inside, "nul.gltf")
    with open(gltf, "w", encoding="utf-8") as out:
        json.dump({"asset": {"version": "2.0"}, "buffers": [{"uri": "a.bin%00/../b.bin", "byteLength": 4}]}, out)
    result = run(["info", gltf])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and
          "nul.gltf: /buffers/0/uri: the path holds a NUL byte (\\u0000, at byte 5)" in err, f"NUL glTF URI: {err}")
    for made in ("nul_texture.json", "nul.gltf"):
        os.remove(os.path.join(inside, made))
    left = sorted(set(os.listdir(top)) - {"work", "outside_scene.json", "scene.json"})
    check(left == [], f"NUL: files written outside the working folder: {left}")
    check(sorted(os.listdir(inside)) == ["jobs.jsonl", "linkout", "scene.json"],
          f"NUL: files written inside: {os.listdir(inside)}")


def fifo_is_refused():
    """A FIFO with no writer, named by a JSON scene, a glTF file and a manifest: refused at once, never waited on."""
    folder = fresh("fifo")
    os.mkfifo(os.path.join(folder, "pipe.png"))
    os.mkfifo(os.path.join(folder, "pipe.json"))
    scene = scene_with_texture(folder, "pipe.png")
    for command in (["render", scene, "-o", os.path.join(folder, "out.png")], ["info", scene]):
        result = run(command)
        err = text(result.stderr) if result else "hung"
        check(result is not None and result.returncode == 3, f"FIFO texture, {command[0]}: {err}")
        check("/textures/wood/file: cannot open" in err and "it is not a regular file (a FIFO)" in err,
              f"FIFO texture, {command[0]}: message: {err}")
    gltf = os.path.join(folder, "pipe.gltf")
    with open(gltf, "w", encoding="utf-8") as out:
        json.dump({"asset": {"version": "2.0"}, "buffers": [{"uri": "pipe.json", "byteLength": 4}]}, out)
    result = run(["info", gltf])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3, f"FIFO glTF buffer: {err}")
    with open(os.path.join(folder, "jobs.jsonl"), "w", encoding="utf-8") as out:
        out.write(json.dumps({"scene": "pipe.json", "outputs": ["a.png"]}) + "\n")
    result = run(["batch", "jobs.jsonl"], cwd=folder)
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 1 and "pipe.json: cannot read: it is not a regular file (a FIFO)" in err,
          f"FIFO manifest scene: {result and result.returncode}: {err}")
    check(not os.path.exists(os.path.join(folder, "out.png")), "FIFO: an output was written")


def read_error_is_invalid_input():
    """/proc/self/mem opens as a regular file and fails to read: exit 3 naming the file, not an internal error."""
    folder = fresh("proc")
    scene = scene_with_texture(folder, "/proc/self/mem")
    result = run(["render", scene, "--allow-external", "-o", os.path.join(folder, "out.png")])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3, f"/proc/self/mem: exit {result and result.returncode}: {err}")
    check("/proc/self/mem" in err and "Input/output error" in err and "internal error" not in err,
          f"/proc/self/mem: message: {err}")


def trailing_bytes_are_refused():
    """A JSON document followed by a NUL and garbage, or by more JSON: exit 3 with the place, in scenes, glTF files
    and manifests."""
    folder = fresh("trailing")
    scene = plain_scene(folder)
    with open(scene, "rb") as handle:
        document = handle.read()
    for suffix, words in ((b"\x00garbage", "a NUL byte"), (b" {}", "invalid JSON")):
        with open(scene, "wb") as out:
            out.write(document + suffix)
        result = run(["info", scene])
        err = text(result.stderr) if result else "hung"
        check(result is not None and result.returncode == 3 and words in err, f"trailing {suffix!r}: {err}")
    gltf = os.path.join(folder, "a.gltf")
    with open(gltf, "wb") as out:
        out.write(b'{"asset": {"version": "2.0"}}\x00{"x": 1}')
    result = run(["info", gltf])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and "a NUL byte" in err, f"trailing NUL in glTF: {err}")
    with open(os.path.join(folder, "jobs.jsonl"), "wb") as out:
        out.write(b'{"outputs": ["a.png"]}\x00{"outputs": ["/tmp/b.png"]}\n')
    result = run(["batch", "jobs.jsonl"], cwd=folder)
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and "a NUL byte" in err, f"trailing NUL in a manifest: {err}")
    check(not os.path.exists(os.path.join(folder, "a.png")), "trailing NUL in a manifest: a job ran")


def node_chain(depth, mesh_at_end=True):
    nodes = [{"children": [i + 1]} for i in range(depth - 1)] + [{}]
    doc = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0, "nodes": nodes}
    if mesh_at_end:
        # One triangle at the end of the chain, each node moving it a little.
        import base64
        import struct
        data = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
        doc["buffers"] = [{"byteLength": len(data),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]
        doc["bufferViews"] = [{"buffer": 0, "byteLength": len(data)}]
        doc["accessors"] = [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                             "min": [0, 0, 0], "max": [1, 1, 0]}]
        doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}}]}]
        nodes[-1]["mesh"] = 0
        for node in nodes[:-1]:
            node["translation"] = [1e-6, 0, 0]
    return doc


def deep_node_chains():
    """Node chains far deeper than any stack: 100,000 crashed (SIGSEGV) in render and info, and the loop check was
    quadratic (10^6 nodes: hours). Both walks are iterative and linear now; the subprocess timeout is the bound."""
    folder = fresh("chain")
    deep = os.path.join(folder, "deep.gltf")
    with open(deep, "w", encoding="utf-8") as out:
        json.dump(node_chain(100_000), out)
    for command in (["info", deep], ["render", deep, "-W", "32", "-H", "24", "-o", os.path.join(folder, "deep.png")]):
        result = run(command)
        err = text(result.stderr) if result else "hung"
        check(result is not None and result.returncode == 0, f"chain of 100,000, {command[0]}: "
              f"exit {result and result.returncode}: {err[-400:]}")
    huge = os.path.join(folder, "huge.gltf")
    with open(huge, "w", encoding="utf-8") as out:
        json.dump(node_chain(1_000_000, mesh_at_end=False), out)
    result = run(["info", huge])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 0, f"chain of 10^6: exit {result and result.returncode}: {err[-400:]}")
    # A loop at the end of a long chain is still found, and named.
    looped = node_chain(200_000, mesh_at_end=False)
    looped["nodes"][-1]["children"] = [150_000]
    looped["nodes"][149_999]["children"] = []
    with open(huge, "w", encoding="utf-8") as out:
        json.dump(looped, out)
    result = run(["info", huge])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and "/nodes/150000: the node is part of a node loop" in err,
          f"a loop deep in a chain: {err[-400:]}")


def long_values_are_cut():
    """A 1 MB string in a scene: the error line quotes its ends and its length, not all of it. A 10 MB one (or 200 MB:
    issue 28 measured 1.4-3.1 GB to refuse it) is refused before parsing, by the strings' limit of 1 MiB: one line
    with its length, its place and the limit, in little more memory than the file."""
    folder = fresh("long")
    for half, length in ((500_000, "[1000002 bytes]"), (5_000_000, None)):
        long_name = "a" * half + "é" + "b" * half
        texture_scene = scene_with_texture(folder, long_name, "texture.json")
        key_scene = plain_scene(folder, "key.json")
        with open(key_scene, encoding="utf-8") as handle:
            doc = json.load(handle)
        doc["materials"]["m"][long_name] = 1  # an unknown key: the pointer that names it is cut
        with open(key_scene, "w", encoding="utf-8") as out:
            json.dump(doc, out)
        for scene in (texture_scene, key_scene):
            result = run(["render", scene, "-o", os.path.join(folder, "out.png")])
            err = text(result.stderr) if result else "hung"
            name = f"{os.path.basename(scene)} ({2 * half + 2} bytes)"
            check(result is not None and result.returncode == 3, f"long value in {name}: exit {result and result.returncode}")
            check(len(err) < 20_000, f"long value in {name}: an error of {len(err)} bytes")
            if length:
                check(length in err, f"long value in {name}: the length is not named: {err[:600]}")
            else:
                # json.dump writes é as \u00e9: six bytes as written.
                check(f"a string of {2 * half + 6} bytes at line 1, column " in err and
                      "strings and numbers are names, paths and values, of at most 1048576 bytes" in err, f"long value in {name}: {err[:600]}")
            check(err.count("\n") <= 2, f"long value in {name}: more than two lines: {err[:600]}")


def unpaid_elements_are_budgeted():
    """A 600-byte glTF whose sparse accessor has no bufferView declares 2^24 + 1 elements: refused by --max-vertices
    before anything is allocated; at the budget it loads (its substitutions kept, not the whole accessor as
    doubles). The budget bounds JSON instances too, and is the user's to raise."""
    import base64
    import struct
    folder = fresh("budget")

    def sparse(count):
        data = struct.pack("<I3f", 0, 1, 2, 3)
        return {"asset": {"version": "2.0"},
                "buffers": [{"byteLength": len(data),
                             "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
                "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 12}],
                "accessors": [{"componentType": 5126, "count": count, "type": "VEC3", "min": [0, 0, 0],
                               "max": [1, 2, 3],
                               "sparse": {"count": 1, "indices": {"bufferView": 0, "componentType": 5125},
                                          "values": {"bufferView": 1}}}],
                "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
                "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}

    over = os.path.join(folder, "over.gltf")
    with open(over, "w", encoding="utf-8") as out:
        json.dump(sparse((1 << 24) + 1), out)
    result = run(["info", over])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and
          "over.gltf: /accessors/0/count: the accessor has 16777217 elements, more than the budget of 16777216 "
          "(--max-vertices)" in err, f"sparse accessor over the budget: {err}")
    small = os.path.join(folder, "small.gltf")
    with open(small, "w", encoding="utf-8") as out:
        json.dump(sparse(1000), out)
    result = run(["render", small, "--max-vertices", "999", "-W", "16", "-H", "12", "-o",
                  os.path.join(folder, "small.png")])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and "the budget of 999 (--max-vertices)" in err,
          f"--max-vertices 999: {err}")
    result = run(["render", small, "--max-vertices", "1000", "-W", "16", "-H", "12", "-o",
                  os.path.join(folder, "small.png")])
    check(result is not None and result.returncode == 0, f"--max-vertices 1000: {result and text(result.stderr)}")
    result = run(["render", "--max-vertices", "4", "-W", "16", "-H", "12", "-o", os.path.join(folder, "crates.png")])
    err = text(result.stderr) if result else "hung"
    check(result is not None and result.returncode == 3 and
          "/instances: 5 instances, more than the budget of 4 (--max-vertices)" in err, f"instances: {err}")
    result = run(["render", "--max-vertices", "0", "-o", os.path.join(folder, "crates.png")])
    check(result is not None and result.returncode == 2, f"--max-vertices 0: {result and text(result.stderr)}")


def messages_are_utf8():
    """A file name's bytes that are not UTF-8 are written as U+FFFD on stderr, as batch JSON lines write them."""
    folder = fresh("utf8").encode()
    missing = os.path.join(folder, b"bad\xff\xfename.json")
    result = subprocess.run([glint.encode(), b"render", missing, b"-o", os.path.join(folder, b"o.png")],
                            capture_output=True, timeout=HANG)
    check(result.returncode == 3, f"non-UTF-8 name: exit {result.returncode}")
    check(b"\xff" not in result.stderr and "bad\ufffd\ufffdname.json".encode() in result.stderr,
          f"non-UTF-8 name: stderr {result.stderr!r}")
    result.stderr.decode("utf-8")  # raises when any byte is not UTF-8


def output_folder_swapped_mid_batch():
    """A batch's output folder swapped back and forth with a symbolic link to a folder outside while the batch runs
    (issue 28: by name, jobs' files went through the link and temporaries stayed). Each output folder is opened once,
    beneath the working folder, and held: a job lands in the real folder or is refused, and nothing is ever written
    outside or left behind. Bounded: 200 tiny jobs, well under a few seconds."""
    import threading
    folder = fresh("swap")
    work_folder = os.path.join(folder, "work")
    outside = os.path.join(folder, "outside")
    out, real = os.path.join(work_folder, "out"), os.path.join(work_folder, "real")
    os.makedirs(out)
    os.makedirs(outside)
    plain_scene(work_folder)
    jobs = 200
    with open(os.path.join(work_folder, "jobs.jsonl"), "w", encoding="utf-8") as manifest:
        for index in range(jobs):
            manifest.write(json.dumps({"scene": "scene.json", "outputs": [f"out/j{index}.png"]}) + "\n")
    process = subprocess.Popen([glint, "batch", "jobs.jsonl", "-W", "8", "-H", "6"], cwd=work_folder,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)

    def flip():
        # From the first job's output on: the whole manifest is checked before any job, and refused as a whole
        # while the link is there.
        while process.poll() is None and not os.path.exists(os.path.join(out, "j0.png")):
            pass
        # Each step may find the name taken: glint makes a missing output folder (beneath the working folder), so
        # while the real one is away a job may make "out" anew, and the real one then stays "real".
        steps = (lambda: os.rename(out, real), lambda: os.symlink("../outside", out),
                 lambda: os.remove(out) if os.path.islink(out) else None, lambda: os.rename(real, out))
        while process.poll() is None:
            for step in steps:
                try:
                    step()
                except OSError:
                    pass

    flipper = threading.Thread(target=flip)
    flipper.start()
    try:
        stdout, stderr = process.communicate(timeout=HANG)
    except subprocess.TimeoutExpired:
        process.kill()
        stdout, stderr = process.communicate()
    flipper.join()
    check(not os.listdir(outside), f"swapped output folder: written outside: {sorted(os.listdir(outside))[:5]}")
    if os.path.islink(out):
        os.remove(out)
    landed = [name for folder_left in (out, real) if os.path.isdir(folder_left) for name in os.listdir(folder_left)]
    check(not [name for name in landed if ".glint-" in name], f"swapped output folder: temporaries left: {landed}")
    lines = [json.loads(line) for line in stdout.decode().splitlines()]
    done = [line for line in lines if line.get("status") == "ok"]
    refused = [line for line in lines if line.get("status") == "failed"]
    check(len(done) + len(refused) == jobs and len(landed) == len(done),
          f"swapped output folder: {len(done)} rendered, {len(refused)} refused, {len(landed)} files; "
          f"stderr {text(stderr)[-300:]}")
    # Refused as outside (by the job's check or by the open beneath), or as missing (caught between the renames).
    odd = [line for line in refused
           if "the working folder" not in line.get("error", "") and "No such file" not in line.get("error", "")]
    check(not odd, f"swapped output folder: a refusal that is not the folder's: {odd[:1]}")


def many_instances_stay_lean():
    """5 10^5 instances of one cube (a 34 MB scene; issue 28 measured 10^6 at 3.2 GB): read as they are parsed and
    drawn as instanced draws, glint stays within a few hundred bytes an instance. Before, the JSON document alone took
    ~900 bytes an instance and each instance's uniform block 512 more: info peaked near 470 MB, a render near 730 MB.
    Peak RSS, not time, is judged: the bounds leave over half again what this build takes (175 and 312 MB)."""
    folder = fresh("instances")
    count = 500000
    scene = os.path.join(folder, "instances.json")
    with open(scene, "w", encoding="utf-8") as out:
        out.write('{"glint": 1, "image": {"width": 32, "height": 24}, '
                  '"camera": {"position": [750, 375, 1500], "look_at": [750, 375, 0], "near": 100, "far": 3000}, '
                  '"instances": [')
        out.write(", ".join(f'{{"mesh": "cube", "material": "m", "translate": [{(i % 1000) * 1.5}, {(i // 1000) * 1.5}, 0]}}'
                            for i in range(count)))
        # The names the instances use come after them: resolved once the whole file is read.
        out.write('], "materials": {"m": {"color": [1, 0.5, 0.2]}}, "meshes": {"cube": {"builtin": "cube"}}, '
                  '"lights": [{"type": "directional", "direction": [0.3, 0.2, -1], "intensities": [1, 1, 1]}]}')

    # The peak of the one child a fresh interpreter ran: RUSAGE_CHILDREN here would be the largest of every child.
    for command, bound_mb in ((["info", scene], 300), (["render", scene, "-o", os.path.join(folder, "out.png"),
                                                        "--json"], 500)):
        script = ("import resource, subprocess, sys\n"
                  "r = subprocess.run(sys.argv[1:], capture_output=True)\n"
                  "sys.stdout.write(str(r.returncode) + ' ' + "
                  "str(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) + '\\n')\n"
                  "sys.stdout.write(r.stdout.decode(errors='replace') + r.stderr.decode(errors='replace'))\n")
        # llvmpipe's threads as on the 2-core machine the bounds were measured on.
        try:
            result = subprocess.run([sys.executable, "-c", script, glint, *command], capture_output=True,
                                    timeout=HANG, env={**os.environ, "LP_NUM_THREADS": "2"})
        except subprocess.TimeoutExpired:
            check(False, f"{command[0]} of {count} instances: hung")
            continue
        first = result.stdout.decode().split("\n", 1)[0].split()
        code, peak = int(first[0]), int(first[1]) // 1024
        check(code == 0, f"{command[0]} of {count} instances: exit {code}: {result.stdout.decode()[-300:]}")
        check(peak <= bound_mb, f"{command[0]} of {count} instances: peak RSS {peak} MB, more than {bound_mb} MB")
        if command[0] == "info":
            check(f"instances  {count}" in result.stdout.decode(), f"info: {result.stdout.decode()[-300:]}")
        print(f"   {command[0]}: peak RSS {peak} MB (bound {bound_mb} MB)")


checks = [nul_in_manifest_paths, fifo_is_refused, read_error_is_invalid_input, trailing_bytes_are_refused,
          deep_node_chains, long_values_are_cut, unpaid_elements_are_budgeted, messages_are_utf8,
          output_folder_swapped_mid_batch, many_instances_stay_lean]
for function in checks:
    if only and function.__name__ not in only:
        continue
    print("--", function.__name__)
    function()

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all hostile input checks passed")
