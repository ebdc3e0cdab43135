#!/usr/bin/env bash
# Sequences in one process (docs/cli.md, "Sequences"): --time START:END:STEP and --frames N render a glTF animation as
# frames named by {frame}, passes included, each frame byte for byte the single render at its time; and the ways to
# ask for one wrongly are usage errors. Usage: sequence_cli_test.sh GLINT FIXTURES_DIR WORK_DIR
set -eu
glint=$1 fixtures=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
fail() { echo "sequence_cli_test: $*" >&2; exit 1; }
animated=$fixtures/animation.gltf  # one animation of 1 s (tests/gltf/fixtures)
[[ -f $animated ]] || fail "no $animated"

"$glint" render "$animated" -W 32 -H 24 --time 0:1:0.25 -o 'seq/{frame:03}.png' >/dev/null
[[ $(ls seq | tr '\n' ' ') == '000.png 001.png 002.png 003.png 004.png ' ]] || fail "frames: $(ls seq)"
"$glint" render "$animated" -W 32 -H 24 --time 0.75 -o single.png >/dev/null
# The same pixels and the same record (glint:command says --time 0.75 in both).
cmp -s seq/003.png single.png || fail "frame 3 differs from the render at --time 0.75"
if "$glint" compare seq/000.png seq/004.png >/dev/null 2>&1; then fail "the first and last frames are the same"; fi

# --frames N: first and last instant included, with passes.
"$glint" render "$animated" -W 32 -H 24 --frames 3 --pass depth -o 'f{frame}.exr' >/dev/null
"$glint" render "$animated" -W 32 -H 24 --time 0.5 --pass depth -o half.exr >/dev/null
cmp -s f1.exr half.exr || fail "--frames 3's frame 1 differs from --time 0.5"
[[ -f f0.exr && -f f2.exr && ! -e f3.exr ]] || fail "--frames 3 wrote $(ls f*.exr)"

refused() {  # refused EXPECTED_TEXT ARGS...: exit 2 with that text, nothing written
  local expected=$1 code=0
  shift
  "$glint" "$@" 2>err.txt >/dev/null || code=$?
  [[ $code == 2 ]] && grep -q -- "$expected" err.txt || fail "$* : exit $code, $(cat err.txt)"
}
refused 'not a glTF file' render -W 8 -H 8 --time 0:1:0.5 -o 'crates{frame}.png'
refused 'which glint render does' batch --time 0:1:0.5 /dev/null
refused 'two ways to choose' render "$animated" --frames 2 --time 0:1:0.5 -o 'x{frame}.png'
refused 'STEP > 0 and END >= START' render "$animated" --time 1:0:0.5 -o 'x{frame}.png'
refused 'would both write' render "$animated" -W 8 -H 8 --time 0:1:0.5 -o same.png
[[ ! -e same.png && ! -e crates0.png ]] || fail "a refused sequence wrote a file"
echo "sequence_cli_test: all checks passed"
