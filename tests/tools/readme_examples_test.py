#!/usr/bin/env python3
"""Every command of the README's sh code blocks runs (issue 29 §2; docs/dev/testing.md, "README examples").

Each command line of a ```sh block (but the two set-up commands, `bash scripts/setup.sh ...`) is run by bash with
`glint` resolved to GLINT (its folder first on PATH), in a fresh folder holding a copy of the repository's scenes/,
with a timeout. It must exit 0, or with the code its comment gives as "# exit N ...", and write the plain files its
-o options name. Files a command names that are not there are made first: glTF models copied from ASSETS_DIR (the
shared Khronos sample models), images rendered by glint, a manifest of small jobs, and a JSON scene the README shows
in a ```json block after naming it (`first.json`). Without ASSETS_DIR the commands that need a model are skipped,
each with a note; when every command is skipped the test exits 77 (CTest's SKIP_RETURN_CODE).

A command that fails because of a bug in glint, not in the README, goes into KNOWN_FAILURES with the reason: it still
runs, and its failure is printed as a warning instead of failing the test (and its passing as a note to remove it).

Usage: readme_examples_test.py GLINT README [ASSETS_DIR]
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

GLINT = os.path.abspath(sys.argv[1])
README = os.path.abspath(sys.argv[2])
ASSETS = sys.argv[3] if len(sys.argv) > 3 else os.environ.get("GLINT_ASSETS_DIR", "")
REPO = os.path.dirname(README)
TIMEOUT_S = 60

# The sample models standing in for the model files the examples name (paths under ASSETS_DIR).
MODELS = {"b.glb": "glb/BoxInterleaved.glb"}
DEFAULT_MODEL = {".glb": "glb/Duck.glb", ".gltf": "gltf/Box.gltf"}
# Options whose next argument is a file glint writes, not one it reads.
OUTPUT_OPTIONS = {"-o", "--output", "--diff", "--mask", "--junit", "--report", "--csv", "--plot"}
INPUT_EXTENSIONS = (".glb", ".gltf", ".png", ".exr", ".tif", ".jpg", ".jsonl", ".json")

# Commands that fail because of a glint bug (a substring of the command: the reason). Empty when none does.
KNOWN_FAILURES = {}


def split_comment(line):
    """The command and its trailing comment: a # after white space outside quotes starts the comment."""
    quote = None
    for index, char in enumerate(line):
        if quote:
            if char == quote:
                quote = None
        elif char in "'\"":
            quote = char
        elif char == "#" and (index == 0 or line[index - 1].isspace()):
            return line[:index].rstrip(), line[index + 1:].strip()
    return line.rstrip(), ""


def readme_blocks(text, language):
    return re.findall(r"^```" + language + r"\n(.*?)^```", text, re.S | re.M)


def commands(text):
    found = []
    for block in readme_blocks(text, "sh"):
        pending = ""
        for line in block.split("\n"):
            if line.rstrip().endswith("\\"):
                pending += line.rstrip()[:-1] + " "
                continue
            line, pending = pending + line, ""
            command, comment = split_comment(line)
            if not command or command.startswith("bash scripts/setup.sh"):
                continue
            expected = re.match(r"exit (\d+)\b", comment)
            found.append((command, int(expected.group(1)) if expected else 0))
    return found


def json_scenes(text):
    """{name: content} of the ```json blocks the README introduces by a file name (`first.json`) just before."""
    scenes = {}
    for found in re.finditer(r"^```json\n(.*?)^```", text, re.S | re.M):
        before = text[max(0, found.start() - 400):found.start()].rstrip().split("\n\n")[-1]
        names = re.findall(r"`([\w.-]+\.json)`", before)
        if names:
            scenes[names[-1]] = found.group(1)
    return scenes


def inputs_of(arguments):
    """The files a command reads: arguments with an input extension that no output option precedes."""
    names = []
    for index, argument in enumerate(arguments):
        if argument.endswith(INPUT_EXTENSIONS) and "{" not in argument and \
                (index == 0 or arguments[index - 1] not in OUTPUT_OPTIONS) and "=" not in argument:
            names.append(argument)
    return names


def outputs_of(arguments):
    return [arguments[index + 1] for index, argument in enumerate(arguments[:-1])
            if argument in ("-o", "--output") and "{" not in arguments[index + 1]]


