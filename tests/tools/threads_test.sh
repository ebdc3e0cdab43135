#!/usr/bin/env bash
# Threads that respect the machine (issue 29 §9; docs/cli.md, "Threads"): under `taskset -c 0` glint's parallel work
# runs on one thread, --threads N sets the count, and the count never changes an output's bytes.
# Usage: threads_test.sh GLINT WORK
set -euo pipefail
glint=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
threads_of() {  # the reference engine's thread count in a --json report
  python3 -c 'import json, sys; print(json.load(sys.stdin)["reference"]["threads"])'
}
reference=(render --engine reference --reference-samples 1 -W 32 -H 24 --json)
pinned=$(taskset -c 0 "$glint" "${reference[@]}" -o "$work/pinned.png" | threads_of)
[[ $pinned == 1 ]] || fail "taskset -c 0: the reference engine ran $pinned threads, not 1"
asked=$(taskset -c 0 "$glint" "${reference[@]}" --threads 3 -o "$work/asked.png" | threads_of)
[[ $asked == 3 ]] || fail "--threads 3: the reference engine ran $asked threads"
cmp -s "$work/pinned.png" "$work/asked.png" || fail "the reference image differs between 1 and 3 threads"
# The PNG encoder's deflate segments, not its threads, decide the bytes; a textured scene decodes on the threads too.
"$glint" render -W 640 -H 480 --threads 1 -o "$work/one.png" >/dev/null
"$glint" render -W 640 -H 480 --threads 7 -o "$work/seven.png" >/dev/null
cmp -s "$work/one.png" "$work/seven.png" || fail "the PNG differs between --threads 1 and --threads 7"
if ((failures)); then exit 1; fi
echo "threads_test: taskset -c 0 gives 1 thread, --threads 3 gives 3, outputs identical"
