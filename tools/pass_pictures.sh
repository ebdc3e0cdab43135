#!/usr/bin/env bash
# The pictures of docs/passes.md: each pass of the built-in crates scene, and of the Khronos Avocado sample model (a
# normal map: its shading normals differ from its faces'), colour-mapped by OpenImageIO's oiiotool. Made by glint and
# oiiotool alone; run it again after a change to what a pass holds, and commit the pictures with a message that says
# why. Usage: tools/pass_pictures.sh GLINT [OUT_DIR (docs/passes)] [ASSETS (../shared/assets)]
set -eu
glint=$1
out=${2:-$(dirname "$0")/../docs/passes}
assets=${3:-$(dirname "$0")/../../shared/assets}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
"$glint" render -W 320 -H 240 --pass depth,normal,geometric-normal,position,uv,albedo,coverage --exr-type float \
  -o "$work/crates.exr" -o "$out/color.png" >/dev/null
"$glint" render -W 320 -H 240 --pass instance_id -o "$work/crates_{pass}.png" >/dev/null
# depth: 15.5 (viridis' dark end) to 18 scene units; the background, +inf, at its bright end.
oiiotool "$work/crates.exr" --ch Z --subc 15.5 --divc 2.5 --clamp:min=0:max=1 --colormap viridis -d uint8 -o "$out/depth.png"
# normals and face normals: 0.5 + 0.5 n, as a normal map shows them.
oiiotool "$work/crates.exr" --ch N.X,N.Y,N.Z --mulc 0.5 --addc 0.5 -d uint8 -o "$out/normal.png"
oiiotool "$work/crates.exr" --ch Ng.X,Ng.Y,Ng.Z --mulc 0.5 --addc 0.5 -d uint8 -o "$out/geometric_normal.png"
# position: the world box the crates fill, [-6, 2] x [-3, 3] x [-1, 1], to [0, 1]^3.
oiiotool "$work/crates.exr" --ch P.X,P.Y,P.Z --addc 6,3,1 --divc 8,6,2 --clamp:min=0:max=1 -d uint8 -o "$out/position.png"
oiiotool "$work/crates.exr" --ch "uv.U,uv.V,B=0" -d uint8 -o "$out/uv.png"
# instance IDs 1 ... 5 of the 16-bit PNG (read as ID / 65535) spread over turbo.
oiiotool "$work/crates_instance_id.png" --mulc 13107 --clamp:min=0:max=1 --colormap turbo -d uint8 -o "$out/instance_id.png"
oiiotool "$work/crates.exr" --ch albedo.R,albedo.G,albedo.B --colorconvert linear sRGB -d uint8 -o "$out/albedo.png"
oiiotool "$work/crates.exr" --ch coverage -d uint8 -o "$out/coverage.png"

avocado=$assets/glb/Avocado/Avocado.gltf
if [[ -f $avocado ]]; then
  "$glint" render "$avocado" -W 320 -H 240 --pass depth,normal,geometric-normal,uv,albedo --exr-type float \
    -o "$work/avocado.exr" -o "$out/avocado_color.png" >/dev/null
  # depth: the 8 cm model seen from 8.2 to 9 cm away.
  oiiotool "$work/avocado.exr" --ch Z --subc 0.0815 --divc 0.0085 --clamp:min=0:max=1 --colormap viridis -d uint8 \
    -o "$out/avocado_depth.png"
  oiiotool "$work/avocado.exr" --ch N.X,N.Y,N.Z --mulc 0.5 --addc 0.5 -d uint8 -o "$out/avocado_normal.png"
  oiiotool "$work/avocado.exr" --ch Ng.X,Ng.Y,Ng.Z --mulc 0.5 --addc 0.5 -d uint8 -o "$out/avocado_geometric_normal.png"
  oiiotool "$work/avocado.exr" --ch "uv.U,uv.V,B=0" -d uint8 -o "$out/avocado_uv.png"
  oiiotool "$work/avocado.exr" --ch albedo.R,albedo.G,albedo.B --colorconvert linear sRGB -d uint8 \
    -o "$out/avocado_albedo.png"
else
  echo "pass_pictures: $avocado is missing: the Avocado's pictures are left as they are" >&2
fi
echo "pass_pictures: wrote $(ls "$out" | wc -l) pictures to $out"
