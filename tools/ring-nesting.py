#!/usr/bin/python3
"""How much can rings nest into each other's holes? Checks behind docs/history.md
(the ring entries of 2026-12-18). Needs numpy: run it with Debian's /usr/bin/python3.

  tools/ring-nesting.py seat HOLE_MM [--diameter D] [--height H]
      Ring B, tilted, comes down on ring A lying flat. How much lower can B's centre of
      mass get when A's top face has its hole than when the face is closed? Searched over
      B's tilt (5-85 degrees) and its offset along the tilt direction, on a point sample of
      B's solid. Also prints how much of B's volume is inside A's hole at that seat.

  tools/ring-nesting.py bed RUN_DIR [RUN_DIR ...]
      For a packed bed of rings (a `vdbpack pack` output folder): the mean fraction of each
      ring's hole volume that other pellets' solid fills, over the rings whose centre lies
      in the bulk zone of summary.json. Analytic inside tests on the poses of pellets.csv,
      so voxels play no part. Ring beds only (one central hole, one pellet kind).

  tools/ring-nesting.py overlap POSES.csv [--diameter D] [--height H] [--hole HOLE_MM]
      For a pose table of equal cylinders or rings from any tool (a DEM or rigid-body bed,
      or pellets.csv): how much of each pellet's volume lies inside its neighbours (true
      shapes, Monte Carlo), and for every ring whose hole a neighbour fills by more than
      1 %, whether that neighbour also overlaps the ring's solid. A rigid-body solver with
      triangle-mesh contacts lets pellets interpenetrate; this tells an edge held in a hole
      from a pellet sunk into another (docs/history.md, 2026-12-18).

  tools/ring-nesting.py accounting TABLE1.csv [--samples N]
      For the ring beds of a Table 1 file (data/reference/caulkin2009-table1.csv: measured,
      DigiPac and DigiCGP voidages), the envelope solid share and its gain over the
      solid-cylinder bed, and the share f of every hole that other pellets' solid would
      have to fill for the gain to come from the holes alone (the union of the envelopes
      packing as the solid cylinders do). Beside it, the share filled when both mouths of
      every hole hold a tilted neighbour at its deepest seat (the `seat` search): what
      edges in holes can give.
"""

import argparse
import sys
import tomllib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vdbpack_tools.reference import DataError, table1  # noqa: E402
from vdbpack_tools.run import VdbpackError, read_output, read_poses  # noqa: E402


def die(message):
    print(f"ring-nesting: {message}", file=sys.stderr)
    sys.exit(1)


def ring_points(radius, hole, height, n, rng):
    """n points uniform in a ring's solid, body frame (axis z, centre at the origin)."""
    a = rng.uniform(0, 2 * np.pi, n)
    r = np.sqrt(rng.uniform(hole * hole, radius * radius, n))
    return np.stack([r * np.cos(a), r * np.sin(a), rng.uniform(-height / 2, height / 2, n)], 1)


def deepest_seat(R, r, H, samples=200000):
    """Ring B (outer radius R, hole radius r, half-height H), tilted, on ring A lying flat:
    the most B's centre sinks below its seat on a closed face, and the tilt, offset and
    share of B's volume inside A's hole at that seat: (depth mm, tilt deg, offset mm, share)."""
    pts = ring_points(R, r, 2 * H, samples, np.random.default_rng(0))

    def floor(x, y, open_hole):
        """Lowest height a point above (x, y) may have: A's top face, or its hole's bottom."""
        rho = np.hypot(x, y)
        lim = np.full_like(x, -np.inf)  # beside A: nothing below within reach
        lim[rho <= R] = H
        if open_hole:
            lim[rho < r] = -H
        return lim

    best = (0.0, 0.0, 0.0, 0.0)
    for tilt in np.radians(np.arange(5, 90, 5)):
        c, s = np.cos(tilt), np.sin(tilt)
        w = pts @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]).T
        for dx in np.arange(-2 * R, 2 * R + 1e-9, 0.25):
            x, y = w[:, 0] + dx, w[:, 1]
            z_open = np.max(floor(x, y, True) - w[:, 2])
            z_closed = np.max(floor(x, y, False) - w[:, 2])
            if np.isfinite(z_closed) and z_closed - z_open > best[0]:
                inside = (np.hypot(x, y) < r) & (w[:, 2] + z_open < H)
                best = (z_closed - z_open, np.degrees(tilt), dx, inside.mean())
    return best


