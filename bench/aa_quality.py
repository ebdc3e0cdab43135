#!/usr/bin/env python3
"""Anti-aliasing quality of glint's settings against a supersampled reference (issue 11.1, docs/quality.md).

For each scene, the reference is glint itself at S x S times the size, one sample per pixel, box-filtered down to
the size with oiiotool (every output pixel the mean of S x S samples on an ordered grid; S = 16 by default). Each
candidate setting is rendered at the size and scored with `glint compare --json` in the encoded space (8-bit
sRGB): PSNR, and the largest error in 8-bit levels. Prints a table and, with --csv, writes one row per scene and
candidate. Timing is not measured here (bench/speed.py does that).

Usage: aa_quality.py GLINT [--scale S] [--csv OUT] [--size WxH] [--candidate "ARGS"]... SCENE...
SCENE is `builtin` or a scene file; `SCENE@WxH` renders that scene at its own size. Candidates default to the
MSAA x texture-LOD-bias grid the defaults were chosen from.
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import sys
import tempfile

DEFAULT_CANDIDATES = [
    "--msaa 4 --texture-lod-bias 0",
    "--msaa 1 --texture-lod-bias 0",
    "--msaa 4 --texture-lod-bias -0.5",
    "--msaa 1 --texture-lod-bias -0.5",
    "--msaa 4 --texture-lod-bias -1",
    "--msaa 1 --texture-lod-bias -1",
    "--msaa 1 --texture-lod-bias -1.5",
]


def render(glint, scene, width, height, args, out):
    command = [glint, "render"] + ([] if scene == "builtin" else [scene])
    command += ["-W", str(width), "-H", str(height), "--exr-type", "float", "-o", out] + args
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


def score(glint, actual, reference):
    result = subprocess.run([glint, "compare", "--json", "--no-perceptual", "--space", "encoded", actual, reference],
                            capture_output=True, text=True)
    if result.returncode not in (0, 1):
        sys.exit(f"aa_quality.py: glint compare failed: {result.stderr.strip()}")
    metrics = json.loads(result.stdout)["metrics"]
    # glint compare gives no PSNR for identical images: infinite.
    psnr = float("inf") if metrics["psnr"] is None else metrics["psnr"]
    return psnr, metrics["max_error"]["levels"], metrics["over_threshold"]["fail"]["percent"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("glint")
    parser.add_argument("scenes", nargs="+")
    parser.add_argument("--scale", type=int, default=16)
    parser.add_argument("--size", default="800x600")
    parser.add_argument("--csv")
    parser.add_argument("--candidate", action="append")
    options = parser.parse_args()
    candidates = options.candidate or DEFAULT_CANDIDATES
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for item in options.scenes:
            scene, _, size = item.partition("@")
            width, height = (int(v) for v in (size or options.size).split("x"))
            big = os.path.join(work, "big.exr")
            reference = os.path.join(work, "reference.exr")
            render(options.glint, scene, width * options.scale, height * options.scale,
                   ["--msaa", "1", "--texture-lod-bias", "0"], big)
            subprocess.run(["oiiotool", big, "--resize:filter=box", f"{width}x{height}", "-d", "float", "-o",
                            reference], check=True)
            os.remove(big)
            for candidate in candidates:
                actual = os.path.join(work, "actual.exr")
                render(options.glint, scene, width, height, shlex.split(candidate), actual)
                psnr, max_levels, fail_percent = score(options.glint, actual, reference)
                rows.append({"scene": scene, "size": f"{width}x{height}",
                             "reference": f"{options.scale}x{options.scale}",
                             "candidate": candidate, "psnr_db": f"{psnr:.2f}", "max_error_levels": f"{max_levels:.1f}",
                             "pixels_over_3_levels_percent": f"{fail_percent:.3f}"})
                print(f"{scene:40} {width}x{height}  {candidate:36} {psnr:6.2f} dB  max {max_levels:5.1f} levels",
                      flush=True)
    if options.csv:
        with open(options.csv, "w", newline="") as out:
            writer = csv.DictWriter(out, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)


if __name__ == "__main__":
    main()
