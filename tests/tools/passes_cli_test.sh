#!/usr/bin/env bash
# The ground-truth passes through the command line (docs/passes.md): a multi-layer EXR whose channels OpenImageIO's
# oiiotool lists by the names OpenEXR, Nuke and Blender use, from both engines; one file per pass through {pass}; the
# passes of a batch job and of every --orbit view; the ID mapping in the image's metadata; camera records; and the
# outputs that cannot hold passes refused before anything is written. Usage: passes_cli_test.sh GLINT FIXTURES WORK_DIR
set -eu
glint=$1 fixtures=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
command -v oiiotool >/dev/null || { echo "SKIP: oiiotool is not installed"; exit 77; }
fail() { echo "passes_cli_test: $*" >&2; exit 1; }
all=depth,distance,normal,geometric-normal,position,uv,instance_id,material_id,mesh_id,albedo,coverage
channels() { oiiotool --info -v "$1" | sed -n 's/^ *channel list: //p'; }
expected='R (half), G (half), B (half), Z (float), coverage (float), distance (float), instance_id (uint), material_id (uint), mesh_id (uint), N.X (float), N.Y (float), N.Z (float), Ng.X (float), Ng.Y (float), Ng.Z (float), P.X (float), P.Y (float), P.Z (float), albedo.R (float), albedo.G (float), albedo.B (float), uv.U (float), uv.V (float)'

# Every pass in one EXR, from each engine.
"$glint" render -W 40 -H 30 --pass "$all" -o gl.exr >/dev/null
[[ $(channels gl.exr) == "$expected" ]] || fail "GL EXR channels: $(channels gl.exr)"
"$glint" render -W 40 -H 30 --engine reference --reference-samples 1 --pass "$all" -o reference.exr >/dev/null
[[ $(channels reference.exr) == "$expected" ]] || fail "reference EXR channels: $(channels reference.exr)"
# The depth where the crates are: the camera is 17 from them, and they are 2 deep.
range=$(oiiotool gl.exr --ch Z --cut 10x10+15+10 --printstats | sed -n 's/^ *Stats Min: \([0-9.]*\) .*/\1/p')
awk -v z="$range" 'BEGIN { exit !(z > 14 && z < 18) }' || fail "depth at the centre is '$range', not 14 ... 18"
# The ID mapping is recorded with an ID pass.
oiiotool --info -v gl.exr | grep -q 'glint:ids: .*"instances"' || fail "gl.exr records no glint:ids"

# One file per pass, and the colour alone.
"$glint" render -W 40 -H 30 --pass depth --pass instance_id -o 'split_{pass}.exr' >/dev/null
# (oiiotool names the types only where they differ.)
[[ $(channels split_color.exr) == 'R, G, B' ]] || fail "split_color.exr: $(channels split_color.exr)"
[[ $(channels split_depth.exr) == 'Z' && $(oiiotool --info split_depth.exr) == *float* ]] || fail "split_depth.exr: $(channels split_depth.exr)"
[[ $(channels split_instance_id.exr) == 'instance_id' && $(oiiotool --info split_instance_id.exr) == *uint* ]] || fail "split_instance_id.exr"

# 16-bit PNGs: the IDs as they are, a depth over --depth-range (16 from the eye of 14 ... 20 is code 21845).
"$glint" render -W 40 -H 30 --pass depth,instance_id --depth-range 14,20 -o 'png_{pass}.png' >/dev/null
[[ $(oiiotool --info png_depth.png) == *"1 channel, uint16 png"* ]] || fail "png_depth.png: $(oiiotool --info png_depth.png)"
nearest=$(oiiotool png_depth.png --printstats | sed -n 's/^ *Stats Min: \([0-9]*\) .*/\1/p')
[[ $nearest == 21845 ]] || fail "png_depth.png's nearest code is $nearest, not 21845 (depth 16 over 14,20)"
most=$(oiiotool png_instance_id.png --printstats | sed -n 's/^ *Stats Max: \([0-9]*\) .*/\1/p')
[[ $most == 5 ]] || fail "png_instance_id.png's largest ID is $most, not 5 (the five crates)"
set +e
"$glint" render -W 16 -H 16 --pass depth -o 'no_range_{pass}.png' 2>err.txt; code=$?
set -e
[[ $code == 2 ]] && grep -q 'needs --depth-range' err.txt || fail "a depth PNG without a range: exit $code"

# A batch job's passes, and every view of an orbit.
printf '%s\n' '{"outputs": ["job.exr"], "width": 24, "height": 16, "pass": ["normal"]}' > jobs.jsonl
"$glint" batch jobs.jsonl >/dev/null
[[ $(channels job.exr) == 'R (half), G (half), B (half), N.X (float), N.Y (float), N.Z (float)' ]] ||
  fail "batch job.exr: $(channels job.exr)"
