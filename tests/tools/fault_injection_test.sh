#!/usr/bin/env bash
# Faults on every write and read path (docs/robustness.md, "Bad and hostile files"): each must end with its documented
# exit code, one error line (and at most a hint), the previous outputs untouched and no partial or temporary file left;
# an interrupted write leaves the old file or the new one, never a torn one. Real faults where this machine allows
# them (a small or read-only tmpfs in a private mount namespace, a folder the user cannot write), and always the
# same faults through the LD_PRELOAD library tests/tools/fault_shim.c, so that nothing is skipped silently.
# Usage: fault_injection_test.sh GLINT FAULT_SHIM WORK_DIR
set -u
glint=$(realpath "$1") shim=$(realpath "$2")
rm -rf "$3" && mkdir -p "$3"
work=$(realpath "$3")
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
note() { echo "fault_injection_test: $*"; }

# run EXPECTED_EXIT LABEL [VAR=VALUE...] -- GLINT_ARGS...: runs glint (with the shim when a GLINT_FAULT_ variable is
# given), checks the exit code and that stderr is one error line and at most one hint line; leaves stderr in $err.
run() {
  local expected=$1 label=$2
  shift 2
  local environment=()
  while [[ $1 != -- ]]; do environment+=("$1"); shift; done
  shift
  local preload=()
  [[ " ${environment[*]-} " == *GLINT_FAULT_* ]] && preload=(LD_PRELOAD="$shim")
  set +e
  err=$(env "${preload[@]}" "${environment[@]}" "$glint" "$@" 2>&1 >/dev/null)
  code=$?
  set -e
  [[ $code -eq $expected ]] || fail "$label: exit $code, expected $expected: $err"
  if [[ $expected -ne 0 ]]; then
    local errors hints others
    # Lines of glint's own besides the error and its hint; a library's chatter (a libEGL warning) is not glint's.
    errors=$(grep -c '^glint: error: ' <<<"$err" || true)
    hints=$(grep -c '^glint: hint: ' <<<"$err" || true)
    others=$(grep '^glint: ' <<<"$err" | grep -vc -e '^glint: error: ' -e '^glint: hint: ' -e '^glint: warning: ' || true)
    [[ $errors -eq 1 && $hints -le 1 && $others -eq 0 ]] || fail "$label: not one error line: $err"
    [[ $err != *.glint-* ]] || fail "$label: the message names a temporary file, not the output: $err"
  fi
}

# keep FOLDER FILE...: FILE holds what it held before ("old FILE"); no temporary is left in FOLDER.
keep() {
  local folder=$1 file
  shift
  for file in "$@"; do [[ $(cat "$folder/$file" 2>/dev/null) == "old $file" ]] || fail "$label_now: $file was touched"; done
  local left
  left=$(ls -A "$folder" | grep -F '.glint-' || true)
  [[ -z $left ]] || fail "$label_now: temporary files left in $folder: $left"
}
old() { local folder=$1 file; shift; for file in "$@"; do printf 'old %s' "$file" >"$folder/$file"; done; }

set -e
small=(-W 64 -H 48)

# --- Output folder read-only --------------------------------------------------------------------------------------
folder=$work/read-only && mkdir -p "$folder" && old "$folder" out.png
label_now="read-only folder (shim)"
run 5 "$label_now" GLINT_FAULT_READ_ONLY="$folder/" -- render "${small[@]}" -o "$folder/out.png"
grep -q "Read-only file system" <<<"$err" || fail "$label_now: the system's reason is not named: $err"
keep "$folder" out.png

# A folder this user really cannot write: as root, a tmpfs remounted read-only in a private mount namespace.
can_mount=0
if [[ $(id -u) -eq 0 ]] && unshare -m true 2>/dev/null &&
  unshare -m sh -c "mount -t tmpfs -o size=64k tmpfs '$work' 2>/dev/null" 2>/dev/null; then
  can_mount=1
fi
if [[ $(id -u) -ne 0 ]]; then
  folder=$work/unwritable && mkdir -p "$folder" && old "$folder" out.png && chmod 555 "$folder"
  label_now="unwritable folder"
  run 5 "$label_now" -- render "${small[@]}" -o "$folder/out.png"
  keep "$folder" out.png
  chmod 755 "$folder"
  note "real read-only fault: a folder without write permission"
