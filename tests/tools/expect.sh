#!/usr/bin/env bash
# expect.sh EXIT_CODE REGEX COMMAND...: runs COMMAND, fails unless it exits with EXIT_CODE and its combined
# stdout+stderr matches the extended REGEX (empty: anything). Used by the CLI contract tests.
set -u
expected=$1 pattern=$2
shift 2
output=$("$@" 2>&1)
code=$?
printf '%s\n' "$output"
if [[ $code -ne $expected ]]; then
  echo "expect.sh: exit code $code, expected $expected" >&2
  exit 1
fi
if [[ -n $pattern ]] && ! grep -Eq -- "$pattern" <<<"$output"; then
  echo "expect.sh: output does not match /$pattern/" >&2
  exit 1
fi
exit 0
