#!/usr/bin/env bash
# glint execs itself once with glibc.malloc.hugetlb=1 (cli/memory.h; docs/dev/architecture.md, "Memory"): its heap is
# then mapped in transparent huge pages, the image is the same byte for byte, and GLINT_HUGE_PAGES=0 or the user's own
# GLIBC_TUNABLES setting turns it off. Skipped where the kernel offers no transparent huge pages.
# Usage: huge_pages_test.sh GLINT WORK_DIR
set -eu
glint=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
modes=$(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null || true)
[[ -n $modes && $modes != *"[never]"* ]] || { echo "SKIP: no transparent huge pages here ($modes)"; exit 77; }
fail() { echo "huge_pages_test: $*" >&2; exit 1; }
# One value of the "memory" object of --json.
memory() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['memory'][sys.argv[2]])" "$1" "$2"; }

"$glint" render --json -o "$work/on.png" > "$work/on.json"
[[ $(memory "$work/on.json" malloc_huge_pages) == True ]] || fail "malloc_huge_pages is not true by default"
(( $(memory "$work/on.json" anon_huge_pages_kb) > 0 )) || fail "no huge pages mapped after the default render"

GLINT_HUGE_PAGES=0 "$glint" render --json -o "$work/off.png" > "$work/off.json"
[[ $(memory "$work/off.json" malloc_huge_pages) == False ]] || fail "GLINT_HUGE_PAGES=0 did not turn it off"
# Only where huge pages come on request alone does "off" mean none at all.
if [[ $modes == *"[madvise]"* ]]; then
  [[ $(memory "$work/off.json" anon_huge_pages_kb) == 0 ]] || fail "huge pages mapped with GLINT_HUGE_PAGES=0"
fi
GLIBC_TUNABLES=glibc.malloc.hugetlb=0 "$glint" render --json -o "$work/user.png" > "$work/user.json"
[[ $(memory "$work/user.json" malloc_huge_pages) == False ]] || fail "the user's glibc.malloc.hugetlb=0 was overridden"

cmp "$work/on.png" "$work/off.png" || fail "the image differs with huge pages"
echo "huge pages: $(memory "$work/on.json" anon_huge_pages_kb) kB mapped; off and on give the same image"