elif [[ $can_mount -eq 1 ]]; then
  folder=$work/ro-mount && mkdir -p "$folder"
  set +e
  inside=$(unshare -m bash -c "
    mount -t tmpfs -o size=256k tmpfs '$folder' && printf 'old out.png' >'$folder/out.png' &&
      mount -o remount,ro '$folder' || exit 90
    '$glint' render ${small[*]} -o '$folder/out.png' 2>&1 >/dev/null; code=\$?
    echo \"exit=\$code\"; echo \"content=\$(cat '$folder/out.png')\"; echo \"files=\$(ls -A '$folder' | tr '\n' ' ')\"")
  set -e
  grep -q '^exit=5$' <<<"$inside" || fail "read-only tmpfs: $inside"
  grep -q '^content=old out.png$' <<<"$inside" || fail "read-only tmpfs: the old output changed: $inside"
  grep -q '^files=out.png $' <<<"$inside" || fail "read-only tmpfs: files left: $inside"
  note "real read-only fault: a tmpfs remounted read-only in a private mount namespace"
else
  note "no real read-only fault here (root without mount rights): the shim's EROFS above stands for it"
fi

# --- Disk full ----------------------------------------------------------------------------------------------------
folder=$work/full && mkdir -p "$folder" && old "$folder" out.png out.exr out.tif out.jpg
for output in out.png out.exr out.tif out.jpg; do
  label_now="disk full, $output (shim)"
  run 5 "$label_now" GLINT_FAULT_DISK_FULL="$folder/.out.glint-" -- render "${small[@]}" -o "$folder/$output"
  # libtiff says only that it could not open the file it failed to write its header to; glint adds errno's reason.
  grep -q "No space left on device" <<<"$err" ||
    fail "$label_now: the system's reason is not named: $err"
  keep "$folder" out.png out.exr out.tif out.jpg
done
if [[ $can_mount -eq 1 ]]; then
  folder=$work/full-mount && mkdir -p "$folder"
  for output in out.png out.exr; do
    exr_type=() && [[ $output == *.exr ]] && exr_type=(--exr-type float)  # the option applies to EXR alone
    set +e
    inside=$(unshare -m bash -c "
      mount -t tmpfs -o size=32k tmpfs '$folder' || exit 90
      printf 'old $output' >'$folder/$output'
      '$glint' render -W 1024 -H 768 ${exr_type[*]} -o '$folder/$output' 2>&1 >/dev/null; code=\$?
      echo \"exit=\$code\"; echo \"content=\$(cat '$folder/$output')\"; echo \"files=\$(ls -A '$folder' | tr '\n' ' ')\"")
    set -e
    grep -q '^exit=5$' <<<"$inside" || fail "full tmpfs, $output: $inside"
    grep -q "^content=old $output\$" <<<"$inside" || fail "full tmpfs, $output: the old output changed"
    grep -q "^files=$output \$" <<<"$inside" || fail "full tmpfs, $output: files left: $inside"
  done
  note "real disk-full fault: a 32 KiB tmpfs in a private mount namespace"
else
  note "no real disk-full fault here (no mount rights): the shim's /dev/full above stands for it"
fi

# --- The output path is a folder -----------------------------------------------------------------------------------
folder=$work/is-folder && mkdir -p "$folder/out.png" && old "$folder" other.png
label_now="output is a folder"
run 5 "$label_now" -- render "${small[@]}" -o "$folder/out.png" -o "$folder/other.png"
grep -q "is a folder" <<<"$err" || fail "$label_now: $err"
keep "$folder" other.png
[[ -d $folder/out.png && -z $(ls -A "$folder/out.png") ]] || fail "$label_now: the folder was changed"

# --- Two outputs, the second fails ---------------------------------------------------------------------------------
folder=$work/second && mkdir -p "$folder" && old "$folder" a.png b.exr
label_now="second of two outputs fails (shim)"
run 5 "$label_now" GLINT_FAULT_DISK_FULL="$folder/.b.glint-" -- render "${small[@]}" -o "$folder/a.png" -o "$folder/b.exr"
keep "$folder" a.png b.exr