# A scene's render block asks for a pass of its own: a {pass} output names its file too, so --skip-existing sees
# that it is missing and renders the job again.
python3 -c "import json; scene = json.load(open('$(dirname "$0")/../../scenes/crates.json')); \
scene['render'] = {'pass': ['depth']}; json.dump(scene, open('block.json', 'w'))"
printf '%s\n' '{"scene": "block.json", "outputs": ["block_{pass}.exr"], "width": 16, "height": 12}' > block.jsonl
"$glint" batch block.jsonl >/dev/null
[[ -f block_color.exr && -f block_depth.exr ]] || fail "the render block's pass has no {pass} file: $(ls block_*)"
rm block_depth.exr
"$glint" batch block.jsonl --skip-existing >block.out
[[ -f block_depth.exr ]] && grep -q '"status":"ok"' block.out ||
  fail "--skip-existing skipped a job whose render-block pass file was missing: $(cat block.out)"
"$glint" render -W 24 -H 16 --orbit 2 --pass uv -o 'orbit_{index}_{pass}.exr' >/dev/null
for f in orbit_0_uv.exr orbit_1_uv.exr orbit_0_color.exr orbit_1_color.exr; do [[ -f $f ]] || fail "no $f"; done

# The camera record: one per view, its instances from an ID pass drawn for it and not written to the image.
"$glint" render -W 32 -H 24 --orbit 2 -o 'view_{index}.exr' --camera-json 'view_{index}.json' >/dev/null
for i in 0 1; do
  python3 - "view_$i.json" <<'PY' || fail "view_$i.json"
import json, sys
record = json.load(open(sys.argv[1]))
assert record["image"] == {"width": 32, "height": 24}, record["image"]
assert len(record["intrinsics"]["K"]) == 3 and record["intrinsics"]["projection"] == "perspective"
assert len(record["extrinsics"]["opencv"]["world_to_camera"]) == 4
seen = [i for i in record["instances"] if i["pixels"] > 0]
assert len(record["instances"]) == 5 and seen, record["instances"]
assert all(len(i["box_xywh"]) == 4 for i in seen)
PY
done
[[ $(channels view_0.exr) == 'R, G, B' ]] || fail "the record's ID pass was written: $(channels view_0.exr)"
# A glTF file's instances are named by their nodes (tests/gltf/fixtures: node_hierarchy).
"$glint" render "$fixtures/node_hierarchy.gltf" -W 16 -H 12 -o nodes.png --camera-json nodes.json >/dev/null
python3 -c "import json, sys; names = sorted(i['name'] for i in json.load(open('nodes.json'))['instances']); \
assert names == ['child (TRS) of a matrix', 'child (matrix)', 'grandchild (TRS)', 'parent (TRS)'], names" ||
  fail "nodes.json does not name the instances by their nodes"
printf '%s\n' '{"outputs": ["b.png"], "camera_json": "b.json", "width": 16, "height": 12}' > camera_jobs.jsonl
"$glint" batch camera_jobs.jsonl >/dev/null
[[ -s b.json ]] || fail "the batch job wrote no camera record"
set +e
"$glint" render -W 16 -H 16 -o c.png --camera-json 'c_{pass}.json' 2>err.txt; code=$?
set -e
[[ $code == 2 && ! -e c.png ]] || fail "--camera-json with {pass}: exit $code, $(cat err.txt)"

# Outputs that cannot hold the passes: refused (exit 2) before anything is written.
set +e
"$glint" render -W 16 -H 16 --pass depth -o refused.png 2>err.txt; code=$?
set -e
[[ $code == 2 ]] && grep -q 'only an EXR holds layers' err.txt || fail "a PNG with passes: exit $code, $(cat err.txt)"
# Beside an EXR that holds the passes, a PNG holds the colour alone.
"$glint" render -W 16 -H 16 --pass depth -o beside.exr -o beside.png >/dev/null
[[ $(channels beside.exr) == *"Z (float)"* && -f beside.png ]] || fail "an EXR and a PNG beside it"

set +e
"$glint" render -W 16 -H 16 --pass normal -o 'refused_{pass}.png' -o kept.exr 2>err.txt; code=$?
set -e
[[ $code == 2 ]] && grep -q 'only EXR holds' err.txt || fail "{pass} PNGs: exit $code, $(cat err.txt)"
[[ ! -e refused.png && ! -e refused_normal.png && ! -e kept.exr ]] || fail "a refused render left a file"
echo "passes_cli_test: all checks passed"
