#!/usr/bin/env bash
# File names need not be UTF-8 (a Latin-1 name from an old archive, a glTF URI percent-encoding any byte), but JSON
# must be: every report, JSON line and metadata block that names such a file writes its bad bytes as U+FFFD, and no
# command fails on it (docs/robustness.md, "Bad and hostile files"). Usage: non_utf8_names_test.sh GLINT SCENES_DIR
# WORK_DIR
set -u
glint=$1 scenes=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() {
  echo "non_utf8_names_test: $*" >&2
  exit 1
}
latin1=$'caf\xe9'
cp "$scenes/crates.json" "$latin1.json"

# A scene whose name is not UTF-8, rendered to every format that records the scene's name, with --json.
for output in out.png out.exr out.tif; do
  report=$("$glint" render "$latin1.json" -W 32 -H 24 -o "$latin1-$output" --json 2>err.txt) ||
    fail "render to $output exited $?: $(cat err.txt)"
  grep -q $'"scene": "caf\xef\xbf\xbd.json"' <<<"$report" || fail "render --json does not name the scene: $report"
  [[ -s $latin1-$output ]] || fail "no $output written"
done
"$glint" info "$latin1.json" --json >info.json 2>err.txt || fail "info --json exited $?: $(cat err.txt)"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' info.json || fail "info --json is not JSON"
"$glint" compare "$latin1-out.png" "$latin1-out.png" --json >compare.json 2>err.txt ||
  fail "compare --json exited $?: $(cat err.txt)"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' compare.json || fail "compare --json is not JSON"

# A --set value that is not UTF-8 (taken as a string, since it is not JSON) is an ordinary error, exit 3.
"$glint" render --set $'lights[0].attenuation=0.\xf45' -o never.png 2>err.txt
code=$?
[[ $code -eq 3 ]] || fail "--set with a non-UTF-8 value exited $code, expected 3: $(cat err.txt)"
grep -q "expected a number, got the string" err.txt || fail "--set: unexpected message: $(cat err.txt)"

# A batch job whose glTF names a buffer "%FF.bin", which does not exist: the job fails and its JSON line, which
# names the file, is written; the batch goes on and exits 1.
cat >bad.gltf <<'EOF'
{"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "%FF.bin"}]}
EOF
printf '{"scene": "bad.gltf", "outputs": ["bad.png"]}\n{"outputs": ["good.png"], "width": 16, "height": 12}\n' >jobs.jsonl
"$glint" batch jobs.jsonl >lines.jsonl 2>err.txt
code=$?
[[ $code -eq 1 ]] || fail "batch exited $code, expected 1: $(cat err.txt)"
python3 - lines.jsonl <<'EOF' || fail "batch JSON lines: $(cat lines.jsonl)"
import json, sys
lines = [json.loads(line) for line in open(sys.argv[1])]
assert [line["status"] for line in lines] == ["failed", "ok"], lines
assert "\ufffd.bin" in lines[0]["error"], lines[0]["error"]
EOF
[[ -s good.png && ! -e bad.png ]] || fail "batch outputs: $(ls -A)"
echo "non_utf8_names_test: ok"
