#!/usr/bin/python3
"""Geometry of a fluid-region STL for tools/cfd/run-case.sh.

Reads a multi-solid STL (ASCII, solids named inlet, outlet, wall, pellets; a binary
STL is read as one solid) in millimetres and reports, as JSON:

- the solids, their triangle counts and bounding boxes;
- whether the surface is closed (every edge shared by exactly two triangles, after
  welding vertices closer than 1e-6 of the box size);
- the enclosed (fluid) volume, by the divergence theorem;
- the z range of the pellet surfaces (the bed), and the fluid volume between two
  planes z_lo < z < z_hi (exactly, for the triangulated surface: the triangles are
  clipped at the plane and the flux of F = (0, 0, z - z_c) through the part below it
  is the volume below the plane, since F vanishes on the cap);
- a point inside the fluid, away from every surface, for snappyHexMesh's
  locationInMesh (found with the generalised winding number).

Usage:
    fluidstl.py info FLUID.stl [--diameter D] [--planes ZLO ZHI] [--cell H]
    fluidstl.py meshslab CASE_DIR TIME ZLO ZHI   (fluid volume of the mesh between
                                                  two planes, from the V and C fields
                                                  written by postProcess, in metres)
"""

import argparse
import json
import math
import re
import sys

import numpy as np


def read_stl(path):
    """Return {solid name: (n,3,3) float array}."""
    with open(path, "rb") as fh:
        head = fh.read(512)
        fh.seek(0)
        data = fh.read()
    is_ascii = head.lstrip().lower().startswith(b"solid") and b"facet" in data[:4096]
    if not is_ascii:
        n = int(np.frombuffer(data[80:84], "<u4")[0])
        rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
        arr = np.frombuffer(data[84:84 + n * 50], rec)
        return {"solid": arr["v"].astype(float)}
    solids = {}
    text = data.decode("ascii", "replace")
    vertex = re.compile(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)")
    for m in re.finditer(r"^\s*solid[ \t]*([^\r\n]*)$(.*?)^\s*endsolid", text, re.M | re.S):
        name = m.group(1).strip() or "solid"
        body = m.group(2)
        v = np.array(vertex.findall(body), float)
        if len(v) % 3:
            raise SystemExit(f"error: {path}: solid {name}: {len(v)} vertices, not a multiple of 3")
        a = v.reshape(-1, 3, 3)
        solids[name] = np.concatenate([solids[name], a]) if name in solids else a
    if not solids:
        raise SystemExit(f"error: {path}: no 'solid ... endsolid' in this ASCII STL")
    return solids