# --- A texture that vanishes or is truncated after glint read it; a corrupted one -----------------------------------
# The loader opens a texture once, beneath the scene's folder, and the renderer decodes those bytes (docs/robustness.md,
# "Bad and hostile files"): a second open, which the shim would make find the file gone or cut in half, never comes.
folder=$work/texture && mkdir -p "$folder/out"
"$glint" render -W 64 -H 64 -o "$folder/wood.png" >/dev/null
cat >"$folder/scene.json" <<'JSON'
{"glint": 1, "image": {"width": 48, "height": 36}, "camera": {"position": [0, 0, 4]},
 "textures": {"wood": {"file": "wood.png"}}, "materials": {"m": {"texture": "wood"}},
 "meshes": {"cube": {"builtin": "cube"}},
 "lights": [{"type": "point", "position": [1, 2, 3]}],
 "instances": [{"mesh": "cube", "material": "m"}]}
JSON
"$glint" render "$folder/scene.json" -o "$folder/out/good.png" >/dev/null || fail "the textured scene does not render"
for fault in VANISH TRUNCATE; do
  "$glint" render -W 64 -H 64 -o "$folder/wood.png" >/dev/null
  label_now="texture ${fault,,}s after it was read (shim)"
  run 0 "$label_now" GLINT_FAULT_$fault=wood.png -- render "$folder/scene.json" -o "$folder/out/out.png"
  cmp -s "$folder/out/good.png" "$folder/out/out.png" || fail "$label_now: not the image of the texture as read"
done
old "$folder/out" out.png
"$glint" render -W 64 -H 64 -o "$folder/wood.png" >/dev/null
# A pixel budget (--max-texture-pixels): the 64 x 64 texture passes at 4096 and is refused at 4095.
label_now="texture over --max-texture-pixels"
run 3 "$label_now" -- render "$folder/scene.json" --max-texture-pixels 4095 -o "$folder/out/out.png"
grep -q "wood.png: cannot decode image: cannot read PNG: 64 x 64 is more than the 4095 pixels" <<<"$err" ||
  fail "$label_now: $err"
keep "$folder/out" out.png
run 0 "texture within --max-texture-pixels" -- render "$folder/scene.json" --max-texture-pixels 4096 -o "$folder/out/fits.png"
run 2 "--max-texture-pixels 0" -- render "$folder/scene.json" --max-texture-pixels 0 -o "$folder/out/never.png"
# Flip bytes inside the image data: the chunk's CRC no longer matches.
size=$(stat -c %s "$folder/wood.png")
printf '\xde\xad\xbe\xef' | dd of="$folder/wood.png" bs=1 seek=$((size / 2)) conv=notrunc status=none
label_now="corrupted texture"
run 3 "$label_now" -- render "$folder/scene.json" -o "$folder/out/out.png"
grep -q "wood.png" <<<"$err" || fail "$label_now: the texture is not named: $err"
keep "$folder/out" out.png
# A corrupted image given to compare.
"$glint" render "${small[@]}" -o "$folder/a.exr" >/dev/null
cp "$folder/a.exr" "$folder/b.exr"
size=$(stat -c %s "$folder/b.exr")
head -c $((size * 2 / 3)) "$folder/a.exr" >"$folder/b.exr"
label_now="truncated EXR to compare"
run 3 "$label_now" -- compare "$folder/a.exr" "$folder/b.exr"
grep -q "b.exr" <<<"$err" || fail "$label_now: the file is not named: $err"

