#!/usr/bin/env bash
# A failed render must leave an existing output untouched and no temporary file behind; a good one replaces
# it. Usage: atomic_cli_test.sh GLINT WORK_DIR
set -eu
glint=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
printf 'keep me' >"$work/out.png"
printf 'keep me' >"$work/out.exr"

fail() { echo "atomic_cli_test: $*" >&2; exit 1; }
unchanged() { [[ $(cat "$work/out.png") == "keep me" && $(cat "$work/out.exr") == "keep me" ]]; }
only_outputs() { [[ $(ls -A "$work" | sort | tr '\n' ' ') == "out.exr out.png " ]]; }

# Invalid scene (exit 3): nothing is touched.
set +e
"$glint" render --set 'materials.crate.shininess=-1' -o "$work/out.png" -o "$work/out.exr"; code=$?
set -e
[[ $code -eq 3 ]] || fail "invalid scene exited $code, expected 3"
unchanged || fail "an invalid scene changed an existing output"
only_outputs || fail "temporary files left behind: $(ls -A "$work")"

# A GL limit exceeded (exit 4) after the temporaries were reserved: still nothing is touched.
set +e
"$glint" render -W 60000 -H 1 -o "$work/out.png" -o "$work/out.exr"; code=$?
set -e
[[ $code -eq 4 ]] || fail "oversized render exited $code, expected 4"
unchanged || fail "a failed render changed an existing output"
only_outputs || fail "temporary files left behind: $(ls -A "$work")"

# One unwritable output among two (exit 5): the writable one is not replaced either.
set +e
"$glint" render -W 32 -H 24 -o "$work/out.png" -o "/dev/null/out.exr"; code=$?
set -e
[[ $code -eq 5 ]] || fail "unwritable output exited $code, expected 5"
unchanged || fail "a render with an unwritable output replaced the other output"
only_outputs || fail "temporary files left behind: $(ls -A "$work")"

# Success replaces both.
"$glint" render -W 32 -H 24 -o "$work/out.png" -o "$work/out.exr" >/dev/null
unchanged && fail "a successful render did not replace the outputs"
[[ $(head -c 8 "$work/out.png" | od -An -tx1 | tr -d ' \n') == "89504e470d0a1a0a" ]] || fail "out.png is not a PNG"
only_outputs || fail "temporary files left behind: $(ls -A "$work")"
echo "atomic_cli_test: ok"
