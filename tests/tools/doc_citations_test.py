#!/usr/bin/env python3
"""Every citation of the documentation leads somewhere (issue 29 §7).

Code comments, tests and the docs themselves cite a page by path and a section by its heading: a docs path ending
in .md, or README, followed by a comma and the heading in double quotes (docs/dev/coding-style.md, "Comments"). This
test finds every such citation in the source tree (comment lines joined, so a citation may wrap), and fails when the
file does not exist or has no heading with that text (backticks and case aside). A path named without a section must
exist. It also checks every relative link [text](path#anchor) of README.md, scenes/README.md and docs/**/*.md: the
file must exist and the anchor must be one of its headings, as GitHub makes anchors of them.

Usage: doc_citations_test.py REPO_ROOT
"""
import bisect
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
SELF = os.path.abspath(__file__)
SOURCE_ROOTS = ["renderer", "cli", "shaders", "tests", "bench", "tools", "scripts", "include", "python", "cmake",
                ".ci", "CMakeLists.txt", "Dockerfile", "README.md", "scenes/README.md", "docs"]
SKIPPED_DIRS = {".git", "regressions", "seeds", "__pycache__"}

# A line's comment marker, taken off when lines are joined so that a citation wrapped in a comment reads whole.
CONTINUATION = re.compile(r"\n[ \t]*(?://+!?|#+'?|\*(?!\*)|--|;+)?[ \t]*")
# A docs page or README, then a comma (or not) and a quoted section; quotes may be escaped inside a C++ string.
CITATION = re.compile(r"(?P<path>(?:\bscenes/)?\bREADME(?:\.md)?|\bdocs/[\w./-]+\.md)`?\)?,?\s+"
                      r"\\?\"(?P<section>[^\"\\]{1,100})\\?\"")
BARE_PATH = re.compile(r"\bdocs/[\w./-]+\.md\b")
LINK = re.compile(r"!?\[(?P<text>[^\]]*)\]\((?P<target>[^)\s]+)\)")


def source_files():
    for root in SOURCE_ROOTS:
        path = os.path.join(ROOT, root)
        if os.path.isfile(path):
            yield path
            continue
        for folder, dirs, files in os.walk(path):
            dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("build")]
            for name in files:
                yield os.path.join(folder, name)


def read_text(path):
    if os.path.abspath(path) == SELF or os.path.getsize(path) > 2_000_000:
        return None
    with open(path, "rb") as f:
        data = f.read()
    if b"\0" in data:
        return None
    return data.decode("utf-8", errors="replace")


def normalise(heading):
    return " ".join(heading.replace("`", "").split()).casefold()


def github_anchor(heading):
    text = heading.strip().lower().replace("`", "")
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


_headings = {}


def headings(md_path):
    """The headings of a markdown file (outside code blocks): their normalised texts and GitHub anchors."""
    if md_path not in _headings:
        texts, anchors, seen = set(), set(), {}
        in_code = False
        with open(md_path, encoding="utf-8") as f:
            for line in f:
                if line.lstrip().startswith("```"):
                    in_code = not in_code
                    continue
                found = None if in_code else re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
                if found:
                    title = found.group(1)
                    texts.add(normalise(title))
                    anchor = github_anchor(title)
                    count = seen.get(anchor, 0)
                    seen[anchor] = count + 1
                    anchors.add(anchor if count == 0 else f"{anchor}-{count}")
        _headings[md_path] = (texts, anchors)
    return _headings[md_path]


def cited_file(path, citing_file):
    if path.startswith("README"):
        return os.path.join(ROOT, "README.md")
    if path == "scenes/README.md" or path.startswith("docs/"):
        return os.path.join(ROOT, path)
    return os.path.join(os.path.dirname(citing_file), path)


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def check_citations(problems):
    checked = 0
    for path in source_files():
        text = read_text(path)
        if text is None:
            continue
        relative = os.path.relpath(path, ROOT)
        # Join the lines, remembering where each piece of the joined text starts in the file.
        pieces, piece_starts, source_starts, position, last = [], [], [], 0, 0
        for found in list(CONTINUATION.finditer(text)) + [None]:
            end = found.start() if found else len(text)
            for piece, source in ((text[last:end], last), (" " if found else "", end)):
                pieces.append(piece)
                piece_starts.append(position)
                source_starts.append(source)
                position += len(piece)
            last = found.end() if found else len(text)
        flat = "".join(pieces)

        def source_line(offset):
            index = bisect.bisect_right(piece_starts, offset) - 1
            return line_of(text, source_starts[index] + offset - piece_starts[index])

        for found in CITATION.finditer(flat):
            target = cited_file(found.group("path"), path)
            checked += 1
            where = f"{relative}:{source_line(found.start())}"
            citation = f'{found.group("path")}, "{found.group("section")}"'
            if not os.path.isfile(target):
                problems.append(f"{where}: {citation}: no file {os.path.relpath(target, ROOT)}")
            elif normalise(found.group("section")) not in headings(target)[0]:
                problems.append(f"{where}: {citation}: {os.path.relpath(target, ROOT)} has no such heading")
        for found in BARE_PATH.finditer(text):
            checked += 1
            if not os.path.isfile(os.path.join(ROOT, found.group(0))):
                problems.append(f"{relative}:{line_of(text, found.start())}: {found.group(0)}: no such file")
    return checked


def markdown_files():
    yield os.path.join(ROOT, "README.md")
    yield os.path.join(ROOT, "scenes", "README.md")
    for folder, dirs, files in os.walk(os.path.join(ROOT, "docs")):
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(folder, name)


def check_links(problems):
    checked = 0
    for path in markdown_files():
        if not os.path.isfile(path):
            continue
        relative = os.path.relpath(path, ROOT)
        in_code = False
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            if line.lstrip().startswith("```"):
                in_code = not in_code
                continue
            if in_code:
                continue
            for found in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
                target = found.group("target")
                if re.match(r"[a-z]+:", target):  # https:, mailto:
                    continue
                checked += 1
                file_part, _, anchor = target.partition("#")
                linked = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
                where = f"{relative}:{number}: ({target})"
                if not os.path.exists(linked):
                    problems.append(f"{where}: no file {os.path.relpath(linked, ROOT)}")
                elif anchor and (not linked.endswith(".md") or anchor not in headings(linked)[1]):
                    problems.append(f"{where}: no heading with the anchor #{anchor} in {os.path.relpath(linked, ROOT)}")
    return checked


problems = []
citations = check_citations(problems)
links = check_links(problems)
for problem in problems:
    print(problem)
print(f"doc_citations_test: {citations} citations and {links} links checked, {len(problems)} broken")
sys.exit(1 if problems or citations < 100 else 0)
