#!/usr/bin/env bash
# glint's style check: clang-format (.clang-format) and clang-tidy (.clang-tidy) over the project's own code,
# the tracked .h/.cpp files under renderer/, cli/ and tests/. Changes nothing; exits non-zero on any finding.
#   scripts/check-style.sh [BUILD]          both checks; clang-tidy reads BUILD/compile_commands.json (default build/)
#   scripts/check-style.sh --format-only    clang-format only (needs no build)
#   scripts/check-style.sh --tidy-only [BUILD]
#   scripts/check-style.sh --changed REF ...  clang-tidy only on the .cpp files changed since the commit REF
#                                            (committed or not) and those that include a changed header;
#                                            clang-format checks every file either way (it takes seconds)
# BUILD must be configured with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON, which writes the compile database (configuring
# is enough: no checked file includes a generated header). clang-tidy runs CHECK_STYLE_JOBS files at a time (2).
# Exit status: 0 clean, 1 findings, 2 usage or set-up error.
set -euo pipefail

usage() {
  echo "usage: scripts/check-style.sh [--format-only | --tidy-only] [--changed REF] [BUILD]" >&2
  exit 2
}

run_format=1
run_tidy=1
build=
since=
while (($#)); do
  case "$1" in
    --format-only) run_tidy=0 ;;
    --tidy-only) run_format=0 ;;
    --changed)
      (($# >= 2)) || usage
      since=$2
      shift
      ;;
    -h | --help) usage ;;
    -*) usage ;;
    *)
      [[ -z $build ]] || usage
      build=$1
      ;;
  esac
  shift
