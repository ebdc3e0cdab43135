#!/usr/bin/env python3
"""plot_tradeoff.py CSV OUT [TITLE]: the plot of `glint tradeoff --plot` (docs/quality.md, "Speed against accuracy").

Error against time: PSNR against the reference (8-bit sRGB, higher is better) over the median frame time on a
log axis, each row a labelled point, the Pareto front drawn as a line. The format follows OUT's extension
(matplotlib's savefig: .png, .svg, .pdf). Reads the CSV that `glint tradeoff --csv` writes.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def value(text):
    return float("inf") if text == "inf" else float(text)


def main():
    source, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else "glint tradeoff"
    with open(source, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    points = [(value(r["ms"]), value(r["psnr"]), r["name"], r["pareto"] == "1", r["kind"]) for r in rows]
    finite = [p for p in points if p[1] != float("inf")]
    ceiling = max((p[1] for p in finite), default=60.0) + 5.0
    figure, axes = plt.subplots(figsize=(9, 6), dpi=100)
    for ms, psnr, name, pareto, kind in points:
        shown = min(psnr, ceiling)
        axes.scatter([ms], [shown], marker="s" if kind == "preset" else "o",
                     color="tab:red" if pareto else "tab:blue", zorder=3)
        axes.annotate(name, (ms, shown), textcoords="offset points", xytext=(5, 4), fontsize=8)
    front = sorted((p[0], min(p[1], ceiling)) for p in points if p[3])
    if front:
        axes.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", linewidth=1, zorder=2,
                  label="Pareto front")
        axes.legend(loc="lower right")
    axes.set_xscale("log")
    axes.set_xlabel("median frame time (ms, log scale)")
    axes.set_ylabel("PSNR against the reference engine (dB, 8-bit sRGB)")
    axes.set_title(title, fontsize=10)
    axes.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    figure.savefig(out, format=out.rsplit(".", 1)[-1].lower() if "." in out else "png")


if __name__ == "__main__":
    main()
