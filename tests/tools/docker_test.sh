#!/bin/sh
# Issue 13.5: the Dockerfile builds an image that runs `glint batch` as docs/batch.md's Kubernetes Indexed Job does
# (docs/install.md, "Installing"): four containers, each given its JOB_COMPLETION_INDEX, working in /data with the
# manifest and outputs on a mounted volume, together make the 40 images one glint batch on the host makes, byte for
# byte. The image holds the .deb and Debian's runtime packages only (no -dev package) and `glint probe` runs in it.
#
# Opt-in (it builds the image: ~15 minutes on 2 cores the first time): GLINT_DOCKER_TEST=1 and a Docker daemon;
# otherwise it skips (77) and says why. The Dockerfile's `FROM debian:12` must be pullable or already local (on a
# machine without a registry: `debootstrap --variant=minbase bookworm ROOT && tar -C ROOT -c . | docker import -
# debian:12`). The build runs with --network host, so that apt-get works without Docker's bridge.
# Usage: docker_test.sh GLINT SOURCE WORK
set -eu
glint=$1
source=$2
work=$3
if [ "${GLINT_DOCKER_TEST:-}" != 1 ]; then
  echo "skipped: set GLINT_DOCKER_TEST=1 to build the Docker image and run it (about 15 minutes)"
  exit 77
fi
if ! docker info > /dev/null 2>&1; then
  echo "skipped: no Docker daemon answers (docker info failed)"
  exit 77
fi
image="glint-test:$$"
rm -rf "$work"
mkdir -p "$work/whole" "$work/data"
trap 'docker image rm -f "$image" > /dev/null 2>&1 || true' EXIT

echo "-- docker build (from $source)"
docker build --network host -t "$image" "$source"

status=0
dev_packages=$(docker run --rm --entrypoint sh "$image" -c 'dpkg-query -W -f "\${Package}\n" | grep -- "-dev$" || true')
if [ -n "$dev_packages" ]; then
  echo "FAIL: the image holds build packages: $dev_packages"
  status=1
fi
docker run --rm --network none "$image" probe > "$work/probe.txt" || {
  echo "FAIL: glint probe failed in the image"
  status=1
}

# The Kubernetes Indexed Job of docs/batch.md, "Sharding": 4 completions, each `glint batch jobs.jsonl --shard auto
# --shard-count 4 --skip-existing` in /data; here one after another, as a node short of cores would run them.
sh "$(dirname "$0")/batch_jobs_40.sh" > "$work/data/jobs.jsonl"
cp "$work/data/jobs.jsonl" "$work/whole/jobs.jsonl"
index=0
while [ $index -lt 4 ]; do
  docker run --rm --network none -e JOB_COMPLETION_INDEX=$index -v "$work/data:/data" -w /data "$image" \
    batch jobs.jsonl --shard auto --shard-count 4 --skip-existing > "$work/shard$index.jsonl" || {
    echo "FAIL: the container with JOB_COMPLETION_INDEX=$index failed"
    status=1
  }
  index=$((index + 1))
done
(cd "$work/whole" && "$glint" batch jobs.jsonl > whole.jsonl)

count=0
for png in "$work/whole"/*.png; do
  name=$(basename "$png")
  count=$((count + 1))
  if ! cmp -s "$png" "$work/data/$name"; then
    echo "FAIL: $name differs between the host's batch and the containers' (or is missing)"
    status=1
  fi
done
made=$(ls "$work/data"/*.png | wc -l)
ok=$(cat "$work"/shard*.jsonl | grep -c '"status":"ok"' || true)
if [ "$count" -ne 40 ] || [ "$made" -ne 40 ] || [ "$ok" -ne 40 ]; then
  echo "FAIL: expected 40 images and 40 ok jobs; host $count, containers $made, ok lines $ok"
  status=1
fi
[ $status -eq 0 ] && echo "the image's 4 indexed containers made the host batch's 40 images, byte for byte ($(head -1 "$work/probe.txt"))"
exit $status
