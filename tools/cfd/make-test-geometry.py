#!/usr/bin/python3
"""Write a test input for tools/cfd/run-case.sh: the fluid region of a column
holding a few free spheres, as a multi-solid ASCII STL.

This is a *test input generator*, not a packed bed and not a result. It exists so
that the CFD pipeline (mesh, solve, post-process) can be proven end to end before
`vdbpack export BED_DIR -o FILE.stl --what fluid --contacts bridges` is available.
It writes the same part names and conventions as that export:

    solid inlet    the bottom plane z = z0 (a disc of radius D/2)
    solid outlet   the top plane z = z1
    solid wall     the column wall (a cylinder of diameter D, axis x = y = 0)
    solid pellets  the pellet surfaces

Units are millimetres. The surface is closed and watertight (the inlet, outlet and
wall share their edge vertices; the spheres are separate closed shells inside), and
every normal points out of the fluid (inlet -z, outlet +z, wall radially out,
sphere normals towards the sphere centre).

The spheres are placed by seeded random sequential addition so that no two spheres,
and no sphere and the wall or an end plane, are closer than --gap (default 1 mm):
nothing touches, so no contact bridges are needed. The bed is therefore very loose
(voidage about 0.9 for 12 spheres of 10 mm in a 45 mm x 50 mm column): the
correlations (Ergun, Eisfeld-Schnitzlein) are fitted to dense beds (voidage
0.36-0.5) and are not expected to match such a geometry; the test proves the
pipeline, not the physics.

Example (the default test case):
    /usr/bin/python3 tools/cfd/make-test-geometry.py -o build/cfd/test-spheres.stl
"""

import argparse
import json
import math
import sys

import numpy as np


