#!/usr/bin/env python3
"""`glint SUB --help`, docs/cli.md and the man page name the same options with the same defaults (issues 10.9, 29).

For every subcommand (render, batch, info, compare, probe, tradeoff): every option `glint SUB --help` lists has a row in
docs/cli.md's option tables for that subcommand, and where --help shows a default ("[default: X]", or CLI11's "=X"),
the row's default column shows it too (backticks and "×" aside; a row of several options gives one default each,
separated by ";"). Every option row of those tables is in --help (no stale rows). A subcommand's tables are the ones in
its own section ("## glint SUB") and the shared ones its "Options:" sentence links to (#scene-options, ...). Every
option is named in the man page, and every exit code of docs/cli.md's "Exit codes" table is in its EXIT STATUS.

Usage: help_defaults_test.py GLINT CLI_MD MAN_PAGE
"""
import re
import subprocess
import sys

SUBCOMMANDS = ["render", "batch", "info", "compare", "probe", "tradeoff"]
glint, cli_md, man_page = sys.argv[1], sys.argv[2], sys.argv[3]


def normalise(text):
    return " ".join(text.replace("`", "").replace("×", "x").replace("\\|", "|").split())


def long_flags(text):
    return re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text)


def help_options(sub):
    """The options of `glint SUB --help`: {flag: default or None}."""
    text = subprocess.run([glint, sub, "--help"], check=True, capture_output=True, text=True).stdout
    options = {}
    # An option starts on a line "  -x,--name ..." or "  --name ..."; its description may wrap onto later lines.
    for entry in re.split(r"\n(?=  -)", text.split("Options:", 1)[1]):
        lines = entry.strip("\n").split("\n")
        found = re.match(r"\s*(\S.*?)(?:\s{2,}(.*))?$", lines[0])
        if not found:
            continue
        flag_column = found.group(1)
        flags = long_flags(flag_column)
        if not flags or flags[0] == "--help":
            continue
        description = " ".join([found.group(2) or ""] + [line.strip() for line in lines[1:]])
        default = re.search(r"\[default: (.*?)\]\s*$", description.strip())
        cli11_default = re.search(r"\b(?:TEXT|INT|UINT|FLOAT|NUMBER)(?::\S*?)?=(\S+)$", flag_column.strip())
        options[flags[0]] = default.group(1) if default else cli11_default.group(1) if cli11_default else None
    return options


def markdown_sections(path):
    """{anchor: (title, text)} of every '## ' section of a markdown file, as GitHub makes the anchors."""
    sections, title, body = {}, None, []
    for line in open(path, encoding="utf-8"):
        heading = re.match(r"##\s+(.*?)\s*$", line)
        if heading:
            if title is not None:
                sections[anchor(title)] = (title, "".join(body))
            title, body = heading.group(1), []
        elif title is not None:
            body.append(line)
    if title is not None:
        sections[anchor(title)] = (title, "".join(body))
    return sections


def anchor(title):
    return re.sub(r"[^\w\- ]", "", title.strip().lower().replace("`", "")).replace(" ", "-")


def option_rows(section_text):
    """{flag: default cell} of the option tables (| option | meaning | default |) in one section."""
    rows, in_table = {}, False
    for line in section_text.split("\n"):
        if re.match(r"\|\s*option\s*\|\s*meaning\s*\|\s*default\s*\|", line):
            in_table = True
            continue
        if not line.startswith("|"):
            in_table = False
            continue
        if not in_table or line.startswith("|---"):
            continue
        cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line.rstrip())[1:-1]]
        flags = long_flags(cells[0])
        parts = [part.strip() for part in cells[-1].split(";")]
        for index, flag in enumerate(flags):
            rows[flag] = parts[index] if len(parts) == len(flags) else cells[-1]
    return rows


def doc_options(sections, sub):
    title = f"glint {sub}"
    if anchor(title) not in sections:
        return None
    text = sections[anchor(title)][1]
    rows = option_rows(text)
    # The shared tables: the links of the sentence that says "Options:", up to its end ("these:", "this:").
    found = re.search(r"Options:(.*?)(?:these|this):", text, re.S)
    for linked in re.findall(r"\]\(#([\w-]+)\)", found.group(1) if found else ""):
        if linked in sections:
            rows.update(option_rows(sections[linked][1]))
    return rows


def man_text(path):
    text = open(path, encoding="utf-8").read()
    return re.sub(r"\\f[BIRP]|\\&", "", text).replace("\\-", "-").replace('\\(dq', '"')


sections = markdown_sections(cli_md)
man = man_text(man_page)
problems = []
checked = 0
for sub in SUBCOMMANDS:
    in_help = help_options(sub)
    in_docs = doc_options(sections, sub)
    if in_docs is None:
        problems.append(f"glint {sub}: no section '## glint {sub}' in {cli_md}")
        continue
    for flag, default in sorted(in_help.items()):
        if not re.search(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", man):
            problems.append(f"glint {sub} {flag}: not in the man page {man_page}")
        if flag not in in_docs:
            problems.append(f"glint {sub} {flag}: no row in {cli_md}'s tables for glint {sub}")
            continue
        checked += 1
        if default is not None and normalise(default) not in normalise(in_docs[flag]):
            problems.append(f"glint {sub} {flag}: --help says [default: {default}], {cli_md} '{in_docs[flag]}'")
    for flag in sorted(set(in_docs) - set(in_help)):
        problems.append(f"glint {sub} {flag}: a row in {cli_md}, but not an option of `glint {sub} --help`")

exit_codes = sections.get("exit-codes", ("", ""))[1]
man_status = man.split(".SH EXIT STATUS", 1)[-1].split(".SH", 1)[0]
for line in exit_codes.split("\n"):
    cells = re.split(r"\|", line)
    if len(cells) > 2 and re.fullmatch(r"[\d, ]+", cells[1].strip()):
        for code in re.findall(r"\d+", cells[1]):
            if not re.search(r"(?<!\d)" + code + r"(?!\d)", man_status):
                problems.append(f"exit code {code}: in {cli_md}'s 'Exit codes' table, "
                                f"not in the man page's EXIT STATUS")

for problem in problems:
    print(problem)
print(f"help_defaults_test: {checked} options of {len(SUBCOMMANDS)} subcommands checked against the docs and the man "
      f"page, {len(problems)} problems")
sys.exit(1 if problems or checked < 100 else 0)
