#!/usr/bin/env bash
# glint compare's artefacts (--diff, --mask, --json, --report, --junit, --artefacts-on-failure, atomic writes) and
# the golden workflow of tests/tools/golden_test.sh end to end, on renders made here.
# Usage: compare_cli_test.sh GLINT WORK_DIR REPOSITORY_GOLDEN_DIR
set -u
glint=$1 work=$2 repository_golden=$3
tools=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$work" && mkdir -p "$work"
fail() { echo "compare_cli_test: $*" >&2; exit 1; }
json_field() { python3 -c 'import json,sys; v=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): v=v[int(k)] if isinstance(v, list) else v[k]
print(json.dumps(v) if not isinstance(v, str) else v)' "$1" "$2"; }

"$glint" render -W 64 -H 48 -o "$work/good.png" >/dev/null || fail "render failed"
"$glint" render -W 64 -H 48 --set 'lights[0].position=[-4,0.5,4]' -o "$work/moved.png" >/dev/null || fail "render failed"

# The defaults catch what docs/compare.md says they catch, against the repository's crates golden: a light moved by 0.2
# and a camera turned by 1 degree; the same render passes.
"$glint" render --quality preview -W 200 -H 150 -o "$work/crates.png" >/dev/null
"$glint" compare "$work/crates.png" "$repository_golden/crates.png" >/dev/null || fail "the crates render does not match its golden"
"$glint" render --quality preview -W 200 -H 150 --set 'lights[0].position=[-4,0.2,4]' -o "$work/light.png" >/dev/null
"$glint" compare "$work/light.png" "$repository_golden/crates.png" >/dev/null && fail "a light moved by 0.2 passed"
"$glint" render --quality preview -W 200 -H 150 --set 'camera.yaw_deg=1' -o "$work/turned.png" >/dev/null
"$glint" compare "$work/turned.png" "$repository_golden/crates.png" >/dev/null && fail "a camera turned by 1 degree passed"

# Any format OpenImageIO reads: the TIFF of the same render holds the same (dithered) 8-bit codes as its PNG.
"$glint" render -W 64 -H 48 -o "$work/same.png" -o "$work/same.tif" >/dev/null || fail "render failed"
"$glint" compare "$work/same.tif" "$work/same.png" | grep -q "^PASS: identical" || fail "a TIFF and the PNG of one render differ"

# A failing pair with every artefact.
"$glint" compare "$work/moved.png" "$work/good.png" --diff "$work/diff.png" --mask "$work/mask.exr" \
  --report "$work/report.json" --junit "$work/junit.xml" --name case.moved >"$work/text.txt"
code=$?
[[ $code -eq 1 ]] || fail "a moved light exited $code, expected 1"
grep -q "^FAILURE: " "$work/text.txt" || fail "no FAILURE line: $(cat "$work/text.txt")"
grep -q "diff image: $work/diff.png" "$work/text.txt" || fail "the diff image's path is not printed"
for artefact in diff.png mask.exr report.json junit.xml; do [[ -s $work/$artefact ]] || fail "$artefact not written"; done
[[ $(json_field "$work/report.json" verdict) == fail ]] || fail "report verdict is not fail"
reason=$(json_field "$work/report.json" reason)
[[ $reason == hard_fail || $reason == too_many_failures ]] || fail "report reason: $reason"
[[ $(json_field "$work/report.json" artefacts.diff) == "$work/diff.png" ]] || fail "report does not name the diff"
[[ $(json_field "$work/report.json" metrics.max_error.levels) != 0 ]] || fail "report has no max error"
"$glint" compare "$work/diff.png" "$work/diff.png" >/dev/null || fail "the heat map is not a readable image"
python3 -c 'import sys, xml.dom.minidom as m; d=m.parse(sys.argv[1]); c=d.getElementsByTagName("testcase")[0]
assert c.getAttribute("name") == "case.moved", c.getAttribute("name")
f=c.getElementsByTagName("failure"); assert f and f[0].getAttribute("type") == sys.argv[2]' "$work/junit.xml" "$reason" ||
  fail "the JUnit file is not what a CI system reads: $(cat "$work/junit.xml")"

# --json on stdout is one object; a passing pair's JUnit case has no <failure>.
"$glint" compare "$work/good.png" "$work/good.png" --json --junit "$work/pass.xml" >"$work/pass.json" || fail "identical images did not pass"
[[ $(json_field "$work/pass.json" verdict) == pass ]] || fail "identical images: verdict $(json_field "$work/pass.json" verdict)"
[[ $(json_field "$work/pass.json" metrics.psnr) == null ]] || fail "identical images have a finite PSNR"
python3 -c 'import sys, xml.dom.minidom as m; assert not m.parse(sys.argv[1]).getElementsByTagName("failure")' "$work/pass.xml" ||
  fail "a pass was reported as a JUnit failure"

# --artefacts-on-failure writes nothing for a pass, and nothing is left of the reserved temporaries.
rm -f "$work/diff.png"
"$glint" compare "$work/good.png" "$work/good.png" --diff "$work/diff.png" --artefacts-on-failure >/dev/null || fail "pass failed"
[[ ! -e $work/diff.png ]] || fail "--artefacts-on-failure wrote a diff for a pass"
ls -A "$work" | grep -q glint- && fail "temporary files left behind: $(ls -A "$work")"

# A missing golden is still a test case: exit 3, and the --junit and --report files say which file and why.
"$glint" compare "$work/good.png" "$work/no-such-golden.png" --junit "$work/missing.xml" --report "$work/missing.json" \
  --name case.missing >/dev/null 2>&1
code=$?
[[ $code -eq 3 ]] || fail "a missing golden exited $code, expected 3"
[[ $(json_field "$work/missing.json" reason) == missing_input ]] || fail "report reason: $(cat "$work/missing.json")"
python3 -c 'import sys, xml.dom.minidom as m; c=m.parse(sys.argv[1]).getElementsByTagName("testcase")[0]
assert c.getAttribute("name") == "case.missing"
f=c.getElementsByTagName("failure"); assert f and "no-such-golden.png" in f[0].getAttribute("message")' "$work/missing.xml" ||
  fail "the JUnit file of a missing golden: $(cat "$work/missing.xml" 2>&1)"

# Skipped artefacts are said to be skipped, and why.
"$glint" compare "$work/good.png" "$work/good.png" --diff "$work/diff.png" --artefacts-on-failure |
  grep -q -- "--diff/--mask not written: the images pass and --artefacts-on-failure is set" ||
  fail "a skipped diff is not reported"

# An unwritable artefact (exit 5) is found before anything is written: an existing diff stays as it was.
printf 'keep me' >"$work/keep.png"
"$glint" compare "$work/moved.png" "$work/good.png" --diff "$work/keep.png" --mask "/dev/null/mask.png" >/dev/null 2>&1
code=$?
[[ $code -eq 5 ]] || fail "an unwritable mask exited $code, expected 5"
[[ $(cat "$work/keep.png") == "keep me" ]] || fail "a failed compare replaced an existing diff"

# The golden workflow on a golden folder of its own: a missing golden fails and leaves the candidate ...
golden=$work/golden run=$work/run
mkdir -p "$golden"
case_test() { "$tools/golden_test.sh" "$glint" "$golden" "$run" probe probe "png exr" "" -W 64 -H 48 "$@"; }
case_test >"$work/missing.txt" 2>&1 && fail "a missing golden passed"
grep -q "missing $golden/probe.png; the candidate is $run/probe.png" "$work/missing.txt" || fail "missing golden: $(cat "$work/missing.txt")"
[[ -s $run/probe.png ]] || fail "the candidate was not left"
grep -q "missing golden" "$run/report.html" || fail "the HTML report does not list the missing golden"
# ... --failing accepts it with a manifest of the environment ...
GLINT_UPDATE_GOLDENS=failing case_test >/dev/null 2>&1 || fail "accepting the missing golden failed"
for file in probe.png probe.exr probe.json; do [[ -s $golden/$file ]] || fail "$file was not written into $golden"; done
[[ $(json_field "$golden/probe.json" scene) == builtin:crates ]] || fail "manifest scene: $(json_field "$golden/probe.json" scene)"
[[ $(json_field "$golden/probe.json" render_arguments) == "-W 64 -H 48" ]] || fail "manifest arguments"
json_field "$golden/probe.json" environment.gl_renderer | grep -q . || fail "manifest has no GL renderer"
json_field "$golden/probe.json" environment.cpu | grep -q . || fail "manifest has no CPU"
# ... after which the case passes and the report is empty again ...
case_test >/dev/null 2>&1 || fail "the accepted golden does not pass"
grep -q "no failures recorded" "$run/report.html" || fail "the report still lists a failure"
# ... a regression fails with actual, heat map, mask and report ...
"$glint" render -W 64 -H 48 --set 'lights[0].position=[-4,0.5,4]' -o "$golden/probe.png" >/dev/null
case_test >"$work/regression.txt" 2>&1 && fail "a regression passed"
grep -q "heat map $run/probe.png.diff.png, mask $run/probe.png.mask.png" "$work/regression.txt" ||
  fail "the artefacts' paths are not printed: $(cat "$work/regression.txt")"
for file in probe.png.diff.png probe.png.mask.png junit/probe.png.xml; do [[ -s $run/$file ]] || fail "$file not left in $run"; done
[[ ! -e $run/probe.exr.diff.png ]] || fail "the passing EXR left a diff"
grep -q 'src="probe.png.diff.png"' "$run/report.html" || fail "the HTML report does not show the heat map"
# ... and a renderer's own folder (golden/<renderer>/) takes precedence over golden/.
renderer=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["gl"]["renderer"].split()[0].lower())' "$run/probe.render.json")
mkdir -p "$golden/$renderer" && cp "$run/probe.png" "$run/probe.exr" "$golden/$renderer/"
case_test >/dev/null 2>&1 || fail "golden/$renderer/ was not preferred over golden/"
echo "compare_cli_test: all checks passed"
