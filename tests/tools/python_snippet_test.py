#!/usr/bin/env python3
"""The Python snippet of docs/passes.md ("From Python"), run as a user would run it: glint writes frame.exr and
frame.json with the command the page shows, and the page's snippet loads them with OpenImageIO and numpy and checks
one re-projection. Where Debian's python3-openimageio is not installed, a stand-in module with the calls the snippet
makes (ImageInput.open, spec().channelindex, read_image, close) reads the same EXR through OpenImageIO's oiiotool,
as an uncompressed float32 TIFF. The check can fail, and is shown to: with the camera record of another view the snippet must raise.
Usage: python_snippet_test.py GLINT DOCS_PASSES_MD WORK_DIR (with Debian's /usr/bin/python3, which has numpy)
"""
import os
import re
import shutil
import subprocess
import sys

STAND_IN = r'''
"""A stand-in for OpenImageIO's Python module (python_snippet_test.py): the calls docs/passes.md makes, through
oiiotool, as an uncompressed float32 TIFF."""
import re
import struct
import subprocess

import numpy as np


def read_float_tiff(path):
    """The pixels of an uncompressed, interleaved float32 TIFF (what oiiotool writes with -d float
    --compression none), top row first."""
    data = open(path, "rb").read()
    order = {b"II": "<", b"MM": ">"}[data[:2]]
    (ifd,) = struct.unpack(order + "I", data[4:8])
    (count,) = struct.unpack(order + "H", data[ifd:ifd + 2])
    tags = {}
    for i in range(count):
        tag, kind, n, value = struct.unpack(order + "HHI4s", data[ifd + 2 + 12 * i:ifd + 14 + 12 * i])
        code, size = {3: ("H", 2)}.get(kind, ("I", 4))
        raw = value if n * size <= 4 else data[struct.unpack(order + "I", value)[0]:][:n * size]
        tags[tag] = struct.unpack(order + code * n, raw[:n * size])
    width, height, channels = tags[256][0], tags[257][0], tags[277][0]
    assert tags[259][0] == 1 and tags[339][0] == 3 and set(tags[258]) == {32}, "uncompressed float32 only"
    assert tags.get(284, (1,))[0] == 1, "interleaved channels only"
    strips = b"".join(data[o:o + c] for o, c in zip(tags[273], tags[279]))
    return np.frombuffer(strips, order + "f4", width * height * channels).reshape(height, width, channels)


class ImageSpec:
    def __init__(self, names, width, height):
        self.channelnames, self.width, self.height, self.nchannels = names, width, height, len(names)

    def channelindex(self, name):
        return self.channelnames.index(name) if name in self.channelnames else -1


class ImageInput:
    @staticmethod
    def open(path):
        return ImageInput(path)

    def __init__(self, path):
        self.path = path
        info = subprocess.run(["oiiotool", "--info", "-v", path], check=True, capture_output=True, text=True).stdout
        names = re.search(r"channel list: (.*)", info).group(1).split(", ")
        width, height = map(int, re.search(r"(\d+) x\s+(\d+)", info).groups())
        self._spec = ImageSpec([n.split(" (")[0] for n in names], width, height)

    def spec(self):
        return self._spec

    def read_image(self, format="float"):
        assert format == "float", format
        tiff = self.path + ".stand-in.tif"
        subprocess.run(["oiiotool", self.path, "-d", "float", "--compression", "none", "-o", tiff], check=True)
        return read_float_tiff(tiff)

    def close(self):
        pass

'''


def section(markdown, heading):
    start = markdown.index(heading)
    following = markdown.find("\n#", start + len(heading))
    return markdown[start:following if following >= 0 else len(markdown)]


def main():
    glint, page, work = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    if not shutil.which("oiiotool"):
        print("SKIP: oiiotool is not installed")
        return 77
    text = section(open(page, encoding="utf-8").read(), "### From Python")
    command = re.search(r"```sh\n(glint [^\n]*)\n```", text).group(1).split()
    snippet = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    env = dict(os.environ)
    try:
        import OpenImageIO  # noqa: F401
        module = "OpenImageIO"
    except ImportError:
        os.makedirs(os.path.join(work, "stand_in"))
        with open(os.path.join(work, "stand_in", "OpenImageIO.py"), "w") as out:
            out.write(STAND_IN)
        env["PYTHONPATH"] = os.path.join(work, "stand_in") + os.pathsep + env.get("PYTHONPATH", "")
        module = "a stand-in reading through oiiotool (python3-openimageio is not installed)"
    subprocess.run([glint] + command[1:], cwd=work, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(work, "snippet.py"), "w") as out:
        out.write(snippet)
    ran = subprocess.run([sys.executable, "snippet.py"], cwd=work, env=env, capture_output=True, text=True)
    if ran.returncode != 0:
        print(f"python_snippet_test: the snippet failed on glint's files:\n{ran.stderr}", file=sys.stderr)
        return 1
    # The record of a camera moved sideways: the same pixel no longer re-projects onto itself.
    subprocess.run([glint, "render", "--look-from", "-3.5,0,17", "-o", "moved.png", "--camera-json", "frame.json"],
                   cwd=work, check=True, stdout=subprocess.DEVNULL)
    wrong = subprocess.run([sys.executable, "snippet.py"], cwd=work, env=env, capture_output=True, text=True)
    if wrong.returncode == 0 or "AssertionError" not in wrong.stderr:
        print(f"python_snippet_test: the snippet passed with another view's record:\n{wrong.stderr}", file=sys.stderr)
        return 1
    print(f"python_snippet_test: the snippet of {page} re-projects its pixel ({module}), and fails on another view")
    return 0


if __name__ == "__main__":
    sys.exit(main())