def provide(name, folder, scenes, env):
    """Make the input `name` in `folder`; None when made, else why it could not be."""
    path = os.path.join(folder, name)
    if os.path.exists(path):
        return None
    os.makedirs(os.path.dirname(path), exist_ok=True)
    extension = os.path.splitext(name)[1]
    if extension in (".glb", ".gltf"):
        source = os.path.join(ASSETS, MODELS.get(os.path.basename(name), DEFAULT_MODEL[extension]))
        if not ASSETS or not os.path.isfile(source):
            return f"{name} stands for a shared sample model, and {source or 'ASSETS_DIR'} is absent"
        if extension == ".gltf":  # its buffers and images beside it
            for sibling in glob.glob(os.path.join(os.path.dirname(source), "*")):
                if not sibling.endswith(".gltf"):
                    shutil.copy(sibling, os.path.dirname(path))
        shutil.copy(source, path)
    elif extension in (".png", ".exr", ".tif", ".jpg"):
        made = subprocess.run([GLINT, "render", "-W", "160", "-H", "120", "-o", path], env=env, capture_output=True,
                              text=True, timeout=TIMEOUT_S)
        if made.returncode != 0:
            return f"could not render the input {name}: {made.stderr.strip()}"
    elif extension == ".jsonl":
        with open(path, "w", encoding="utf-8") as manifest:
            for job in range(8):
                manifest.write(f'{{"outputs": ["out/{{index}}.png"], "width": 160, "height": 120, '
                               f'"look_from": [{job - 4}, 2, 6]}}\n')
    elif extension == ".json" and os.path.basename(name) in scenes:
        with open(path, "w", encoding="utf-8") as scene:
            scene.write(scenes[os.path.basename(name)])
    else:
        return f"{name} is named but neither in the repository nor made by this test"
    return None


def main():
    text = open(README, encoding="utf-8").read()
    examples = commands(text)
    scenes = json_scenes(text)
    env = dict(os.environ, PATH=os.path.dirname(GLINT) + os.pathsep + os.environ.get("PATH", ""))
    work = tempfile.mkdtemp(prefix="glint-readme-")
    failures, skipped, ran = [], 0, 0
    started = time.monotonic()
    try:
        for number, (command, expected) in enumerate(examples):
            folder = os.path.join(work, f"{number:02}")
            shutil.copytree(os.path.join(REPO, "scenes"), os.path.join(folder, "scenes"),
                            ignore=shutil.ignore_patterns("*.md"))
            arguments = shlex.split(command)
            missing = [why for why in (provide(name, folder, scenes, env) for name in inputs_of(arguments)) if why]
            if missing:
                print(f"SKIP  {command}\n      ({'; '.join(missing)})")
                skipped += 1
                continue
            known = next((reason for part, reason in KNOWN_FAILURES.items() if part in command), None)
            begin = time.monotonic()
            try:
                result = subprocess.run(["bash", "-c", command], cwd=folder, env=env, capture_output=True, text=True,
                                        timeout=TIMEOUT_S)
                code, stderr = result.returncode, result.stderr
            except subprocess.TimeoutExpired as timeout:
                code, stderr = None, f"timed out after {TIMEOUT_S} s; {timeout.stderr or ''}"
            seconds = time.monotonic() - begin
            ran += 1
            problem = None
            if code != expected:
                problem = f"exit {code}, expected {expected}"
            else:
                absent = [out for out in outputs_of(arguments) if not os.path.isfile(os.path.join(folder, out))]
                if absent:
                    problem = f"exit {code}, but did not write {', '.join(absent)}"
            if problem and known:
                print(f"WARN  {command}\n      known failure ({known}): {problem}\n      {stderr.strip()[-800:]}")
            elif problem:
                print(f"FAIL  {command}\n      {problem}\n      {stderr.strip()[-800:]}")
                failures.append(command)
            else:
                print(f"ok    {command}  ({seconds:.2f} s)")
                if known:
                    print(f"      note: listed in KNOWN_FAILURES ({known}) but passes: remove it from the list")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"readme_examples_test: {len(examples)} commands, {ran} run, {skipped} skipped, {len(failures)} failed "
          f"in {time.monotonic() - started:.1f} s")
    if failures:
        return 1
    if ran == 0:
        return 77
    return 0


sys.exit(main())