def seat(args):
    R, r, H = args.diameter / 2, args.hole / 2, args.height / 2
    if not 0 < r < R:
        die(f"hole diameter {args.hole} mm must lie between 0 and the diameter {args.diameter} mm")
    depth, tilt, dx, frac = deepest_seat(R, r, H)
    volume = np.pi * (R * R - r * r) * 2 * H
    print(f"ring {args.diameter:g} x {args.height:g} mm, hole {args.hole:g} mm: a tilted ring's centre "
          f"sinks at most {depth:.2f} mm ({100 * depth / (2 * H):.1f} % of the height) deeper than on "
          f"a closed face (tilt {tilt:.0f} deg, offset {dx:.2f} mm); then {100 * frac:.2f} % of its "
          f"volume ({frac * volume:.1f} mm^3) is inside the hole")


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def bed(args):
    for folder in map(Path, args.run_dirs):
        try:
            spec = tomllib.loads((folder / "bed.toml").read_text())
            summary = read_output(folder, radial=False)["summary"]
            rows = read_poses(folder / "pellets.csv")
        except (OSError, ValueError, VdbpackError) as e:
            die(f"{folder}: {e} (expected a vdbpack pack output folder with bed.toml, summary.json, pellets.csv)")
        kinds = spec.get("pellets", [])
        if len(kinds) != 1 or kinds[0].get("shape") != "ring":
            die(f"{folder / 'bed.toml'}: needs exactly one [[pellets]] kind of shape \"ring\"")
        k = kinds[0]
        R, r, H = k["diameter"] / 2, k["hole_diameter"] / 2, k["height"] / 2
        pos = np.array([[float(t[c]) for c in ("x_mm", "y_mm", "z_mm")] for t in rows])
        rot = [rotation(np.array([float(t[c]) for c in ("qw", "qx", "qy", "qz")])) for t in rows]
        rng = np.random.default_rng(1)
        n = 4000  # points uniform in the hole, body frame
        a, rr = rng.uniform(0, 2 * np.pi, n), r * np.sqrt(rng.uniform(0, 1, n))
        hole_pts = np.stack([rr * np.cos(a), rr * np.sin(a), rng.uniform(-H, H, n)], 1)
        reach = 2 * np.hypot(R, H)
        z0, z1 = summary["bulk_z0_mm"], summary["bulk_z1_mm"]
        filled = []
        for i in np.flatnonzero((pos[:, 2] >= z0) & (pos[:, 2] <= z1)):
            world = hole_pts @ rot[i].T + pos[i]
            inside = np.zeros(n, bool)
            for j in np.flatnonzero(np.linalg.norm(pos - pos[i], axis=1) < reach):
                if j == i:
                    continue
                body = (world - pos[j]) @ rot[j]
                rho = np.hypot(body[:, 0], body[:, 1])
                inside |= (np.abs(body[:, 2]) <= H) & (rho <= R) & (rho >= r)
            filled.append(inside.mean())
        if not filled:
            die(f"{folder}: no ring has its centre in the bulk zone {z0:.1f}-{z1:.1f} mm")
        filled = np.array(filled)
        hole = np.pi * r * r * 2 * H
        print(f"{folder}: {len(filled)} rings in the bulk zone; other pellets fill {100 * filled.mean():.2f} % "
              f"of a hole on average ({filled.mean() * hole:.1f} of {hole:.0f} mm^3); "
              f"{100 * (filled > 0.01).mean():.0f} % of the rings have more than 1 % of their hole filled")


def overlap(args):
    R, r, H = args.diameter / 2, args.hole / 2, args.height / 2
    if not (0 <= r < R and H > 0):
        die(f"need 0 <= hole ({args.hole} mm) < diameter ({args.diameter} mm) and a height > 0 ({args.height} mm)")
    try:
        rows = read_poses(args.poses)
        pos = np.array([[float(t[c]) for c in ("x_mm", "y_mm", "z_mm")] for t in rows])
        rot = [rotation(np.array([float(t[c]) for c in ("qw", "qx", "qy", "qz")])) for t in rows]
    except VdbpackError as e:
        die(str(e))
    except (KeyError, ValueError) as e:
        die(f"{args.poses}: {e!r} (expected a pose table with columns x_mm,y_mm,z_mm,qw,qx,qy,qz)")
    if len(rows) < 2:
        die(f"{args.poses}: needs at least two pellets")
    rng = np.random.default_rng(1)
    n = args.samples
    solid_pts = ring_points(R, r, 2 * H, n, rng)
    a, rr = rng.uniform(0, 2 * np.pi, n), r * np.sqrt(rng.uniform(0, 1, n))
    hole_pts = np.stack([rr * np.cos(a), rr * np.sin(a), rng.uniform(-H, H, n)], 1)
    volume, hole_volume = np.pi * (R * R - r * r) * 2 * H, np.pi * r * r * 2 * H
    reach = 2 * np.hypot(R, H)

    def inside(j, world):
        body = (world - pos[j]) @ rot[j]
        rho = np.hypot(body[:, 0], body[:, 1])
        return (np.abs(body[:, 2]) <= H) & (rho <= R) & (rho >= r)

    shares, nests = [], []
    for i in range(len(pos)):
        near = [j for j in np.flatnonzero(np.linalg.norm(pos - pos[i], axis=1) < reach) if j != i]
        world = solid_pts @ rot[i].T + pos[i]
        covered = np.zeros(n, bool)
        per = {}
        for j in near:
            per[j] = inside(j, world)
            covered |= per[j]
        shares.append(covered.mean())
        if r > 0:
            hole_world = hole_pts @ rot[i].T + pos[i]
            for j in near:
                fill = inside(j, hole_world).mean()
                if fill > 0.01:
                    nests.append((fill, per[j].mean() * volume))
    shares = np.array(shares)
    print(f"{args.poses}: {len(pos)} pellets; share of a pellet's volume inside its neighbours: mean "
          f"{100 * shares.mean():.2f} %, median {100 * np.median(shares):.2f} %, max {100 * shares.max():.2f} % "
          f"(mean {shares.mean() * volume:.1f} of {volume:.0f} mm^3)")
    if r > 0:
        ov = np.array([o for _, o in nests])
        with_overlap = int((ov > 1.0).sum()) if len(nests) else 0
        print(f"holes filled more than 1 % by one neighbour: {len(nests)} pairs; in {with_overlap} of them "
              f"the neighbour also overlaps the ring's solid by more than 1 mm^3"
              + (f" (median overlap {np.median(ov):.1f} mm^3)" if len(nests) else ""))