def closedness(tris, tol):
    """Number of edges not shared by exactly two triangles, after welding."""
    pts = tris.reshape(-1, 3)
    key = np.round(pts / tol).astype(np.int64)
    _, ids = np.unique(key, axis=0, return_inverse=True)
    ids = ids.reshape(-1, 3)
    e = np.concatenate([ids[:, [0, 1]], ids[:, [1, 2]], ids[:, [2, 0]]])
    e.sort(axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    degenerate = int(np.sum((ids[:, 0] == ids[:, 1]) | (ids[:, 1] == ids[:, 2]) | (ids[:, 0] == ids[:, 2])))
    return int(np.sum(counts != 2)), int(np.sum(counts > 2)), degenerate


def signed_volume(tris):
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def volume_below(tris, zc):
    """Signed volume of the enclosed region below z = zc (same sign as signed_volume):
    flux of F = (0, 0, z - zc) through the surface part below the plane."""
    z = tris[:, :, 2]
    below = z < zc
    nb = below.sum(axis=1)
    total = 0.0

    def flux(t):
        # integral over triangle of (z - zc) n_z dA = (area vector)_z * (mean z - zc)
        if len(t) == 0:
            return 0.0
        av = 0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        return float(np.sum(av[:, 2] * (t[:, :, 2].mean(axis=1) - zc)))

    total += flux(tris[nb == 3])
    # triangles crossing the plane: clip each to its part below zc
    cross = tris[(nb == 1) | (nb == 2)]
    bel = cross[:, :, 2] < zc
    pieces = []
    for t, bmask in zip(cross, bel):
        poly = []
        for i in range(3):
            p, q = t[i], t[(i + 1) % 3]
            pb, qb = bmask[i], bmask[(i + 1) % 3]
            if pb:
                poly.append(p)
            if pb != qb:
                s = (zc - p[2]) / (q[2] - p[2])
                poly.append(p + s * (q - p))
        for k in range(1, len(poly) - 1):
            pieces.append((poly[0], poly[k], poly[k + 1]))
    if pieces:
        total += flux(np.array(pieces))
    return total


def winding(points, tris):
    """Generalised winding number of each point (van Oosterom & Strackee solid angle)."""
    out = []
    for p in points:
        a = tris[:, 0] - p
        b = tris[:, 1] - p
        c = tris[:, 2] - p
        la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
        num = np.einsum("ij,ij->i", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc
               + np.einsum("ij,ij->i", b, c) * la + np.einsum("ij,ij->i", c, a) * lb)
        out.append(np.sum(np.arctan2(num, den)) / (2.0 * math.pi))
    return np.array(out)


def find_inside_point(tris, radius, zlo, zhi, clearance, seed=7, tries=400, prefer=()):
    """A point inside the fluid whose neighbours at +-clearance along x, y, z are
    inside too; candidates: first points in the z ranges `prefer` (empty entry and
    exit sections), then seeded random points in the column. Returns (point, winding
    number)."""
    rng = np.random.default_rng(seed)
    sign = 1.0 if signed_volume(tris) > 0 else -1.0
    offs = clearance * np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0],
                                 [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    cands = []
    for za, zb in prefer:
        if zb - za > 4 * clearance:
            zm = 0.5 * (za + zb) + 0.0123 * clearance
            cands += [[0.0317 * radius, 0.0211 * radius, zm], [0.4 * radius, 0.1 * radius, zm]]
    for _ in range(tries):
        r = (radius - 2 * clearance) * math.sqrt(rng.random())
        a = 2 * math.pi * rng.random()
        cands.append([r * math.cos(a), r * math.sin(a),
                      zlo + 2 * clearance + (zhi - zlo - 4 * clearance) * rng.random()])
    for c in cands:
        pts = np.asarray(c) + offs
        w = sign * winding(pts, tris)
        if np.all(w > 0.5):
            return [float(x) for x in c], float(w[0])
    return None, None


def cmd_info(a):
    solids = read_stl(a.stl)
    allt = np.concatenate(list(solids.values()))
    lo, hi = allt.reshape(-1, 3).min(axis=0), allt.reshape(-1, 3).max(axis=0)
    size = float(np.max(hi - lo))
    open_edges, nonmanifold, degenerate = closedness(allt, 1e-6 * size)
    vol = signed_volume(allt)
    info = {
        "file": a.stl,
        "solids": {k: {"triangles": int(len(v)),
                       "min": [float(x) for x in v.reshape(-1, 3).min(axis=0)],
                       "max": [float(x) for x in v.reshape(-1, 3).max(axis=0)]}
                   for k, v in solids.items()},
        "min": [float(x) for x in lo], "max": [float(x) for x in hi],
        "triangles": int(len(allt)),
        "open_or_nonmanifold_edges": open_edges,
        "nonmanifold_edges": nonmanifold,
        "degenerate_triangles": degenerate,
        "closed": open_edges == 0,
        "fluid_volume": abs(vol),
        "normals_point_out_of_fluid": vol > 0,
    }
    if "pellets" in solids:
        pz = solids["pellets"][:, :, 2]
        info["pellets_z"] = [float(pz.min()), float(pz.max())]
    radius = (a.diameter / 2.0) if a.diameter else float(max(hi[0] - lo[0], hi[1] - lo[1]) / 2.0)
    info["radius"] = radius
    if a.planes:
        zl, zh = a.planes
        s = 1.0 if vol > 0 else -1.0
        vslab = s * (volume_below(allt, zh) - volume_below(allt, zl))
        vcol = math.pi * radius * radius * (zh - zl)
        info["slab"] = {"z_lo": zl, "z_hi": zh, "fluid_volume": vslab,
                        "column_volume": vcol, "voidage": vslab / vcol}
    if a.cell:
        p, w = find_inside_point(allt, radius, float(lo[2]), float(hi[2]), 2.0 * a.cell)
        info["inside_point"] = p
        info["inside_point_winding"] = w
    json.dump(info, sys.stdout, indent=2)
    sys.stdout.write("\n")


def read_internal_field(path):
    """internalField of an ASCII volScalarField or volVectorField."""
    txt = open(path).read()
    m = re.search(r"internalField\s+nonuniform\s+List<(scalar|vector)>\s*(\d+)\s*\(", txt)
    if not m:
        raise SystemExit(f"error: no nonuniform internalField in {path} (writeFormat ascii?)")
    n = int(m.group(2))
    body = txt[m.end():]
    if m.group(1) == "scalar":
        arr = np.array(body[:body.index(")")].split(), float)
    else:
        end = body.index(")\n)")  # list of vectors ends with ")\n)"
        arr = np.array(body[:end + 1].replace("(", " ").replace(")", " ").split(), float).reshape(-1, 3)
    if len(arr) != n:
        raise SystemExit(f"error: {path}: read {len(arr)} values, expected {n}")
    return arr


def cmd_meshslab(a):
    V = read_internal_field(f"{a.case}/{a.time}/V")
    C = read_internal_field(f"{a.case}/{a.time}/C")
    inside = (C[:, 2] > a.z_lo) & (C[:, 2] < a.z_hi)
    json.dump({"cells": int(len(V)), "mesh_volume": float(V.sum()),
               "slab_cells": int(inside.sum()), "slab_volume": float(V[inside].sum())},
              sys.stdout, indent=2)
    sys.stdout.write("\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("info", help="figures of a fluid STL (JSON on stdout)")
    p.add_argument("stl")
    p.add_argument("--diameter", type=float, help="column inner diameter, same unit as the STL")
    p.add_argument("--planes", type=float, nargs=2, metavar=("ZLO", "ZHI"),
                   help="also the fluid volume and voidage between these planes")
    p.add_argument("--cell", type=float, help="cell size: also find a point inside the fluid, 2 cells from any surface")
    p.set_defaults(func=cmd_info)
    p = sub.add_parser("meshslab", help="fluid volume of an OpenFOAM mesh between two planes")
    p.add_argument("case")
    p.add_argument("time")
    p.add_argument("z_lo", type=float)
    p.add_argument("z_hi", type=float)
    p.set_defaults(func=cmd_meshslab)
    a = ap.parse_args()
    a.func(a)


if __name__ == "__main__":
    main()
