#!/usr/bin/env python3
"""Closed, outward-oriented torus as binary STL (mm): major radius R, minor radius r,
nu segments around the axis (z), nv around the tube. 2 nu nv triangles."""
import math, struct, sys

def torus(R, r, nu, nv):
    pts = [((R + r * math.cos(2 * math.pi * j / nv)) * math.cos(2 * math.pi * i / nu),
            (R + r * math.cos(2 * math.pi * j / nv)) * math.sin(2 * math.pi * i / nu),
            r * math.sin(2 * math.pi * j / nv)) for i in range(nu) for j in range(nv)]
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    tris = []
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            tris += [(a, b, c), (a, c, d)]
    return pts, tris

def write_stl(path, pts, tris):
    with open(path, "wb") as f:
        f.write(b"torus".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            p = [pts[k] for k in t]
            u = [p[1][m] - p[0][m] for m in range(3)]
            v = [p[2][m] - p[0][m] for m in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            f.write(struct.pack("<3f", *n))
            for q in p:
                f.write(struct.pack("<3f", *q))
            f.write(b"\0\0")

if __name__ == "__main__":
    pts, tris = torus(4.0, 1.6, 48, 16)
    write_stl(sys.argv[1] if len(sys.argv) > 1 else "torus.stl", pts, tris)
    print(len(tris), "triangles")
