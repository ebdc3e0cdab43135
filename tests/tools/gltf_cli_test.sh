#!/usr/bin/env bash
# glTF through the real binary: a URI that leaves the scene's folder is refused (exit 3, the glTF path named,
# an existing output untouched) unless --allow-external; a broken file is one line and exit 3; --camera
# and --scene out of range are usage errors; `info` reports what was loaded. Usage: gltf_cli_test.sh GLINT WORK
set -eu
glint=$1 work=$2
rm -rf "$work" && mkdir -p "$work/model"
fail() { echo "gltf_cli_test: $*" >&2; exit 1; }

# One triangle, (0,0,0) (1,0,0) (0,1,0), in a .bin beside the model's folder.
printf '\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0' >"$work/outside.bin"
cp "$work/outside.bin" "$work/model/inside.bin"
model() {  # model FILE URI
  cat >"$1" <<JSON
{"asset": {"version": "2.0"},
 "buffers": [{"byteLength": 36, "uri": "$2"}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
 "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
JSON
}
model "$work/model/escape.gltf" "../outside.bin"
model "$work/model/absolute.gltf" "$work/outside.bin"
model "$work/model/good.gltf" "inside.bin"
printf 'keep me' >"$work/out.png"

for scene in escape absolute; do
  set +e
  output=$("$glint" render "$work/model/$scene.gltf" -W 32 -H 24 -o "$work/out.png" 2>&1); code=$?
  set -e
  [[ $code -eq 3 ]] || fail "$scene: exited $code, expected 3: $output"
  grep -Eq "^glint: error: [^ ]*$scene.gltf: /buffers/0/uri: URI " <<<"$output" || fail "$scene: message: $output"
  grep -q -- "--allow-external" <<<"$output" || fail "$scene: no hint at --allow-external: $output"
  [[ $(cat "$work/out.png") == "keep me" ]] || fail "$scene: the refused render touched the output"
  "$glint" render "$work/model/$scene.gltf" --allow-external -W 32 -H 24 -o "$work/$scene.png" >/dev/null ||
    fail "$scene: --allow-external did not let it read $work/outside.bin"
done
"$glint" render "$work/model/good.gltf" -W 32 -H 24 -o "$work/good.png" >/dev/null || fail "a valid model failed"

# A truncated GLB: exit 3, exactly one line naming the file.
head -c 20 "$work/model/good.gltf" >"$work/broken.glb"
set +e
output=$("$glint" render "$work/broken.glb" -o "$work/broken.png" 2>&1); code=$?
set -e
[[ $code -eq 3 ]] || fail "broken.glb: exited $code, expected 3"
[[ $(wc -l <<<"$output") -eq 1 ]] || fail "broken.glb: more than one line: $output"
grep -Eq "^glint: error: [^ ]*broken.glb: GLB: " <<<"$output" || fail "broken.glb: message: $output"
[[ ! -e $work/broken.png ]] || fail "broken.glb: an output was written"

set +e
"$glint" render "$work/model/good.gltf" --camera 3 -o "$work/x.png" >/dev/null 2>&1; code=$?
[[ $code -eq 2 ]] || fail "--camera 3 on a file without cameras exited $code, expected 2"
"$glint" render "$work/model/good.gltf" --scene 1 -o "$work/x.png" >/dev/null 2>&1; code=$?
[[ $code -eq 2 ]] || fail "--scene 1 on a file with one scene exited $code, expected 2"
set -e

"$glint" info "$work/model/good.gltf" | grep -q "^loaded     images: 0 in the file" || fail "info does not report loading"

# Extensions used but not required that glint lacks: one warning line, the render goes on; info lists them. The same
# extension required: exit 3 naming it.
sed 's/"asset": {"version": "2.0"},/"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_sheen", "KHR_xmp_json_ld"],/' \
  "$work/model/good.gltf" >"$work/model/sheen.gltf"
output=$("$glint" render "$work/model/sheen.gltf" -W 32 -H 24 -o "$work/sheen.png" 2>&1) || fail "sheen.gltf: $output"
[[ $(grep -c "^glint: warning: " <<<"$output") -eq 1 ]] || fail "sheen.gltf: not one warning: $output"
grep -q "ignoring extensions glint does not implement: KHR_materials_sheen, KHR_xmp_json_ld" <<<"$output" ||
  fail "sheen.gltf: warning: $output"
"$glint" info "$work/model/sheen.gltf" 2>/dev/null |
  grep -q "^loaded     extensions: implemented none; ignored KHR_materials_sheen, KHR_xmp_json_ld" ||
  fail "info does not list the ignored extensions"
sed 's/"extensionsUsed": \["KHR_materials_sheen", "KHR_xmp_json_ld"\],/&"extensionsRequired": ["KHR_materials_sheen"],/' \
  "$work/model/sheen.gltf" >"$work/model/sheen_required.gltf"
set +e
output=$("$glint" render "$work/model/sheen_required.gltf" -o "$work/x.png" 2>&1); code=$?
set -e
[[ $code -eq 3 ]] || fail "a required KHR_materials_sheen exited $code, expected 3: $output"
grep -q "/extensionsRequired/0: the file requires extension 'KHR_materials_sheen'" <<<"$output" || fail "message: $output"
echo "gltf_cli_test: ok"
