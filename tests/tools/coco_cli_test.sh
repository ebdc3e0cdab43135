#!/usr/bin/env bash
# COCO annotations through the command line (docs/passes.md, "COCO"): every mask decodes (with pycocotools where it is
# installed, and always with the independent decoder below) to exactly the pixels of the instance ID pass; a batch
# sharded three ways and merged with glint coco merge is the very file one process writes; and the uses that cannot
# work are refused. Usage: coco_cli_test.sh GLINT WORK_DIR
set -eu
glint=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
cd "$work"
fail() { echo "coco_cli_test: $*" >&2; exit 1; }

# Three views with their ID passes as 16-bit PNGs, and the annotations of all three.
"$glint" render -W 48 -H 36 --orbit 3 --pass instance_id -o 'v{index}_{pass}.png' --coco views.json >/dev/null
python3 - views.json <<'PY' || fail "the masks are not the ID pass's pixels"
import json, struct, sys, zlib

def grey16_png(path):
    """The values of a 16-bit grey PNG whose rows are unfiltered (glint's pass PNGs), top row first."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert (depth, colour) == (16, 0), (depth, colour)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    stride = 1 + 2 * width
    rows = []
    for y in range(height):
        row = raw[y * stride:(y + 1) * stride]
        assert row[0] == 0, "filter type 0"
        rows.append([struct.unpack(">H", row[1 + 2 * x:3 + 2 * x])[0] for x in range(width)])
    return rows

def decode(counts_text, height, width):
    """COCO's compressed RLE (pycocotools' rleFrString), column by column, as a set of (x, y)."""
    counts, p = [], 0
    while p < len(counts_text):
        x, k, more = 0, 0, True
        while more:
            c = ord(counts_text[p]) - 48
            x |= (c & 0x1f) << (5 * k)
            more = bool(c & 0x20)
            p += 1
            k += 1
            if not more and (c & 0x10):
                x |= -1 << (5 * k)
        if len(counts) > 2:
            x += counts[-2]
        counts.append(x)
    pixels, at, value = set(), 0, 0
    for count in counts:
        if value:
            pixels.update((i // height, i % height) for i in range(at, at + count))
        at += count
        value = 1 - value
    assert at == width * height, (at, width, height)
    return pixels

document = json.load(open(sys.argv[1]))
assert [i["file_name"] for i in document["images"]] == ["v0_color.png", "v1_color.png", "v2_color.png"], document["images"]
try:
    from pycocotools import mask as coco_mask
except ImportError:
    coco_mask = None
checked = 0
for image in document["images"]:
    ids = grey16_png(image["file_name"].replace("_color", "_instance_id"))
    for annotation in (a for a in document["annotations"] if a["image_id"] == image["id"]):
        expected = {(x, y) for y, row in enumerate(ids) for x, v in enumerate(row) if v == annotation["glint_instance_id"]}
        h, w = annotation["segmentation"]["size"]
        assert decode(annotation["segmentation"]["counts"], h, w) == expected, annotation
        assert annotation["area"] == len(expected)
        xs, ys = [p[0] for p in expected], [p[1] for p in expected]
        assert annotation["bbox"] == [min(xs), min(ys), max(xs) - min(xs) + 1, max(ys) - min(ys) + 1]
        if coco_mask:
            decoded = coco_mask.decode({"size": [h, w], "counts": annotation["segmentation"]["counts"].encode()})
            assert {(x, y) for y in range(h) for x in range(w) if decoded[y][x]} == expected
        checked += 1
    shown = {v for row in ids for v in row} - {0}
    assert shown == {a["glint_instance_id"] for a in document["annotations"] if a["image_id"] == image["id"]}
assert checked >= 10, checked
print(f"coco_cli_test: {checked} masks decoded to their ID pass's pixels (pycocotools: {'yes' if coco_mask else 'not installed'})")
PY

# A batch sharded three ways, merged: the file one process writes, byte for byte.
for i in 0 1 2 3 4 5 6; do
  printf '{"outputs": ["j%s.png"], "width": 24, "height": 16, "look_from": [%s, 0, 17]}\n' "$i" "$((i - 4))"
done > jobs.jsonl
"$glint" batch jobs.jsonl --coco one.json 2>/dev/null
for shard in 0 1 2; do "$glint" batch jobs.jsonl --shard "$shard/3" --coco sharded.json 2>/dev/null; done
[[ -f sharded.0-of-3.json && -f sharded.1-of-3.json && -f sharded.2-of-3.json ]] || fail "shard files: $(ls)"
"$glint" coco merge merged.json sharded.2-of-3.json sharded.0-of-3.json sharded.1-of-3.json >/dev/null
cmp -s one.json merged.json || fail "the merged file differs from the single process's"
python3 -c "import json; d = json.load(open('one.json')); assert len(d['images']) == 7 and d['annotations'], d" ||
  fail "one.json has not the 7 images"

# Categories named by the nodes: the crates' instances have no names, so each is "instance N"; merged shards agree.
"$glint" batch jobs.jsonl --coco nodes.json --coco-categories node 2>/dev/null
for shard in 0 1; do "$glint" batch jobs.jsonl --shard "$shard/2" --coco nodes_sharded.json --coco-categories node 2>/dev/null; done
"$glint" coco merge nodes_merged.json nodes_sharded.0-of-2.json nodes_sharded.1-of-2.json >/dev/null
cmp -s nodes.json nodes_merged.json || fail "the merged node categories differ from the single process's"
python3 -c "import json; c = json.load(open('nodes.json'))['categories']; \
assert sorted(x['name'] for x in c) == ['instance %d' % i for i in range(5)] and {x['supercategory'] for x in c} == {'node'}, c" ||
  fail "nodes.json's categories are not the five instances"

set +e
"$glint" render -W 16 -H 12 --orbit 2 -o 'same{index}.png' --coco same0.png 2>err4.txt; code4=$?
printf '%s\n' '{"outputs": ["k0.png"], "width": 16, "height": 12}' '{"outputs": ["k1.png"], "width": 16, "height": 12}' >k.jsonl
"$glint" batch k.jsonl --coco k1.png >k.out 2>/dev/null; code5=$?
"$glint" batch jobs.jsonl --coco-categories node 2>err3.txt; code3=$?
"$glint" batch jobs.jsonl --coco never.json --job-timeout 10 2>err.txt; code=$?
"$glint" coco merge never.json jobs.jsonl 2>err2.txt; code2=$?
set -e
[[ $code == 2 ]] && grep -q 'restarts it' err.txt || fail "--coco with --job-timeout: exit $code, $(cat err.txt)"
[[ $code2 == 3 ]] && grep -q 'jobs.jsonl' err2.txt || fail "merging a file that is not COCO: exit $code2, $(cat err2.txt)"
[[ $code3 == 2 ]] && grep -q 'requires --coco' err3.txt || fail "--coco-categories alone: exit $code3, $(cat err3.txt)"
[[ $code4 == 2 && ! -e same0.png && ! -e same1.png ]] && grep -q 'is an output too' err4.txt ||
  fail "--coco naming an output: exit $code4, $(cat err4.txt)"
[[ $code5 == 1 && -f k0.png ]] && grep -q '"error":"k1.png is the --coco file"' k.out ||
  fail "a batch job writing the --coco file: exit $code5, $(cat k.out)"
[[ ! -e never.json ]] || fail "a refused command left never.json"
echo "coco_cli_test: all checks passed"
