#!/usr/bin/env python3
"""An image's metadata makes it again (issue 29 §4; docs/cli.md, "What an image records"): the `glint:command` text
chunk of a PNG, run as it is with another -o, writes the same file byte for byte; `glint:settings` names only what
made the pixels (no msaa for the reference engine).

Usage: metadata_reproduces_test.py GLINT WORK
"""
import os
import shlex
import shutil
import struct
import subprocess
import sys

from script_checks import check, failures

glint, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scenes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenes")


def png_text(path):
    with open(path, "rb") as handle:
        data = handle.read()
    text, at = {}, 8
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        if kind == b"tEXt":
            key, value = data[at + 8:at + 8 + length].split(b"\0", 1)
            text[key.decode("latin-1")] = value.decode("latin-1")
        at += 12 + length
    return text


def remade(first, again):
    """Runs the glint:command of `first` with -o `again`; whether the two files are the same bytes."""
    command = png_text(first).get("glint:command", "")
    words = shlex.split(command)
    check(words[:2] == ["glint", "render"], f"{first}: glint:command is a glint render command: {command!r}")
    result = subprocess.run([glint, *words[1:], "-o", again], capture_output=True, text=True)
    check(result.returncode == 0, f"{command}: {result.stderr}")
    if result.returncode != 0:
        return False
    with open(first, "rb") as a, open(again, "rb") as b:
        return a.read() == b.read()


three_lights = os.path.join(scenes, "three_lights.json")
cases = {
    "set_and_camera": [three_lights, "-W", "40", "-H", "30", "--set", "lights[0].attenuation=0.05", "--set",
                       "materials.floor.shininess=10", "--look-from", "1, 2, 9", "--fov", "50", "--msaa", "1"],
    "reference": ["-W", "24", "-H", "18", "--engine", "reference", "--reference-samples", "2"],
    "encoding": ["-W", "32", "-H", "24", "--bit-depth", "16", "--transfer", "gamma", "--gamma", "1.8",
                 "--exposure", "0.5", "--background", "0.2,0.1,0", "--texture-filter", "anisotropic"],
}
for name, args in cases.items():
    first = os.path.join(work, f"{name}.png")
    result = subprocess.run([glint, "render", *args, "-o", first], capture_output=True, text=True)
    check(result.returncode == 0, f"{name}: {result.stderr}")
    if result.returncode == 0:
        check(remade(first, os.path.join(work, f"{name}_again.png")), f"{name}: the re-made image differs")
settings = png_text(os.path.join(work, "reference.png")).get("glint:settings", "")
check("msaa" not in settings and "reference_samples=2" in settings,
      f"the reference engine's settings name its samples, not the GL's: {settings!r}")

# An orbit view records the camera it was made from.
result = subprocess.run([glint, "render", "-W", "32", "-H", "24", "--orbit", "3", "-o", f"{work}/orbit_{{index}}.png"],
                        capture_output=True, text=True)
check(result.returncode == 0, f"--orbit 3: {result.stderr}")
check(remade(f"{work}/orbit_2.png", f"{work}/orbit_2_again.png"), "orbit view 2: the re-made image differs")

if failures:
    sys.exit(f"{len(failures)} checks failed")
print(f"metadata_reproduces_test: {len(cases) + 1} images re-made byte for byte from their glint:command")
