#!/usr/bin/env python3
"""`glint tradeoff` at a small size: the CSV parses with every column, the JSON agrees with it, --plot draws, and a
plot that fails keeps the table.

Usage: tradeoff_test.py GLINT WORK. Checks what the table must say, never how fast anything was: the times are
only required to be positive numbers.
"""
import csv
import json
import math
import os
import subprocess
import sys

glint, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
table, report, plot = (os.path.join(work, name) for name in ("tradeoff.csv", "tradeoff.json", "tradeoff.png"))
for path in (table, report, plot):
    if os.path.exists(path):
        os.remove(path)
try:
    import matplotlib  # noqa: F401
    plotting = ["--plot", plot]
except ImportError:
    plotting = []
result = subprocess.run([glint, "tradeoff", "-W", "64", "-H", "48", "--frames", "1", "--reference-samples", "4",
                         "--csv", table, "--json", report] + plotting, capture_output=True, text=True)
if result.returncode != 0:
    sys.exit(f"glint tradeoff failed ({result.returncode}):\n{result.stderr}")
print(result.stdout)

columns = ["name", "kind", "settings", "cold_ms", "ms", "rmse", "psnr", "max_levels", "over_one_level", "ssim", "flip",
           "psnr_interior", "psnr_edge", "pareto", "limited"]
with open(table, newline="", encoding="utf-8") as handle:
    reader = csv.DictReader(handle)
    if reader.fieldnames != columns:
        sys.exit(f"CSV columns {reader.fieldnames}, expected {columns}")
    rows = list(reader)


def number(text):
    return math.inf if text == "inf" else float(text)


names = [row["name"] for row in rows]
for wanted in ("draft", "preview", "final", "--msaa 1", "--ssaa 2", "--texture-filter nearest", "--lighting vertex"):
    if wanted not in names:
        sys.exit(f"no row {wanted!r} in {names}")
for row in rows:
    for column in columns[3:13]:
        value = number(row[column])
        if math.isnan(value) or value < 0:
            sys.exit(f"{row['name']}: {column} = {row[column]}")
    if not number(row["ms"]) > 0 or not number(row["cold_ms"]) > 0:
        sys.exit(f"{row['name']}: times must be positive")
    if row["pareto"] not in ("0", "1") or row["limited"] not in ("0", "1"):
        sys.exit(f"{row['name']}: pareto/limited must be 0 or 1")
    if not 0 <= number(row["ssim"]) <= 1:
        sys.exit(f"{row['name']}: ssim {row['ssim']}")
if not any(row["pareto"] == "1" for row in rows):
    sys.exit("no row on the Pareto front")
# The front is what it says: no row both faster and more accurate than a front row.
for row in rows:
    if row["pareto"] != "1":
        continue
    for other in rows:
        if other is not row and number(other["ms"]) <= number(row["ms"]) and \
                number(other["psnr"]) >= number(row["psnr"]) and \
                (number(other["ms"]) < number(row["ms"]) or number(other["psnr"]) > number(row["psnr"])):
            sys.exit(f"{row['name']} is marked Pareto-optimal but {other['name']} dominates it")

with open(report, encoding="utf-8") as handle:
    data = json.load(handle)
if [row["name"] for row in data["rows"]] != names:
    sys.exit("the JSON rows differ from the CSV's")
convergence = data["reference"]["convergence"]
if data["reference"]["samples_per_axis"] != 4 or convergence["samples_per_axis"] != 8:
    sys.exit(f"reference {data['reference']}")
for row in data["rows"]:
    limited = row["psnr"] == "inf" or (convergence["psnr"] != "inf" and row["psnr"] >= convergence["psnr"])
    if row["limited"] != limited:
        sys.exit(f"{row['name']}: limited {row['limited']}, PSNR {row['psnr']}, reference {convergence['psnr']}")
if plotting:
    with open(plot, "rb") as handle:
        if handle.read(8) != b"\x89PNG\r\n\x1a\n":
            sys.exit("--plot did not write a PNG")

# A plot that fails keeps the table (issue 29): the plot is drawn after the table's files are in place. Here the
# plot script's matplotlib is one that cannot be imported.
fake = os.path.join(work, "failing-matplotlib")
os.makedirs(os.path.join(fake, "matplotlib"), exist_ok=True)
with open(os.path.join(fake, "matplotlib", "__init__.py"), "w", encoding="utf-8") as handle:
    handle.write('raise ImportError("a matplotlib made to fail by tradeoff_test.py")\n')
kept, failed_plot = os.path.join(work, "kept.csv"), os.path.join(work, "failed.png")
for path in (kept, failed_plot):
    if os.path.exists(path):
        os.remove(path)
result = subprocess.run([glint, "tradeoff", "-W", "32", "-H", "24", "--frames", "1", "--reference-samples", "2",
                         "--csv", kept, "--plot", failed_plot], capture_output=True, text=True,
                        env={**os.environ, "PYTHONPATH": fake})
if result.returncode != 5 or "the plot script" not in result.stderr:
    sys.exit(f"a failed plot: exit {result.returncode}, expected 5 naming the script:\n{result.stderr}")
if os.path.exists(failed_plot):
    sys.exit("a failed plot left a file")
with open(kept, newline="", encoding="utf-8") as handle:
    if csv.DictReader(handle).fieldnames != columns:
        sys.exit("a failed plot did not keep the table")
leftovers = [name for name in os.listdir(work) if ".glint-" in name]
if leftovers:
    sys.exit(f"temporaries left by the failed plot: {leftovers}")
print(f"tradeoff_test: {len(rows)} rows, every column parses" + (", plot drawn" if plotting else
      ", no matplotlib here: the plot was not tried"))
