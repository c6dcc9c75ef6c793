#!/usr/bin/env python3
"""Writes data/meshes/holey_sphere.ply: a scanned-looking mesh for the hole-filling path
(issue 25 part 4): an icosphere of radius 10 mm (3 subdivisions, 1280 triangles) with three
round holes cut in it (the triangles whose centroid lies within 20, 15 and 12 degrees of three
directions removed), as a scan of a translucent object with unseen patches would have.
Standard library only; deterministic (the same file every run).

Usage: make_holey_sphere.py OUT.ply
"""

import math
import sys

RADIUS = 10.0
HOLES = [((1.0, 0.3, 0.2), 20.0), ((-0.4, 1.0, -0.3), 15.0), ((0.1, -0.5, -1.0), 12.0)]


def normalized(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def icosphere(subdivisions):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    vertices = [normalized(v) for v in [
        (-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
        (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        midpoint = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                vertices.append(normalized(tuple((x + y) / 2 for x, y in zip(vertices[a],
                                                                              vertices[b]))))
                midpoint[key] = len(vertices) - 1
            return midpoint[key]

        refined = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            refined += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = refined
    return vertices, faces


def main(out):
    vertices, faces = icosphere(3)
    holes = [(normalized(d), math.cos(math.radians(angle))) for d, angle in HOLES]
    kept = []
    for f in faces:
        centroid = normalized(tuple(sum(vertices[i][k] for i in f) / 3 for k in range(3)))
        if all(sum(a * b for a, b in zip(centroid, d)) < cos_angle for d, cos_angle in holes):
            kept.append(f)
    used = sorted({i for f in kept for i in f})
    index = {old: new for new, old in enumerate(used)}
    with open(out, "w", encoding="ascii", newline="\n") as f:
        f.write("ply\nformat ascii 1.0\ncomment sssval scripts/make_holey_sphere.py: an "
                "icosphere of radius 10 mm with 3 holes\n")
        f.write(f"element vertex {len(used)}\nproperty float x\nproperty float y\n"
                f"property float z\nelement face {len(kept)}\n"
                "property list uchar int vertex_indices\nend_header\n")
        for i in used:
            f.write(" ".join(f"{RADIUS * c:.6f}" for c in vertices[i]) + "\n")
        for a, b, c in kept:
            f.write(f"3 {index[a]} {index[b]} {index[c]}\n")
    print(f"{out}: {len(used)} vertices, {len(kept)} of {len(faces)} triangles")


if __name__ == "__main__":
    main(sys.argv[1])
