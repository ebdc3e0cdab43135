#!/usr/bin/env python3
"""Several images from one `glint render` (docs/cli.md, "Several images from one command"): several scenes, --orbit N,
--camera all, output templates, two views writing one file refused before anything renders, and a failed scene that
does not stop the others.

Usage: render_views_test.py GLINT WORK [ASSETS]. The --camera all check reads ASSETS/gltf/Cameras.gltf (the shared
Khronos sample models) and is skipped, saying so, where it is absent.
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import sys

from script_checks import check, failures

glint, work = sys.argv[1], sys.argv[2]
assets = sys.argv[3] if len(sys.argv) > 3 else ""
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scenes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes")


def render(*args):
    return subprocess.run([glint, "render", "-W", "64", "-H", "48", *args], capture_output=True, text=True)


def same(a, b):
    return subprocess.run([glint, "compare", a, b], capture_output=True, text=True).returncode == 0


def write_triangle_gltf(path, scene_count):
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    document = {"asset": {"version": "2.0"}, "scene": 0,
                "scenes": [{"nodes": [0]} for _ in range(scene_count)], "nodes": [{"mesh": 0}],
                "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
                "buffers": [{"byteLength": len(positions),
                             "uri": "data:application/octet-stream;base64," + base64.b64encode(positions).decode()}],
                "bufferViews": [{"buffer": 0, "byteLength": len(positions)}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                               "min": [0, 0, 0], "max": [1, 1, 0]}]}
    with open(path, "w", encoding="utf-8") as out:
        json.dump(document, out)


# --orbit: N files, view 0 the camera itself, the others elsewhere.
result = render("--orbit", "4", "-o", f"{work}/orbit_{{index:02}}.png")
check(result.returncode == 0, f"--orbit 4: {result.stderr}")
check(sorted(os.listdir(work)) == [f"orbit_{i:02}.png" for i in range(4)], f"four views: {os.listdir(work)}")
render("-o", f"{work}/plain.png")
check(same(f"{work}/orbit_00.png", f"{work}/plain.png"), "view 0 of the orbit is the scene's own camera")
check(not same(f"{work}/orbit_01.png", f"{work}/plain.png"), "view 1 is another view")

# Several scenes, one of them missing: the others are written, exit 1.
three_lights = os.path.join(scenes, "three_lights.json")
result = render(three_lights, f"{work}/no-such-scene.json", "-o", f"{work}/many_{{stem}}.png")
check(result.returncode == 1, f"a failed scene among several exits 1, got {result.returncode}")
check(os.path.exists(f"{work}/many_three_lights.png"), "the good scene is written")
check("no-such-scene.json: cannot read" in result.stderr and "1 of 2 views failed" in result.stderr, result.stderr)
# --json has an entry for every view, the failed one with its error (issue 29: it was left out).
result = render(three_lights, f"{work}/no-such-scene.json", "--json", "-o", f"{work}/many_{{stem}}.png")
reports = json.loads(result.stdout) if result.stdout.strip() else []
check([entry.get("status") for entry in reports] == ["ok", "failed"], f"--json entries: {result.stdout}")
check(len(reports) == 2 and reports[1].get("exit_code") == 3 and "cannot read" in reports[1].get("error", ""),
      f"the failed view's error: {reports}")

# Two views, one file: refused before anything is written.
result = render(three_lights, "--orbit", "2", "-o", f"{work}/clash.png")
check(result.returncode == 2 and "views 0 and 1 would both write" in result.stderr, f"clash: {result.stderr}")
check(not os.path.exists(f"{work}/clash.png"), "nothing written for a clash")
# --json: a failure before any view is planned is the command's entry, with its error (issue 29: stdout was empty).
result = render(three_lights, "--orbit", "2", "--json", "-o", f"{work}/clash.png")
entry = json.loads(result.stdout) if result.stdout.strip() else {}
check(result.returncode == 2 and entry.get("status") == "failed" and entry.get("exit_code") == 2
      and "would both write" in entry.get("error", "") and entry.get("warnings") == []
      and entry.get("scene") == three_lights,
      f"--json of a clash: {result.stdout!r}")
result = render(three_lights, three_lights, "--json", "-o", f"{work}/clash.png")
entry = json.loads(result.stdout) if result.stdout.strip() else {}
check(result.returncode == 2 and entry.get("status") == "failed" and "scene" not in entry,
      f"--json of a clash between two scenes names neither: {result.stdout!r}")
result = render("--orbit", "2", "--camera", "all", "-o", f"{work}/x{{index}}.png")
check(result.returncode == 2, "--orbit with --camera all is a usage error")
result = render("--camera", "all", "-o", f"{work}/x{{index}}.png")
check(result.returncode == 2 and "--camera applies to glTF files only" in result.stderr,
      f"--camera all on a JSON scene: {result.stderr}")
write_triangle_gltf(f"{work}/no-cameras.gltf", 1)
result = render(f"{work}/no-cameras.gltf", "--camera", "all", "-o", f"{work}/x{{index}}.png")
check(result.returncode == 2 and "has no cameras" in result.stderr, f"--camera all without cameras: {result.stderr}")

cameras = os.path.join(assets, "gltf", "Cameras.gltf")
if assets and os.path.exists(cameras):
    result = render(cameras, "--camera", "all", "-o", f"{work}/cam_{{camera}}.png")
    check(result.returncode == 0, f"--camera all: {result.stderr}")
    check(os.path.exists(f"{work}/cam_camera0.png") and os.path.exists(f"{work}/cam_camera1.png"),
          f"one image per camera: {sorted(os.listdir(work))}")
    render(cameras, "--camera", "1", "-o", f"{work}/one.png")
    check(same(f"{work}/cam_camera1.png", f"{work}/one.png"), "--camera all's second image is --camera 1's")
else:
    print("note: --camera all not checked: the shared sample models are absent")

# {scene} of an unnamed glTF scene is the file's stem (issue 29: it was "scene0", so two files in one command wrote one
# image); where a file has several unnamed scenes the index joins the stem.
os.makedirs(f"{work}/named")
write_triangle_gltf(f"{work}/first.gltf", 1)
write_triangle_gltf(f"{work}/second.gltf", 1)
write_triangle_gltf(f"{work}/pair.gltf", 2)
result = render(f"{work}/first.gltf", f"{work}/second.gltf", "-o", f"{work}/named/{{scene}}.png")
check(result.returncode == 0, f"two unnamed glTF scenes: {result.stderr}")
result = render(f"{work}/pair.gltf", "--scene", "1", "-o", f"{work}/named/{{scene}}.png")
check(result.returncode == 0, f"scene 1 of two unnamed: {result.stderr}")
check(sorted(os.listdir(f"{work}/named")) == ["first.png", "pair_scene1.png", "second.png"],
      f"{{scene}} of unnamed glTF scenes: {sorted(os.listdir(f'{work}/named'))}")

# The README's example as written: a folder the outputs name is made (issue 29: 16 "cannot write: No such file or
# directory" and exit 1); a folder that cannot be made (a file stands in its place) is one error, exit 5.
result = render("--orbit", "3", "-o", f"{work}/turn/deeper/{{index}}.png")
check(result.returncode == 0, f"--orbit into a missing folder: {result.stderr}")
check(sorted(os.listdir(f"{work}/turn/deeper")) == ["0.png", "1.png", "2.png"] if os.path.isdir(f"{work}/turn/deeper")
      else False, "--orbit into a missing folder: the folder was not made")
with open(f"{work}/a-file", "w", encoding="utf-8") as stand_in:
    stand_in.write("not a folder")
result = render("--orbit", "3", "-o", f"{work}/a-file/{{index}}.png")
check(result.returncode == 5 and result.stderr.count("glint: error:") == 1 and "Not a directory" in result.stderr,
      f"a folder that cannot be made: exit {result.returncode}: {result.stderr}")

if failures:
    sys.exit(f"{len(failures)} checks failed")
print("all view checks passed")