done
((run_format || run_tidy)) || usage

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# A relative BUILD is relative to where the script was called from, like any other path argument.
build=${build:-$here/build}
[[ $build == /* ]] || build=$PWD/$build
jobs=${CHECK_STYLE_JOBS:-2}
cd "$here"

# The versions the repository's configuration files were written for come first: another clang-format formats
# differently, another clang-tidy has other checks.
pick() {
  local tool
  for tool in "$@"; do
    if command -v "$tool" >/dev/null; then
      echo "$tool"
      return
    fi
  done
  echo "check-style: none of $* found (apt-get install clang-format-14 clang-tidy-14)" >&2
  exit 2
}

git rev-parse --is-inside-work-tree >/dev/null 2>&1 || {
  echo "check-style: $here is not a git checkout: the files to check are the tracked ones" >&2
  exit 2
}

summary=()
status=0
start=$SECONDS

if ((run_format)); then
  clang_format=${CLANG_FORMAT:-$(pick clang-format-14 clang-format)}
  mapfile -t format_files < <(git ls-files -- 'renderer/*.h' 'renderer/*.cpp' 'cli/*.h' 'cli/*.cpp' 'tests/*.h' \
    'tests/*.cpp' 'bench/*.h' 'bench/*.cpp')
  format_log=$(mktemp)
  trap 'rm -f "$format_log"' EXIT
  "$clang_format" --dry-run --Werror "${format_files[@]}" >"$format_log" 2>&1 || true
  # One "FILE:LINE:COL: error: code should be clang-formatted" line per place that differs.
  violations=$(grep -e '-Wclang-format-violations' "$format_log" || true)
  places=$(grep -c . <<<"$violations" || true)
  # shellcheck disable=SC2001 # a pattern per line of many lines
  bad_files=$(sed 's/:[0-9]*:[0-9]*: .*//' <<<"$violations" | { grep . || true; } | sort -u | wc -l)
  other=$(grep -c -E '(^|: )error: ' "$format_log" || true)
  if ((other > places)); then
    # Not a formatting difference: an unreadable file or a bad .clang-format. Show it as it is.
    cat "$format_log" >&2
    summary+=("clang-format: FAILED to run, see above")
    status=1
  elif ((places)); then
    echo "${violations//"$here/"/}"
    summary+=("clang-format: $bad_files of ${#format_files[@]} files not formatted, $places places" \
      "($clang_format -i FILE fixes one)")
    status=1
  else
    summary+=("clang-format: ${#format_files[@]} files formatted")
  fi
fi

if ((run_tidy)); then
  clang_tidy=${CLANG_TIDY:-$(pick clang-tidy-14 clang-tidy)}
  database=$build/compile_commands.json
  if [[ ! -f $database ]]; then
    echo "check-style: no $database: configure with cmake -S . -B BUILD -DCMAKE_EXPORT_COMPILE_COMMANDS=ON" \
      "and pass BUILD" >&2
    exit 2
  fi
  mapfile -t sources < <(git ls-files -- 'renderer/*.cpp' 'cli/*.cpp' 'tests/*.cpp' 'bench/*.cpp')
  if [[ -n $since ]]; then
    git rev-parse --verify --quiet "$since^{commit}" >/dev/null || {
      echo "check-style: --changed $since: no such commit" >&2
      exit 2
    }
    # A whole run takes many minutes on two cores; a change needs only what it can affect: its own .cpp files
    # and every .cpp that includes one of its headers through any chain of the project's headers. A changed
    # .clang-tidy affects everything.
    mapfile -t sources < <(git diff --name-only "$since" -- | python3 -c '
import collections, os, re, subprocess, sys
changed = set(sys.stdin.read().split())
tracked = subprocess.run(["git", "ls-files", "--", "renderer", "cli", "tests"], capture_output=True, text=True,
                         check=True).stdout.split()
code = {f for f in tracked if f.endswith((".h", ".cpp"))}
if ".clang-tidy" in changed:
    affected = code
else:
    included_by = collections.defaultdict(set)
    for f in code:
        with open(f, errors="replace") as text:
            for name in re.findall(r"^\s*#\s*include\s*\x22([^\x22]+)\x22", text.read(), re.M):
                # Quoted includes are looked up beside the including file first, then from the repository root.
                for path in (os.path.normpath(os.path.join(os.path.dirname(f), name)), os.path.normpath(name)):
                    if path in code:
                        included_by[path].add(f)
                        break
    # A file whose change is comments alone (a moved document re-cited, a comment re-wrapped) cannot change what
    # clang-tidy says: every changed line, removed or added, is blank or a // comment (a NOLINT counts as code).
    def comments_only(f):
        diff = subprocess.run(["git", "diff", "-U0", sys.argv[1], "--", f], capture_output=True, text=True,
                              check=True).stdout.splitlines()
        lines = [line[1:].strip() for line in diff
                 if line[:1] in "+-" and not line.startswith(("+++", "---"))]
        return all(not line or (line.startswith("//") and "NOLINT" not in line) for line in lines)
    affected = {f for f in changed & code if not comments_only(f)}
    todo = list(affected)
    while todo:
        for user in included_by[todo.pop()] - affected:
            affected.add(user)
            todo.append(user)
print("\n".join(sorted(f for f in affected if f.endswith(".cpp"))))
' "$since")
  fi
  # Only the files the build compiles: a file missing from the database (a back-end or the tests switched off
  # at configure time) would be checked with guessed flags. Such files are named, not silently dropped.
  mapfile -t compiled < <(python3 -c '
import json, os, sys
for entry in json.load(open(sys.argv[1])):
    print(os.path.realpath(os.path.join(entry["directory"], entry["file"])))
' "$database")
  declare -A in_database=()
  for file in "${compiled[@]}"; do in_database[$file]=1; done
  tidy_files=()
  skipped=()
  for file in "${sources[@]}"; do
    [[ -n $file ]] || continue  # --changed with nothing to check prints one empty line
    if [[ -n ${in_database[$(realpath "$file")]:-} ]]; then tidy_files+=("$file"); else skipped+=("$file"); fi
  done
  ((${#skipped[@]} == 0)) || echo "check-style: not in $database, not checked: ${skipped[*]}" >&2

  tidy_out=$(mktemp -d)
  trap 'rm -f "${format_log:-}"; rm -rf "$tidy_out"' EXIT
  # One clang-tidy per file, $jobs at a time, each writing its own log (so that reports do not interleave) and
  # leaving a .failed marker when it exits non-zero (any finding: .clang-tidy makes every warning an error).
  # shellcheck disable=SC2016 # the script's $1.. are expanded by the sh that xargs starts
  ((${#tidy_files[@]} == 0)) || printf '%s\n' "${tidy_files[@]}" | xargs -d '\n' -P "$jobs" -I{} sh -c '
    log="$2/$(printf %s "$3" | tr / _).log"
    "$1" -p "$4" --quiet "$3" >"$log" 2>&1 || touch "$log.failed"
  ' check-style "$clang_tidy" "$tidy_out" {} "$build"
  failed=0
  for file in "${tidy_files[@]}"; do
    log=$tidy_out/$(printf %s "$file" | tr / _).log
    if [[ -e $log.failed ]]; then
      failed=$((failed + 1))
      # clang's own count of the warnings it hid in system headers is noise here.
      grep -v -E '^[0-9]+ warnings? generated\.$' "$log" | sed "s|$here/||g"
    fi
  done
  # A finding in a header is reported by every file that includes it: count each place once.
  findings=$(find "$tidy_out" -name '*.log' -exec cat {} + |
    { grep -E '^[^ ].*:[0-9]+:[0-9]+: (warning|error): ' || true; } | sort -u | wc -l)
  scope=
  [[ -z $since ]] || scope=" changed since $since"
  if ((failed)); then
    summary+=("clang-tidy: $findings finding(s), $failed of ${#tidy_files[@]} files$scope fail")
    status=1
  else
    summary+=("clang-tidy: ${#tidy_files[@]} files$scope clean")
  fi
fi

verdict=ok
((status == 0)) || verdict=FAILED
line="check-style: $verdict"
for part in "${summary[@]}"; do line+=" | $part"; done
echo "$line | $((SECONDS - start))s"
exit "$status"
