#!/usr/bin/env python3
"""Interrupted commands (docs/cli.md, "Interrupted commands"; issue 29): SIGINT, SIGTERM and SIGHUP sent to a render, a
reference render and a batch at several moments. Each must leave nothing but whole, finished outputs (an output that
was there before is untouched unless it was rewritten whole), exit with 128 + the signal and say so in one line; a
batch stops after the jobs in flight at the first signal and ends at once, its unfinished outputs removed, at the
second. On fc9935d an interrupted render died of the signal and left `.NAME.glint-XXXXXX.EXT` files of 0 bytes.

Usage: interrupt_test.py GLINT WORK. Moments are sleeps before the signal; no time is judged.
"""
import json
import os
import signal
import subprocess
import sys
import time

from script_checks import check, failures, fresh_folder

glint, work = sys.argv[1], sys.argv[2]
PNG = b"\x89PNG\r\n\x1a\n"
NAMES = {signal.SIGINT: "SIGINT", signal.SIGTERM: "SIGTERM", signal.SIGHUP: "SIGHUP"}


def interrupt(args, cwd, moments, signal_number):
    process = subprocess.Popen([glint, *args], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    for moment in moments:
        time.sleep(moment)
        process.send_signal(signal_number)
    try:
        out, err = process.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        return None, out.decode(), err.decode()
    return process.returncode, out.decode(), err.decode()


def whole(path, magic):
    with open(path, "rb") as handle:
        return handle.read(len(magic)) == magic


def temporaries(folder):
    return [name for name in os.listdir(folder) if ".glint-" in name]


def renders():
    """A render (a large frame, so that it is still drawing) and a reference render, each with an old output that
    must survive, interrupted while loading and while drawing."""
    commands = {
        "render": ["render", "-W", "4096", "-H", "3072", "--ssaa", "2", "-o", "old.png", "-o", "new.exr"],
        "reference": ["render", "--engine", "reference", "--reference-samples", "64", "-o", "old.png", "-o",
                      "new.exr"],
    }
    for label, command in commands.items():
        for signal_number in NAMES:
            for moment in (0.3, 1.0):
                folder = fresh_folder(work, f"{label}-{NAMES[signal_number]}-{moment}")
                with open(os.path.join(folder, "old.png"), "wb") as old:
                    old.write(b"the old file")
                code, out, err = interrupt(command, folder, [moment], signal_number)
                case = f"{label}, {NAMES[signal_number]} after {moment} s"
                check(code == 128 + signal_number, f"{case}: exit {code}: {err[-300:]}")
                check(f"glint: error: interrupted by {NAMES[signal_number]}: " in err and
                      err.count("interrupted by") == 1, f"{case}: message: {err[-300:]}")
                check(not temporaries(folder), f"{case}: temporaries left: {temporaries(folder)}")
                names = sorted(os.listdir(folder))
                check(names in (["old.png"], ["new.exr", "old.png"]), f"{case}: files: {names}")
                with open(os.path.join(folder, "old.png"), "rb") as old:
                    kept = old.read()
                check(kept == b"the old file" or (kept.startswith(PNG) and "wrote old.png" in out),
                      f"{case}: old.png neither kept nor rewritten whole")


def batches():
    """Six reference jobs: one signal lets the jobs in flight finish, whole, and stops; two end it at once with
    nothing unfinished left and the jobs cut short reported "interrupted"."""
    for signal_number in (signal.SIGINT, signal.SIGTERM):
        for moments in ([0.5], [0.5, 0.5]):
            folder = fresh_folder(work, f"batch-{NAMES[signal_number]}-{len(moments)}")
            with open(os.path.join(folder, "jobs.jsonl"), "w", encoding="utf-8") as manifest:
                for index in range(6):
                    manifest.write(json.dumps({"outputs": [f"j{index}.png"], "engine": "reference",
                                               "reference_samples": 16, "width": 320, "height": 240}) + "\n")
            code, out, err = interrupt(["batch", "jobs.jsonl"], folder, moments, signal_number)
            case = f"batch, {NAMES[signal_number]} x{len(moments)}"
            check(code == 128 + signal_number, f"{case}: exit {code}: {err[-300:]}")
            check("stopping after job" in err and "to abort" in err, f"{case}: no stopping note: {err[-300:]}")
            check(not temporaries(folder), f"{case}: temporaries left: {temporaries(folder)}")
            lines = [json.loads(line) for line in out.splitlines() if line.strip()]
            landed = sorted(name for name in os.listdir(folder) if name.endswith(".png"))
            ok = sorted(f"j{line['job']}.png" for line in lines if line.get("status") == "ok")
            check(landed == ok, f"{case}: files {landed}, jobs reported ok {ok}")
            check(all(whole(os.path.join(folder, name), PNG) for name in landed), f"{case}: a PNG is not whole")
            check(len(landed) < 6, f"{case}: every job ran: the signal stopped nothing")
            if len(moments) == 1:
                check(f"batch stopped by {NAMES[signal_number]}" in err, f"{case}: {err[-300:]}")
                check(all(line.get("status") == "ok" for line in lines), f"{case}: lines {lines}")
            else:
                check(f"interrupted by {NAMES[signal_number]}" in err, f"{case}: {err[-300:]}")
                check(any(line.get("status") == "interrupted" for line in lines), f"{case}: lines {lines}")


def killed_writers_are_swept():
    """kill -9 leaves a render's temporaries; the next output written into that folder removes them, as they are
    provably dead (no process holds their lock), and leaves a live writer's temporary alone, however old it looks."""
    folder = fresh_folder(work, "swept")
    reference = ["render", "--engine", "reference", "--reference-samples", "64", "-W", "320", "-H", "240"]
    killed = subprocess.Popen([glint, *reference, "-o", "killed.png"], cwd=folder, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE)
    time.sleep(1.0)
    killed.kill()
    killed.communicate()
    left = temporaries(folder)
    check(len(left) == 1, f"kill -9: expected its temporary left, found {left}")
    live = subprocess.Popen([glint, *reference, "-o", "live.png"], cwd=folder, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    deadline = time.time() + 30
    while time.time() < deadline and len(temporaries(folder)) < 2:
        time.sleep(0.05)
    # Both look a minute old: only the lock tells the dead from the live.
    for name in temporaries(folder):
        os.utime(os.path.join(folder, name), (time.time() - 60, time.time() - 60))
    live_temporary = [name for name in temporaries(folder) if name not in left]
    result = subprocess.run([glint, "render", "-W", "16", "-H", "12", "-o", "next.png"], cwd=folder,
                            capture_output=True, timeout=120)
    check(result.returncode == 0, f"sweep: the next render failed: {result.stderr.decode()[-300:]}")
    check(not [name for name in left if os.path.exists(os.path.join(folder, name))],
          f"sweep: the killed render's temporary {left} is still there")
    check(live_temporary and all(os.path.exists(os.path.join(folder, name)) for name in live_temporary),
          f"sweep: the live render's temporary {live_temporary} was removed")
    live.send_signal(signal.SIGINT)
    live.communicate(timeout=120)
    check(sorted(os.listdir(folder)) == ["next.png"], f"sweep: files left {sorted(os.listdir(folder))}")


for function in (renders, batches, killed_writers_are_swept):
    print("--", function.__name__)
    function()

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all interrupt checks passed")