# --- SIGKILL while a large EXR is written: the old file or the new one, never a torn one ---------------------------
folder=$work/killed && mkdir -p "$folder"
big=(-W 1600 -H 1200 --precision rgba32f --exr-type float --ssaa 1)
"$glint" render "${small[@]}" -o "$folder/old.exr" >/dev/null
"$glint" render "${big[@]}" -o "$folder/new.exr" >/dev/null
"$glint" render "${big[@]}" -o "$folder/again.exr" >/dev/null
cmp -s "$folder/new.exr" "$folder/again.exr" || fail "two renders of the large EXR differ: the kill test cannot tell"
mid_write=0 torn=0 kills=0
for trial in 1 2 3 4 5 6 7 8; do
  cp "$folder/old.exr" "$folder/out.exr"
  "$glint" render "${big[@]}" -o "$folder/out.exr" >/dev/null 2>&1 &
  pid=$!
  if ((trial <= 5)); then
    # Kill as soon as the temporary holds data: mid-write.
    for _ in $(seq 1 2000); do
      temporary=$(ls -A "$folder" | grep -F '.out.glint-' | head -1 || true)
      [[ -n $temporary && -s $folder/$temporary ]] && break
      sleep 0.002
    done
  else
    sleep "0.$((trial * 7))"  # at other moments of the render
  fi
  kill -9 "$pid" 2>/dev/null && kills=$((kills + 1))
  wait "$pid" 2>/dev/null || true
  leftover=$(ls -A "$folder" | grep -F '.out.glint-' || true)
  [[ -n $leftover && -s $folder/$leftover ]] && mid_write=$((mid_write + 1))
  if ! cmp -s "$folder/out.exr" "$folder/old.exr" && ! cmp -s "$folder/out.exr" "$folder/new.exr"; then
    torn=$((torn + 1))
    fail "SIGKILL trial $trial: out.exr is neither the old file nor the new one"
  fi
  # A killed process cannot remove its temporary: it is hidden (.out.glint-XXXXXX.exr) and never the output.
  for name in $leftover; do rm -f "$folder/$name"; done
done
((mid_write >= 1)) || fail "no SIGKILL landed while the EXR was being written ($kills kills)"
note "SIGKILL: $kills kills, $mid_write while the EXR was being written, $torn torn outputs"

# --- An unavailable back-end forced with --backend ------------------------------------------------------------------
folder=$work/backend && mkdir -p "$folder" && old "$folder" out.png
label_now="--backend osmesa without libOSMesa (shim)"
run 4 "$label_now" GLINT_FAULT_NO_LIBRARY=libOSMesa -- render --backend osmesa "${small[@]}" -o "$folder/out.png"
grep -q "libOSMesa" <<<"$err" || fail "$label_now: $err"
keep "$folder" out.png
for backend in egl-surfaceless egl-device auto; do
  label_now="--backend $backend without an EGL vendor or libOSMesa"
  run 4 "$label_now" __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json GLINT_FAULT_NO_LIBRARY=libOSMesa -- \
    render --backend "$backend" "${small[@]}" -o "$folder/out.png"
  keep "$folder" out.png
done

# --- The GL context lost during a frame ---------------------------------------------------------------------------
folder=$work/context && mkdir -p "$folder" && old "$folder" out.png
label_now="context lost (shim)"
run 4 "$label_now" GLINT_FAULT_CONTEXT_LOST=always -- render "${small[@]}" -o "$folder/out.png"
grep -q "context was lost" <<<"$err" || fail "$label_now: $err"
keep "$folder" out.png
# In a batch, the job whose frame was lost fails and the next ones render with a new context.
printf '{"outputs": ["%s/job{index}.png"], "width": 32, "height": 24}\n' "$folder" "$folder" "$folder" >"$folder/jobs.jsonl"
set +e
lines=$(cd "$folder" && LD_PRELOAD="$shim" GLINT_FAULT_CONTEXT_LOST=once "$glint" batch jobs.jsonl 2>/dev/null)
code=$?
set -e
[[ $code -eq 1 ]] || fail "batch with a lost context: exit $code, expected 1"
statuses=$(python3 -c 'import json, sys; print(" ".join(json.loads(l)["status"] for l in sys.stdin if l.strip()))' <<<"$lines")
[[ $statuses == "failed ok ok" ]] || fail "batch with a lost context: statuses '$statuses', expected 'failed ok ok'"
[[ ! -e $folder/job0.png && -s $folder/job1.png && -s $folder/job2.png ]] || fail "batch with a lost context: files"
[[ -z $(ls -A "$folder" | grep -F '.glint-' || true) ]] || fail "batch with a lost context: temporary files left"

if ((failures > 0)); then
  echo "fault_injection_test: $failures failure(s)" >&2
  exit 1
fi
note "ok"
