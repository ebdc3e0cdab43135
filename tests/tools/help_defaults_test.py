#!/usr/bin/env python3
"""`glint render --help` and the README's options table say the same defaults (issue 10.9).

For every option whose --help line shows "[default: X]", the README table row naming that option must show X
in its default column (backticks and the README's "×" spelling aside). Usage: help_defaults_test.py GLINT README
"""
import re
import subprocess
import sys

glint, readme = sys.argv[1], sys.argv[2]
help_text = subprocess.run([glint, "render", "--help"], check=True, capture_output=True, text=True).stdout
# Options wrap onto a second line when their value list is long; join each option with its description.
entries = re.split(r"\n(?=  -)", help_text)
defaults = {}
for entry in entries:
    flags = re.findall(r"(?<![\w-])--[a-z][a-z-]*", entry.split("  ", 2)[1] if entry.count("  ") > 1 else entry)
    found = re.search(r"\[default: (.*?)\]\s*$", " ".join(entry.split()))
    if flags and found:
        defaults[flags[0]] = found.group(1)

# Table cells, split on the pipes that are not escaped inside a cell ("`--backend auto\\|osmesa`").
rows = [re.split(r"(?<!\\)\|", line.rstrip())[1:-1] for line in open(readme, encoding="utf-8")
        if line.startswith("| `-")]
problems = []
checked = 0
for flag, default in sorted(defaults.items()):
    row = next((r for r in rows if re.search(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", r[0])), None)
    if row is None:
        problems.append(f"{flag}: no row in the README's options table")
        continue
    readme_default = row[-1].replace("`", "").replace("×", "x").strip()
    wanted = default.replace("`", "").replace("×", "x")
    checked += 1
    if wanted not in readme_default:
        problems.append(f"{flag}: --help says [default: {default}], the README '{readme_default}'")
for problem in problems:
    print(problem)
print(f"help_defaults_test: {checked} defaults checked, {len(problems)} differ")
sys.exit(1 if problems or checked < 15 else 0)
