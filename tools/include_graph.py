#!/usr/bin/env python3
"""The include graph of glint's own code: rooms (a module's .h/.cpp pair), arrows (a room including another),
levels, cycles, and the wings (renderer/<wing>/, cli/) with the direction their arrows point.

    tools/include_graph.py [ROOT]            print the summary
    tools/include_graph.py [ROOT] --check    exit 1 when a wing includes a wing above it, or rooms form a cycle
    tools/include_graph.py [ROOT] --dot      the room graph for Graphviz

The allowed direction is docs/dev/architecture.md's: cli -> render, compare, loaders -> gl, scene, image -> base
(loaders/gltf is part of loaders and sits below it: loaders -> loaders/gltf -> scene).
"""
import os
import re
import sys

# Each wing may include the wings listed for it (and itself), nothing else.
ALLOWED = {
    "base": set(),
    "image": {"base"},
    "scene": {"base"},
    "gl": {"base"},
    "loaders/gltf": {"scene", "base"},
    "loaders": {"loaders/gltf", "scene", "base"},
    "compare": {"image", "base"},
    "shading": {"scene", "image", "base"},
    "render": {"gl", "shading", "scene", "image", "base"},
    "reference": {"shading", "scene", "image", "base"},
    "batch": {"base"},
    "cli": {"batch", "render", "reference", "compare", "loaders", "loaders/gltf", "gl", "shading", "scene", "image",
            "base"},
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def wing_of(path):
    if path.startswith("cli/"):
        return "cli"
    parts = path.split("/")
    if parts[0] != "renderer" or len(parts) < 3:
        return "renderer"  # a file directly in renderer/ (the layout before the wings)
    if parts[1] == "loaders" and len(parts) > 3 and parts[2] == "gltf":
        return "loaders/gltf"
    return parts[1]


def collect(root):
    files = {}
    for top in ("renderer", "cli"):
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                if name.endswith((".h", ".cpp")):
                    path = os.path.relpath(os.path.join(folder, name), root)
                    files[path] = open(os.path.join(root, path), encoding="utf-8").read()
    return files


def resolve(including, target, files):
    if target in files:
        return target
    relative = os.path.normpath(os.path.join(os.path.dirname(including), target))
    return relative if relative in files else None


def graph(root):
    files = collect(root)
    room = lambda path: os.path.splitext(path)[0]
    rooms = sorted({room(path) for path in files})
    arrows = set()
    for path, text in files.items():
        for target in INCLUDE.findall(text):
            resolved = resolve(path, target, files)
            if resolved and room(resolved) != room(path):
                arrows.add((room(path), room(resolved)))
    return rooms, sorted(arrows)


def strongly_connected(rooms, arrows):
    successors = {r: [] for r in rooms}
    for a, b in arrows:
        successors[a].append(b)
    index, low, stack, on_stack, result, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in successors[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                result.append(sorted(component))

    sys.setrecursionlimit(10000)
    for r in rooms:
        if r not in index:
            visit(r)
    return result


def levels(rooms, arrows, cycles):
    # Level 0 includes nothing of glint; a room's level is one more than the highest it includes (cycles
    # collapsed, so the count stays finite).
    same = {}
    for component in cycles:
        for r in component:
            same[r] = component[0]
    node = lambda r: same.get(r, r)
    successors = {}
    for a, b in arrows:
        if node(a) != node(b):
            successors.setdefault(node(a), set()).add(node(b))
    memo = {}

    def level(n):
        if n not in memo:
            memo[n] = 1 + max((level(s) for s in successors.get(n, ())), default=-1)
        return memo[n]

    return max((level(node(r)) for r in rooms), default=-1) + 1


def main(argv):
    root = next((a for a in argv[1:] if not a.startswith("--")), os.path.join(os.path.dirname(__file__), ".."))
    rooms, arrows = graph(root)
    if "--dot" in argv:
        print("digraph glint {\n  rankdir=BT;")
        for a, b in arrows:
            print(f'  "{a}" -> "{b}";')
        print("}")
        return 0
    cycles = strongly_connected(rooms, arrows)
    against = []
    for a, b in arrows:
        wa, wb = wing_of(a + ".h"), wing_of(b + ".h")
        if wa != wb and wa in ALLOWED and wb not in ALLOWED[wa]:
            against.append((a, b))
    wings = sorted({(wing_of(a + ".h"), wing_of(b + ".h")) for a, b in arrows if wing_of(a + ".h") != wing_of(b + ".h")})
    print(f"rooms: {len(rooms)}, arrows: {len(arrows)}, levels: {levels(rooms, arrows, cycles)}, "
          f"arrows against the wing order: {len(against)}, cycles: {len(cycles)}")
    print("wing arrows: " + ", ".join(f"{a} -> {b}" for a, b in wings))
    for a, b in against:
        print(f"  against the order: {a} -> {b}")
    for component in cycles:
        print("  cycle: " + " <-> ".join(component))
    if "--check" in argv and (against or cycles):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
