#!/usr/bin/env python3
"""Images per second for many images (issue 13.6; docs/batch.md, "Batch throughput"). A benchmark, never a pass/fail
test.

In one run, round after round (so that the machine's drift falls on every row alike), it times:
  batch          glint batch: JOBS jobs of the built-in crates scene at 800x600, glint's defaults, PNG; with
                 LP_NUM_THREADS 1 and 2 (llvmpipe's rasteriser threads) and 1 or 2 batch processes at once (2:
                 --shard 0/2 and 1/2 side by side, images/s of the pair)
  batch cube     the same for a 12-triangle cube glTF (F3D's and moderngl's work)
  processes      JOBS glint render processes of the built-in scene, one after another
  f3d            F3D_JOBS f3d processes of the cube in a shell loop, under one Xvfb (F3D has no batch mode)
  moderngl       ../shared/tools/moderngl-loop: a Python user's loop, one moderngl context, 4x MSAA RGBA32F, Pillow
                 PNG (its own rotating cube)
Each row: images, median seconds and min-max of --repeat rounds, images/s, and the ratio to the moderngl loop.
The batch rows also give the per-frame floor: the median of draw + readback + encode of the batch's own jobs
(their JSON lines), against the batch's wall time per image.

Usage: /usr/bin/python3 bench/batch_throughput.py [--jobs 100] [--f3d-jobs 20] [--repeat 3] [--out DIR]
         [--glint build/glint] [--moderngl-loop ../shared/tools/moderngl-loop/moderngl_loop.py] [--smoke]
Writes DIR/batch_throughput.csv and DIR/batch_throughput.md (also printed). Missing tools are skipped with a note.
"""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import speed  # noqa: E402  (the machine lines, Xvfb and the cube glTF are speed.py's)