def accounting(args):
    try:
        rows = {r["bed"]: r for r in table1(args.table).values()}
        cols = {"measured": "measured_bulk_voidage", "DigiPac": "digipac_bulk_voidage", "DigiCGP": "digicgp_bulk_voidage"}
        beds = {b: (float(r["pellet_diameter_mm"]), float(r["pellet_height_mm"]), int(r["hole_count"]),
                    float(r["hole_diameter_mm"]), {k: float(r[c]) for k, c in cols.items()}) for b, r in rows.items()}
    except DataError as e:
        die(str(e))
    except (KeyError, ValueError) as e:
        die(f"{args.table}: {e!r} (expected the columns of data/reference/caulkin2009-table1.csv)")
    solid = [b for b, v in beds.items() if v[2] == 0]
    rings = [b for b, v in beds.items() if v[2] == 1 and v[3] > 0]
    if len(solid) != 1 or not rings:
        die(f"{args.table}: needs one solid-cylinder bed (hole_count 0) and at least one ring bed (hole_count 1)")
    if args.samples < 1000:
        die(f"--samples {args.samples}: at least 1000 points")
    for b in rings:
        if beds[b][:2] != beds[solid[0]][:2]:
            die(f"{args.table}: ring bed {b} is {beds[b][0]:g} x {beds[b][1]:g} mm, the solid-cylinder bed "
                f"{solid[0]} {beds[solid[0]][0]:g} x {beds[solid[0]][1]:g} mm: their envelopes must be the same cylinder")
    base = beds[solid[0]][4]
    print(f"envelope solid share = (1 - voidage) / (1 - (d_i/d)^2); gain over {solid[0]}'s; f needed = share of "
          f"each hole that other pellets' solid must fill for the gain to come from the holes alone; f at seats = "
          f"both mouths of every hole holding a tilted neighbour at its deepest seat (`seat`)")
    print("| bed | source | hole share | envelope share | gain | f needed | f at seats |")
    print("|---|---|---|---|---|---|---|")
    for b in rings:
        d, height, _, di, eps = beds[b]
        h = (di / d) ** 2
        R, r, H = d / 2, di / 2, height / 2
        share = deepest_seat(R, r, H, args.samples)[3]
        seats = 2 * share * np.pi * (R * R - r * r) / (np.pi * r * r)  # B's volume in the hole over the hole's
        for source, voidage in eps.items():
            env, ref = (1 - voidage) / (1 - h), 1 - base[source]
            need = (1 - ref / env) / h
            print(f"| {b} | {source} | {h:.4f} | {env:.3f} | {env / ref:.3f} | {need:.2f} | {seats:.3f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("seat", help="deepest seat of a tilted ring in a flat ring's hole")
    s.add_argument("hole", type=float, help="hole diameter in mm")
    s.add_argument("--diameter", type=float, default=12.7, help="ring diameter in mm (default 12.7)")
    s.add_argument("--height", type=float, default=12.7, help="ring height in mm (default 12.7)")
    s.set_defaults(run=seat)
    b = sub.add_parser("bed", help="hole filling in packed ring beds")
    b.add_argument("run_dirs", nargs="+", help="vdbpack pack output folders")
    b.set_defaults(run=bed)
    o = sub.add_parser("overlap", help="interpenetration and hole filling in a pose table")
    o.add_argument("poses", help="pose table (id,x_mm,y_mm,z_mm,qw,qx,qy,qz)")
    o.add_argument("--diameter", type=float, default=12.7, help="pellet diameter in mm (default 12.7)")
    o.add_argument("--height", type=float, default=12.7, help="pellet height in mm (default 12.7)")
    o.add_argument("--hole", type=float, default=0.0, help="hole diameter in mm (default 0: solid cylinders)")
    o.add_argument("--samples", type=int, default=20000, help="Monte Carlo points per pellet (default 20000)")
    o.set_defaults(run=overlap)
    a = sub.add_parser("accounting", help="how much of each hole a ring bed's envelope gain needs filled")
    a.add_argument("table", help="Table 1 file (data/reference/caulkin2009-table1.csv)")
    a.add_argument("--samples", type=int, default=200000, help="points of the seat search per ring (default 200000)")
    a.set_defaults(run=accounting)
    args = p.parse_args()
    args.run(args)


if __name__ == "__main__":
    main()