def icosphere(level):
    """Unit icosphere: (vertices (n,3), triangles (m,3)), outward counter-clockwise."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0),
         (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11),
         (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
         (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
         (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    faces = list(f)
    for _ in range(level):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces)


def column_surfaces(radius, z0, z1, segments):
    """Triangles (n,3,3) of the inlet disc, the outlet disc and the wall, watertight,
    normals out of the fluid."""
    th = 2.0 * math.pi * np.arange(segments) / segments
    ring = np.stack([radius * np.cos(th), radius * np.sin(th)], axis=1)
    dz_target = 2.0 * math.pi * radius / segments
    rows = max(1, int(math.ceil((z1 - z0) / dz_target)))
    zs = np.linspace(z0, z1, rows + 1)
    nxt = np.roll(np.arange(segments), -1)

    wall = []
    for k in range(rows):
        za, zb = zs[k], zs[k + 1]
        for i in range(segments):
            j = nxt[i]
            p00 = (*ring[i], za)
            p10 = (*ring[j], za)
            p01 = (*ring[i], zb)
            p11 = (*ring[j], zb)
            # counter-clockwise seen from outside (radially out)
            wall.append((p00, p10, p11))
            wall.append((p00, p11, p01))

    def disc(z, up):
        c = (0.0, 0.0, z)
        tris = []
        for i in range(segments):
            j = nxt[i]
            a = (*ring[i], z)
            b = (*ring[j], z)
            tris.append((c, a, b) if up else (c, b, a))
        return tris

    return (np.array(disc(z0, up=False)), np.array(disc(z1, up=True)),
            np.array(wall))


def place_spheres(count, diameter, radius, z0, z1, gap, seed, max_tries=200000):
    """Seeded random sequential addition of non-touching spheres."""
    rng = np.random.default_rng(seed)
    r = diameter / 2.0
    rmax = radius - r - gap
    zlo, zhi = z0 + r + gap, z1 - r - gap
    if rmax < 0 or zhi < zlo:
        raise SystemExit("error: the spheres do not fit in the column with that gap")
    centres = []
    tries = 0
    while len(centres) < count:
        tries += 1
        if tries > max_tries:
            raise SystemExit(f"error: placed only {len(centres)} of {count} spheres "
                             f"after {max_tries} tries; use fewer spheres or a taller column")
        rr = rmax * math.sqrt(rng.random())
        a = 2.0 * math.pi * rng.random()
        c = np.array([rr * math.cos(a), rr * math.sin(a), zlo + (zhi - zlo) * rng.random()])
        if all(np.linalg.norm(c - o) >= diameter + gap for o in centres):
            centres.append(c)
    centres.sort(key=lambda c: c[2])
    return np.array(centres)


def write_solid(fh, name, tris):
    fh.write(f"solid {name}\n")
    e1 = tris[:, 1] - tris[:, 0]
    e2 = tris[:, 2] - tris[:, 0]
    n = np.cross(e1, e2)
    n /= np.linalg.norm(n, axis=1)[:, None]
    for t, nn in zip(tris, n):
        fh.write(f"  facet normal {nn[0]:.6e} {nn[1]:.6e} {nn[2]:.6e}\n    outer loop\n")
        for p in t:
            fh.write(f"      vertex {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}\n")
        fh.write("    endloop\n  endfacet\n")
    fh.write(f"endsolid {name}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True, help="STL file to write")
    ap.add_argument("--column-diameter", type=float, default=45.0, help="column inner diameter D, mm (45)")
    ap.add_argument("--diameter", type=float, default=10.0, help="sphere diameter, mm (10)")
    ap.add_argument("--count", type=int, default=12,
                    help="number of spheres (12); 0 writes an empty tube without a pellets solid, "
                         "the Poiseuille check of docs/cfd.md")
    ap.add_argument("--gap", type=float, default=1.0,
                    help="smallest gap between two spheres, a sphere and the wall or an end plane, mm (1)")
    ap.add_argument("--z0", type=float, default=0.0, help="inlet plane z, mm (0)")
    ap.add_argument("--z1", type=float, default=50.0, help="outlet plane z, mm (50)")
    ap.add_argument("--seed", type=int, default=1, help="random seed of the placement (1)")
    ap.add_argument("--segments", type=int, default=180, help="facets around the wall (180)")
    ap.add_argument("--sphere-level", type=int, default=3,
                    help="icosphere subdivision level: 3 = 1280 triangles a sphere (3)")
    ap.add_argument("--json", help="also write the placement and figures here (default: OUTPUT with .json)")
    a = ap.parse_args()

    R = a.column_diameter / 2.0
    centres = place_spheres(a.count, a.diameter, R, a.z0, a.z1, a.gap, a.seed) if a.count > 0 else np.zeros((0, 3))
    uv, uf = icosphere(a.sphere_level)
    unit = uv[uf]                    # (m,3,3), outward
    unit = unit[:, ::-1, :]          # reversed: normals into the sphere (out of the fluid)
    pellets = np.concatenate([c + (a.diameter / 2.0) * unit for c in centres]) if len(centres) else np.zeros((0, 3, 3))
    inlet, outlet, wall = column_surfaces(R, a.z0, a.z1, a.segments)

    with open(a.output, "w") as fh:
        write_solid(fh, "inlet", inlet)
        write_solid(fh, "outlet", outlet)
        write_solid(fh, "wall", wall)
        if len(pellets):      # --count 0: an empty tube, no pellets solid (a Poiseuille check)
            write_solid(fh, "pellets", pellets)

    v_col = math.pi * R * R * (a.z1 - a.z0)
    v_sph = a.count * math.pi * a.diameter ** 3 / 6.0
    info = {
        "what": "test input for tools/cfd/run-case.sh (not a packed bed)",
        "generator": "tools/cfd/make-test-geometry.py",
        "units": "mm",
        "column_diameter": a.column_diameter, "z0": a.z0, "z1": a.z1,
        "sphere_diameter": a.diameter, "count": a.count, "gap": a.gap, "seed": a.seed,
        "voidage_exact_spheres": 1.0 - v_sph / v_col,
        "triangles": {"inlet": len(inlet), "outlet": len(outlet), "wall": len(wall),
                      "pellets": len(pellets)},
        "centres": [[round(float(x), 6) for x in c] for c in centres],
    }
    jpath = a.json or (a.output.rsplit(".", 1)[0] + ".json")
    with open(jpath, "w") as fh:
        json.dump(info, fh, indent=2)
    print(f"wrote {a.output}: {a.count} spheres of {a.diameter:g} mm in a {a.column_diameter:g} mm column, "
          f"z {a.z0:g}..{a.z1:g} mm, voidage {info['voidage_exact_spheres']:.4f} (exact spheres), "
          f"{sum(info['triangles'].values())} triangles; figures in {jpath}")


if __name__ == "__main__":
    sys.exit(main())
