#!/usr/bin/env bash
# The batch figures of docs/passes.md, "Cost": 200 jobs of the built-in crates scene at 800x600, each a camera moved a
# little along look_from, written as EXR colour only and with depth, normal and instance_id in the same multi-layer
# file, each batch timed by glint's own summary line, RUNS times, alternating. A measurement, never a test.
# Usage: tools/pass_batch_cost.sh GLINT [RUNS (3)]
set -eu
glint=$(realpath "$1")
runs=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for i in $(seq 0 199); do
  at=$(awk -v i="$i" 'BEGIN { printf "[%.3f, %.3f, 17]", -4 + 0.01 * i, 0.005 * i }')
  printf '{"outputs": ["out/c%03d.exr"], "look_from": %s}\n' "$i" "$at" >>"$work/colour.jsonl"
  printf '{"outputs": ["out/p%03d.exr"], "look_from": %s, "pass": ["depth", "normal", "instance_id"]}\n' "$i" "$at" \
    >>"$work/passes.jsonl"
done
cd "$work"
for run in $(seq "$runs"); do
  for manifest in colour passes; do
    rm -rf out && mkdir out
    printf '%s run %s: ' "$manifest" "$run"
    "$glint" batch "$manifest.jsonl" 2>&1 >/dev/null | grep 'images/s'
  done
done
