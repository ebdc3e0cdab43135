#!/usr/bin/env bash
# The picture of docs/tone-mapping.md: the built-in crates scene three stops over (--exposure 3, where the nearest
# crate's lit face clips), with each tone map, side by side (oiiotool --mosaic). Made by glint and oiiotool alone.
# Usage: tools/tone_map_pictures.sh GLINT [OUT (docs/tone_mapping.png)]
set -eu
glint=$1
out=${2:-$(dirname "$0")/../docs/tone_mapping.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
maps=(none reinhard aces khronos-neutral)
for map in "${maps[@]}"; do
  "$glint" render -W 240 -H 180 --exposure 3 --tone-map "$map" -o "$work/$map.png" >/dev/null
done
oiiotool "$work/none.png" "$work/reinhard.png" "$work/aces.png" "$work/khronos-neutral.png" --mosaic:pad=4 4x1 \
  -d uint8 -o "$out"
