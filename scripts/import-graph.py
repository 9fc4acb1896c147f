#!/usr/bin/env python3
"""The crate's import graph, by module and by layer (docs/ARCHITECTURE.md).

Reads every `crate::…` path in src/ outside comments and unit tests, and prints:
- the import circles (strongly connected components of more than one module);
- every import from a layer to a layer above it (none is allowed);
- with -v, each module's imports.

    python3 scripts/import-graph.py [-v]
"""
import collections
import os
import re
import sys

# The layers, bottom first: a module may import its own layer and those below.
LAYERS = ["error", "color", "vk", "scene", "style", "gpu", "passes", "frame", "check", "vector"]
# Re-exports at the crate root (lib.rs) for the paths before the layers.
ALIASES = {
    "bands": "check::bands", "baseline": "check::baseline", "ground_truth": "check::ground_truth",
    "reference": "check::reference", "inputs": "frame::inputs", "renderer": "frame::renderer",
    "contours": "gpu::contours", "gpu_scene": "gpu::scene", "gpu_types": "gpu::types",
    "camera": "scene::camera", "default_scene": "scene::default_scene", "files": "scene::files",
    "geometry": "scene::geometry", "gltf": "scene::gltf", "model": "scene::model",
    "obj": "scene::obj", "shapes": "scene::shapes", "smoothing": "scene::smoothing",
    "style_file": "style::file", "hooks": "vk::hooks", "surface": "vk::surface",
    "swapchain": "vk::swapchain", "context": "vk::context", "descriptors": "vk::descriptors",
    "memory": "vk::memory", "pipeline": "vk::pipeline", "shaders": "vk::shaders", "sync": "vk::sync",
}


def modules(root="src"):
    found = {}
    for folder, _, files in os.walk(root):
        if folder.startswith(os.path.join(root, "bin")):
            continue
        for file in files:
            if not file.endswith(".rs") or file == "lib.rs":
                continue
            path = os.path.join(folder, file)
            name = os.path.relpath(path, root)[:-3].replace(os.sep, "::")
            if name.endswith("::mod"):
                name = name[: -len("::mod")]
            found[name] = path
    return found


def imports(found):
    edges = collections.defaultdict(set)
    names = set(found)
    for name, path in found.items():
        text = open(path, encoding="utf-8").read()
        tests = text.find("#[cfg(test)]")
        if tests >= 0:
            text = text[:tests]
        text = re.sub(r"//[^\n]*", "", text)
        for ref in re.findall(r"crate::([a-z_]+(?:::[a-z_]+)*)", text):
            parts = ref.split("::")
            if parts[0] in ALIASES:
                parts = ALIASES[parts[0]].split("::") + parts[1:]
            for k in range(len(parts), 0, -1):
                candidate = "::".join(parts[:k])
                if candidate in names:
                    if candidate != name and not name.startswith(candidate + "::"):
                        edges[name].add(candidate)
                    break
        if name.startswith("passes::"):
            for ref in re.findall(r"super::([a-z_]+)", text):
                if "passes::" + ref in names:
                    edges[name].add("passes::" + ref)
    return edges


def circles(names, edges):
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(names):
        if v not in index:
            visit(v)
    return found


def main():
    found = modules()
    edges = imports(found)
    layer = lambda m: LAYERS.index(m.split("::")[0])
    print("import circles:")
    for component in circles(found, edges):
        print(f"  {len(component)}: {', '.join(component)}")
    print("imports of a layer above:")
    for name in sorted(edges):
        for target in sorted(edges[name]):
            if layer(target) > layer(name):
                print(f"  {name} -> {target}")
    if "-v" in sys.argv:
        for name in sorted(found):
            print(f"{name} -> {', '.join(sorted(edges[name]))}")


main()