def timed(command, env=None, cwd=None):
    start = time.perf_counter()
    result = subprocess.run(command, env=env, cwd=cwd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {result.returncode}: {result.stderr[-400:]}")
    return seconds, result.stdout


def write_manifest(path, jobs, scene=None):
    with open(path, "w", encoding="utf-8") as out:
        for _ in range(jobs):
            job = {"outputs": ["img{index:04}.png"]}
            if scene:
                job["scene"] = scene
            out.write(json.dumps(job) + "\n")


def frame_floor_ms(json_lines):
    """Median draw + readback + encode of the jobs after the first (which pays the context and the compile)."""
    sums = []
    for line in json_lines.splitlines()[1:]:
        t = json.loads(line).get("timings_ms")
        if t:
            sums.append(t["draw"] + t["readback"] + t["encode"])
    return statistics.median(sums) if sums else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--jobs", type=int, default=100)
    parser.add_argument("--f3d-jobs", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default="batch-throughput")
    parser.add_argument("--glint", default=os.path.join(HERE, "..", "build", "glint"))
    parser.add_argument("--moderngl-loop",
                        default=os.path.join(HERE, "..", "..", "shared", "tools", "moderngl-loop", "moderngl_loop.py"))
    parser.add_argument("--smoke", action="store_true", help="CI: 4 jobs, one round, glint only")
    args = parser.parse_args()
    if args.smoke:
        args.jobs, args.f3d_jobs, args.repeat = 4, 0, 1
    glint = os.path.abspath(args.glint)
    out = os.path.abspath(args.out)
    work = os.path.join(out, "work")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cube = os.path.join(work, "cube.glb")
    speed.write_cube_glb(cube)
    crates_manifest, cube_manifest = os.path.join(work, "crates.jsonl"), os.path.join(work, "cube.jsonl")
    write_manifest(crates_manifest, args.jobs)
    write_manifest(cube_manifest, args.jobs, cube)

    rows = {}  # name -> {"images", "seconds": [], "floor": []}

    def record(name, images, seconds, floor=None):
        row = rows.setdefault(name, {"images": images, "seconds": [], "floor": []})
        row["seconds"].append(seconds)
        if floor is not None:
            row["floor"].append(floor)

    def batch_row(name, manifest, threads, processes):
        folder = os.path.join(work, re.sub(r"\W+", "_", name))
        shutil.rmtree(folder, ignore_errors=True)
        os.makedirs(folder)
        env = dict(os.environ, LP_NUM_THREADS=str(threads))
        start = time.perf_counter()
        # The manifest names a scene outside the job's output folder: --allow-external (docs/robustness.md, "Bad and
        # hostile files").
        commands = [[glint, "batch", "--allow-external", manifest] +
                    (["--shard", f"{i}/{processes}"] if processes > 1 else []) for i in range(processes)]
        running = [subprocess.Popen(c, env=env, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                   for c in commands]
        outputs = [p.communicate() for p in running]
        seconds = time.perf_counter() - start
        if any(p.returncode for p in running):
            raise RuntimeError(f"{name}: {outputs[0][1][-400:]}")
        record(name, args.jobs, seconds, frame_floor_ms(outputs[0][0]))

    display_proc, display = (None, None)
    have_f3d = shutil.which("f3d") and shutil.which("Xvfb") and args.f3d_jobs > 0
    if have_f3d:
        display_proc, display = speed.start_xvfb(800, 600)
        have_f3d = display is not None
    have_moderngl = (not args.smoke and os.path.exists(args.moderngl_loop) and os.path.exists("/usr/bin/python3")
                     and subprocess.run(["/usr/bin/python3", "-c", "import moderngl, PIL"],
                                        capture_output=True).returncode == 0)
    notes = []
    if not have_f3d and not args.smoke:
        notes.append("f3d skipped: f3d or Xvfb missing")
    if not have_moderngl and not args.smoke:
        notes.append("moderngl skipped: the loop, python3-moderngl or python3-pil missing")

    try:
        for round_index in range(args.repeat):
            for threads in (2, 1):
                for processes in (1, 2):
                    batch_row(f"glint batch, LP_NUM_THREADS={threads}, {processes} process{'es' if processes > 1 else ''}",
                              crates_manifest, threads, processes)
            if args.smoke:
                continue
            batch_row("glint batch of the cube glTF, LP_NUM_THREADS=2, 1 process", cube_manifest, 2, 1)
            folder = os.path.join(work, "processes")
            os.makedirs(folder, exist_ok=True)
            start = time.perf_counter()
            for i in range(args.jobs):
                timed([glint, "render", "-o", os.path.join(folder, f"img{i:04}.png")])
            record("glint render, one process per image", args.jobs, time.perf_counter() - start)
            if have_f3d:
                env = dict(os.environ, DISPLAY=display)
                start = time.perf_counter()
                for i in range(args.f3d_jobs):
                    timed(["f3d", "--dry-run", "--quiet", "--bg-color=0,0,0", "--resolution=800,600",
                           f"--output={os.path.join(work, f'f3d{i % 4}.png')}", cube], env=env)
                record("f3d of the cube glTF, one process per image", args.f3d_jobs, time.perf_counter() - start)
            if have_moderngl:
                seconds, stdout = timed(["/usr/bin/python3", args.moderngl_loop, str(args.jobs), work])
                match = re.search(r"(\d+) frames ([0-9.]+) s", stdout)
                # Its own count: the loop's time without the interpreter's and the context's start-up.
                record("moderngl loop (its cube; start-up not counted)", args.jobs, float(match.group(2)))
                record("moderngl loop, whole process", args.jobs, seconds)
            print(f"round {round_index + 1} of {args.repeat} done", file=sys.stderr)
    finally:
        if display_proc:
            display_proc.kill()

    reference = rows.get("moderngl loop (its cube; start-up not counted)")
    reference_rate = reference["images"] / statistics.median(reference["seconds"]) if reference else None
    table = []
    for name, row in rows.items():
        median = statistics.median(row["seconds"])
        rate = row["images"] / median
        floor = statistics.median(row["floor"]) if row["floor"] else None
        table.append({
            "what": name, "images": row["images"], "median_s": round(median, 3),
            "min_s": round(min(row["seconds"]), 3), "max_s": round(max(row["seconds"]), 3),
            "images_per_s": round(rate, 1),
            "per_image_ms": round(1000 * median / row["images"], 1),
            "floor_ms": round(floor, 1) if floor else "",
            "per_image_over_floor": round(1000 * median / row["images"] / floor, 2) if floor else "",
            "over_moderngl": round(rate / reference_rate, 2) if reference_rate else "",
        })
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "batch_throughput.csv"), "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(table[0].keys()))
        writer.writeheader()
        writer.writerows(table)
    lines = speed.machine_lines(glint, work) + [
        f"{args.repeat} rounds; {args.jobs} jobs a batch at 800x600, glint's defaults (4x MSAA, RGBA32F, PNG level 1)", "",
        "| what | images | median s | min–max s | images/s | ms an image | floor ms | ÷ floor | × moderngl |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in table:
        lines.append(f"| {r['what']} | {r['images']} | {r['median_s']:.3f} | {r['min_s']:.3f}–{r['max_s']:.3f} | "
                     f"{r['images_per_s']} | {r['per_image_ms']} | {r['floor_ms']} | {r['per_image_over_floor']} | "
                     f"{r['over_moderngl']} |")
    lines += [""] + notes
    with open(os.path.join(out, "batch_throughput.md"), "w", encoding="utf-8") as handle:
        handle.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
