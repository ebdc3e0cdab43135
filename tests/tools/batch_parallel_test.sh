#!/bin/sh
# Issue 13.4a: GNU parallel runs 4 shards of a 40-job manifest, and the union of their outputs is the one-process
# batch's, byte for byte (docs/batch.md, "Sharding"). Skips (77) where GNU parallel is not installed.
# Usage: batch_parallel_test.sh GLINT WORK
set -eu
glint=$1
work=$2
if ! command -v parallel > /dev/null 2>&1; then
  echo "skipped: GNU parallel is not installed (apt-get install parallel)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/whole" "$work/sharded"
manifest="$work/jobs.jsonl"
sh "$(dirname "$0")/batch_jobs_40.sh" > "$manifest"

(cd "$work/whole" && "$glint" batch "$manifest" > whole.jsonl)
# What docs/batch.md shows: one glint batch a shard, 4 at a time.
(cd "$work/sharded" && parallel --will-cite --halt now,fail=1 -j 4 \
  "$glint" batch "$manifest" --shard {}/4 '>' shard{}.jsonl ::: 0 1 2 3)

status=0
count=0
for image in "$work/whole"/*.png; do
  name=$(basename "$image")
  count=$((count + 1))
  if ! cmp -s "$image" "$work/sharded/$name"; then
    echo "FAIL: $name differs between the one-process batch and the sharded one (or is missing)"
    status=1
  fi
done
sharded=$(ls "$work/sharded"/*.png | wc -l)
lines=$(cat "$work/sharded"/shard*.jsonl | grep -c '"status":"ok"')
if [ "$count" -ne 40 ] || [ "$sharded" -ne 40 ] || [ "$lines" -ne 40 ]; then
  echo "FAIL: expected 40 images and 40 ok jobs; whole $count, sharded $sharded, ok lines $lines"
  status=1
fi
[ $status -eq 0 ] && echo "the 4 shards' 40 images are the one-process batch's, byte for byte"
exit $status
