#!/usr/bin/env python3
"""Whole processes timed in alternated rounds, so that the machine's drift falls on every command alike (docs/speed.md,
"Against the bars of issue 11"). A benchmark, never a pass/fail test.

Each round runs every command once, in the order given, after one untimed warm-up round (shader caches). For each
command: the median wall time, the interquartile range, the median peak RSS (ru_maxrss from wait4) and the ratio of
its median to the first command's. A command that fails stops the run.

Usage: bench/alternate.py [--rounds 9] [--cwd DIR] NAME=COMMAND...
e.g. the bars of issue 11 (the floor probe built by ../shared/tools/floor-probe/build.sh; F3D under one Xvfb):
  bench/alternate.py --rounds 31 "floor1=/tmp/floor_probe 1 1 1" "glint=build/glint render -o x.png"
  DISPLAY=:77 bench/alternate.py "f3d=f3d --dry-run --quiet --bg-color=0,0,0 --resolution=800,600 --output=f.png
      ../shared/assets/glb/Duck.glb" "glint=build/glint render ../shared/assets/glb/Duck.glb -o x.png"
"""
import argparse
import os
import shlex
import statistics
import subprocess
import sys
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--cwd", default=".")
    parser.add_argument("commands", nargs="+", metavar="NAME=COMMAND")
    args = parser.parse_args()
    commands = []
    for spec in args.commands:
        name, separator, command = spec.partition("=")
        if not separator or not command:
            sys.exit(f"alternate.py: '{spec}' is not NAME=COMMAND")
        commands.append((name, shlex.split(command)))
    times = {name: [] for name, _ in commands}
    memory = {name: [] for name, _ in commands}
    for round_index in range(args.rounds + 1):
        for name, command in commands:
            start = time.perf_counter()
            process = subprocess.Popen(command, cwd=args.cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            error = process.stderr.read()
            _, status, usage = os.wait4(process.pid, 0)
            seconds = time.perf_counter() - start
            if status != 0:
                sys.exit(f"alternate.py: {name} failed ({status}): {error.decode(errors='replace')[-400:]}")
            if round_index:  # the first round only warms the caches
                times[name].append(seconds)
                memory[name].append(usage.ru_maxrss / 1024)
    first = statistics.median(times[commands[0][0]])
    print("| command | median s | interquartile s | peak RSS MiB | × first |")
    print("|---|---:|---:|---:|---:|")
    for name, _ in commands:
        ordered = sorted(times[name])
        low, high = ordered[len(ordered) // 4], ordered[(3 * len(ordered)) // 4]
        median = statistics.median(ordered)
        print(f"| {name} | {median:.3f} | {low:.3f}–{high:.3f} | {statistics.median(memory[name]):.0f} | "
              f"{median / first:.2f} |")


if __name__ == "__main__":
    main()
