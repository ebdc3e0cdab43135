#!/usr/bin/env python3
"""Writes a .glb with one N x N quad grid (2 N^2 triangles, u32 indices, positions and normals): the large
mesh of the glTF load benchmark. Usage: make_large_gltf.py OUT.glb [N]  (N = 708 gives 1,002,528 triangles).
The file also has a second scene (`--scene 1`) holding only the grid's first triangle, through its own
accessor over the same buffers: rendering it measures what skipping the unused large mesh saves."""
import json
import math
import struct
import sys


def main():
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        # Not an output name: `--help` once wrote a 24 MB file called --help.
        sys.exit(__doc__)
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 708
    verts = n + 1
    positions = bytearray()
    normals = bytearray()
    for j in range(verts):
        for i in range(verts):
            x, y = i / n * 2 - 1, j / n * 2 - 1
            # A gentle bump so the headlight shades it and the normals matter.
            z = 0.1 * math.cos(math.pi * x) * math.cos(math.pi * y)
            dzdx = -0.1 * math.pi * math.sin(math.pi * x) * math.cos(math.pi * y)
            dzdy = -0.1 * math.pi * math.cos(math.pi * x) * math.sin(math.pi * y)
            length = math.sqrt(dzdx * dzdx + dzdy * dzdy + 1)
            positions += struct.pack("<3f", x, y, z)
            normals += struct.pack("<3f", -dzdx / length, -dzdy / length, 1 / length)
    indices = bytearray()
    for j in range(n):
        for i in range(n):
            a = j * verts + i
            indices += struct.pack("<6I", a, a + 1, a + verts + 1, a, a + verts + 1, a + verts)
    binary = bytes(positions + normals + indices)
    count = verts * verts
    doc = {
        "asset": {"version": "2.0", "generator": "glint bench/make_large_gltf.py"},
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions), "target": 34962},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(normals), "target": 34962},
            {"buffer": 0, "byteOffset": len(positions) + len(normals), "byteLength": len(indices), "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
             "min": [-1, -1, min(struct.unpack_from("<f", positions, k * 12 + 8)[0] for k in range(count))],
             "max": [1, 1, max(struct.unpack_from("<f", positions, k * 12 + 8)[0] for k in range(count))]},
            {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": 6 * n * n, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5125, "count": 3, "type": "SCALAR"},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]},
                   {"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 3}]}],
        "nodes": [{"mesh": 0}, {"mesh": 1}],
        "scenes": [{"nodes": [0]}, {"nodes": [1]}],
        "scene": 0,
    }
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    with open(out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    print(f"wrote {out}: {2 * n * n} triangles, {count} vertices, {12 + len(body)} bytes")


if __name__ == "__main__":
    main()
