#!/usr/bin/env bash
# One golden case: render NAME.png and NAME.exr (FORMATS, e.g. "png exr") in one run of the real
# `glint render`, then compare each with golden/NAME.<format>. A missing golden fails and leaves the candidate in the build tree.
# GLINT_UPDATE_GOLDENS=1 copies the renders into golden/ instead (review them as pictures before committing).
# Usage: golden_test.sh GLINT COMPARE GOLDEN_DIR WORK_DIR NAME GOLDEN_NAME "FORMATS" "COMPARE OPTIONS" RENDER ARGS...
# GOLDEN_NAME is NAME, or another case's name when this case must reproduce that case's images (the same
# scene through another back-end, say); such a case never updates goldens.
set -u
glint=$1 compare=$2 golden=$3 work=$4 name=$5 golden_name=$6 formats=$7 tolerance=$8
shift 8
# A case over ../shared/assets (made by others, never copied here) skips where that folder is absent.
if [[ -n ${GLINT_GOLDEN_ASSET:-} && ! -f $GLINT_GOLDEN_ASSET ]]; then
  echo "golden $name: skipped: $GLINT_GOLDEN_ASSET is absent (the shared assets are not here)"
  exit 77
fi
mkdir -p "$work"
outputs=()
for extension in $formats; do
  rm -f "$work/$name.$extension" "$work/$name.$extension.diff.png"
  outputs+=(-o "$work/$name.$extension")
done
if ! "$glint" render "$@" "${outputs[@]}" --json >"$work/$name.render.json"; then
  echo "golden $name: render failed" >&2
  exit 1
fi

if [[ ${GLINT_UPDATE_GOLDENS:-0} == 1 && $golden_name == "$name" ]]; then
  for extension in $formats; do cp "$work/$name.$extension" "$golden/$name.$extension"; done
  cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
  {
    echo "{"
    echo "  \"case\": \"$name\","
    printf '  "render_arguments": "%s",\n' "$*"
    printf '  "tolerance": "%s",\n' "$tolerance"
    printf '  "cpu": "%s",\n' "$cpu"
    # The render report without what changes from run to run (timings, build-tree paths).
    printf '  "render": %s\n' "$(python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); [r.pop(k, None) for k in ("timings_ms", "outputs")]; print(json.dumps(r, indent=2, sort_keys=True).replace(chr(10), chr(10) + "  "))' "$work/$name.render.json")"
    echo "}"
  } >"$golden/$name.json"
  echo "golden $name: updated $golden/$name.{${formats// /,}} and $name.json"
  exit 0
fi

status=0
for extension in $formats; do
  expected=$golden/$golden_name.$extension
  if [[ ! -f $expected ]]; then
    echo "golden $name: missing $expected; the candidate is $work/$name.$extension" >&2
    echo "  accept it with: GLINT_UPDATE_GOLDENS=1 ctest -R 'golden.$name\$'" >&2
    status=1
    continue
  fi
  # shellcheck disable=SC2086
  if ! "$compare" "$work/$name.$extension" "$expected" $tolerance --diff "$work/$name.$extension.diff.png"; then
    echo "golden $name.$extension: differs; actual $work/$name.$extension, expected $expected" >&2
    status=1
  fi
done
exit $status
