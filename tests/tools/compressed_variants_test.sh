#!/usr/bin/env bash
# The shared sample models as users download them compressed: each re-encoded by glTF-Transform (npm's
# @gltf-transform/cli, which scripts/setup.sh installs into the build tree) with Draco, meshopt, KHR_mesh_quantization
# and WebP, rendered by glint, and compared with the same model re-written by glTF-Transform without compression
# (`copy`, which also turns node matrices into TRS, so only the compression differs). Bounds (docs/gltf.md, "Compressed
# files"):
#   webp --lossless            identical pixels (the texels are the PNG's)
#   16-bit quantization        vertices move by at most half a step, 2^-17 of the model's extent: under 0.002 px
#   (draco, meshopt, quantize)  here, so only pixels an edge passes within that distance may change coverage
#                              (they can change completely: a crack between two meshes shows what is behind);
#                              the rest differ by the shading of 16-bit normals and UVs, under 3 levels.
#                              glint compare: --fail 3/255 --failpercent 0.1 (0.1 % = 77 pixels of 320 x 240)
#   the tools' defaults        (14-bit positions, 10-bit normals, 12-bit UVs, lossy WebP): load and render the same
#                              model: under 5 % of pixels differ by more than 16 levels
# Usage: compressed_variants_test.sh GLINT WORK [GLTF_TRANSFORM]. Skips (77) without the shared assets or the tool.
set -eu
glint=$1 work=$2
transform=${3:-}
assets=$(cd "$(dirname "$0")/../../.." && pwd)/shared/assets
[[ -d $assets ]] || { echo "SKIP: shared assets not found at $assets"; exit 77; }
[[ -x $transform ]] || { echo "SKIP: gltf-transform not found at '$transform' (scripts/setup.sh test installs it)"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
fail() { echo "compressed_variants_test: $*" >&2; exit 1; }

models=(glb/Duck.glb gltf/BoxTextured.gltf glb/WaterBottle/WaterBottle.gltf glb/Avocado/Avocado.gltf
        glb/MultiUVTest.glb glb/VertexColorTest.glb glb/TextureSettingsTest.glb gltf/OrientationTest.gltf
        gltf/SimpleSparseAccessor.gltf glb/BoxInterleaved.glb)
sixteen=(--quantize-position 16 --quantize-normal 16 --quantize-texcoord 16 --quantize-color 16
         --quantization-volume scene)
# name, glTF-Transform command and options, glint compare thresholds
variants=(
  "webp_lossless|webp --lossless true|--fail 0 --failpercent 0 --hardfail 0"
  "draco16|draco ${sixteen[*]}|--fail 3/255 --failpercent 0.1 --hardfail 1"
  "meshopt16|meshopt ${sixteen[*]}|--fail 3/255 --failpercent 0.1 --hardfail 1"
  "quantize16|quantize ${sixteen[*]}|--fail 3/255 --failpercent 0.1 --hardfail 1"
  "draco|draco|--fail 16/255 --failpercent 5 --hardfail 1"
  "meshopt|meshopt|--fail 16/255 --failpercent 5 --hardfail 1"
  "webp|webp|--fail 16/255 --failpercent 5 --hardfail 1"
)

# Every file glTF-Transform makes, in one Node process (gltf_transform_each.mjs runs the CLI's own command line once
# per line: the same bytes as one `gltf-transform` a file, without loading the CLI 80 times); glTF-Transform's own
# failure is the test's failure.
package=$(cd "$(dirname "$(readlink -f "$transform")")/.." && pwd)
commands=$work/commands.tsv
: >"$commands"
encoding() {  # encoding OUT COMMAND ARGS...: one line of the commands file
  local out=$1 command=$2
  shift 2
  local IFS=$'\t'
  echo "$command"$'\t'"$source"$'\t'"$out${*:+$'\t'$*}" >>"$commands"
}
scenes=()
for model in "${models[@]}"; do
  source=$assets/$model
  [[ -f $source ]] || fail "missing sample model $source"
  name=$(basename "${model%.*}")
  encoding "$work/$name.copy.glb" copy
  scenes+=("$work/$name.copy.glb")
  for variant in "${variants[@]}"; do
    IFS='|' read -r label command _ <<<"$variant"
    # shellcheck disable=SC2086  # the command and its options are words
    encoding "$work/$name.$label.glb" $command
    scenes+=("$work/$name.$label.glb")
  done
done
node "$(dirname "$0")/gltf_transform_each.mjs" "$package" "$commands" >"$work/gltf-transform.log" 2>&1 ||
  fail "$(tail -3 "$work/gltf-transform.log")"

# Every file rendered by one glint process, each to its own image (NAME.LABEL.png); a file glint cannot render is
# named in glint's error.
"$glint" render "${scenes[@]}" -W 320 -H 240 -o "$work/{stem}.png" >/dev/null 2>"$work/render.err" ||
  fail "glint cannot render every file: $(grep -v 'views failed' "$work/render.err" | head -3)"

compared=0
for model in "${models[@]}"; do
  name=$(basename "${model%.*}")
  for variant in "${variants[@]}"; do
    IFS='|' read -r label _ thresholds <<<"$variant"
    # shellcheck disable=SC2086
    if ! report=$("$glint" compare "$work/$name.$label.png" "$work/$name.copy.png" $thresholds --no-perceptual 2>&1); then
      fail "$name $label: differs from the uncompressed copy beyond $thresholds: $report"
    fi
    echo "$name $label: $(grep -m1 -oE 'max error [0-9]+/255' <<<"$report") $(grep -m1 -oE 'PSNR [0-9.]+ dB' <<<"$report")"
    compared=$((compared + 1))
  done
done
echo "compressed_variants_test: $compared variants of ${#models[@]} models within their bounds"
