#!/usr/bin/env python3
"""A big scan-like test mesh: the Stanford bunny subdivided twice (midpoints, 1,111,216
triangles) with a scan's noise along its normals (a normal deviate of 0.00015 of the bounding
box's diagonal per vertex, seed 1), written as OBJ. For timing a model's preparation
(docs/PERF.md, "Preparing a big model"):

    python3 scripts/noisy-bunny.py /tmp/bunny-1m.obj
    gongbi render /tmp/bunny-1m.obj

Needs NumPy and ../shared/models/bunny/stanford-bunny.obj.
"""
import sys

import numpy as np

SOURCE = "../shared/models/bunny/stanford-bunny.obj"


def subdivide(v, f):
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    edges, inverse = np.unique(e, axis=0, return_inverse=True)
    inverse = inverse.reshape(3, -1).T
    base = len(v)
    v = np.concatenate([v, (v[edges[:, 0]] + v[edges[:, 1]]) / 2])
    a, b, c = f[:, 0], f[:, 1], f[:, 2]
    ab, bc, ca = inverse[:, 0] + base, inverse[:, 1] + base, inverse[:, 2] + base
    f = np.concatenate([np.stack(t, 1) for t in ([a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca])])
    return v, f


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    v, f = [], []
    for line in open(SOURCE):
        if line.startswith("v "):
            v.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            f.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    v, f = np.array(v), np.array(f)
    for _ in range(2):
        v, f = subdivide(v, f)
    n = np.zeros_like(v)
    face = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    for k in range(3):
        np.add.at(n, f[:, k], face)
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    diagonal = np.linalg.norm(v.max(0) - v.min(0))
    v = v + n * (np.random.default_rng(1).standard_normal((len(v), 1)) * diagonal * 0.00015)
    with open(sys.argv[1], "w") as out:
        out.write("".join("v %.6f %.6f %.6f\n" % tuple(p) for p in v))
        out.write("".join("f %d %d %d\n" % tuple(t + 1) for t in f))
    print(f"{sys.argv[1]}: {len(v)} vertices, {len(f)} triangles")


if __name__ == "__main__":
    main()
