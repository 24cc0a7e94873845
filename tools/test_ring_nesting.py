#!/usr/bin/python3
"""Tests of tools/ring-nesting.py overlap on pose tables whose answers are known:
coaxial rings sunk into each other by a given depth (overlap share = depth / height),
rings offset sideways and sunk (each fills the other's hole and overlaps its solid),
the same pair just apart (nothing), and a malformed table (a clear error, exit 1); and
`accounting` on a made-up Table 1 whose ring bed was built for a known hole fill."""
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

TOOL = Path(__file__).resolve().parent / "ring-nesting.py"
FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILS.append(what)


def table(folder, name, poses, q="1,0,0,0"):
    path = Path(folder) / name
    lines = ["id,x_mm,y_mm,z_mm,qw,qx,qy,qz"] + [f"{n},{x},{y},{z},{q}" for n, (x, y, z) in enumerate(poses)]
    path.write_text("\n".join(lines) + "\n")
    return path


def run(path, *extra):
    p = subprocess.run([sys.executable, str(TOOL), "overlap", str(path), *extra], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def figures(out):
    share = re.search(r"mean ([\d.]+) %, median ([\d.]+) %, max ([\d.]+) %", out)
    pairs = re.search(r"(\d+) pairs; in (\d+) of them", out)
    return [float(v) for v in share.groups()], (int(pairs.group(1)), int(pairs.group(2))) if pairs else None


with tempfile.TemporaryDirectory() as d:
    h, depth = 12.7, 0.5
    # Two coaxial rings, the upper sunk 0.5 mm into the lower, and one far away.
    rc, out, err = run(table(d, "coaxial.csv", [(0, 0, 6.35), (0, 0, 6.35 + h - depth), (40, 0, 6.35)]), "--hole", "6")
    check(rc == 0, f"coaxial: exit 0 ({err.strip()})")
    (mean, median, mx), pairs = figures(out)
    expect = 100 * depth / h  # 3.94 %: the sunk slice of each annulus
    check(abs(mx - expect) < 0.4, f"coaxial: max share {mx} % is depth / height = {expect:.2f} %")
    check(abs(mean - 2 * expect / 3) < 0.3, f"coaxial: mean share {mean} % is two thirds of that")
    check(pairs == (0, 0), f"coaxial rings fill no hole: {pairs}")
    # Two rings lying on their side (axis along x: 90 degrees about y), the upper sunk 0.5 mm:
    # the overlap is the lens of two 6.35 mm circles 12.2 mm apart (1.170 mm^2) times the
    # 12.7 mm length, 14.9 mm^3 or 1.19 % of a ring (their holes do not reach the lens).
    R, dist = 6.35, 2 * 6.35 - depth
    lens = 2 * R * R * math.acos(dist / (2 * R)) - dist / 2 * math.sqrt(4 * R * R - dist * dist)
    expect_side = 100 * lens * h / (math.pi * (R * R - 9) * h)
    rc, out, err = run(table(d, "side.csv", [(0, 0, R), (0, 0, R + dist)], q=f"{math.sqrt(0.5)},0,{math.sqrt(0.5)},0"), "--hole", "6")
    (mean, median, mx), pairs = figures(out)
    check(rc == 0 and abs(mx - expect_side) < 0.25, f"on their side: max share {mx} % is the lens's {expect_side:.2f} %")
    # Offset 3 mm sideways and sunk 1 mm: each ring's annulus covers 61 % of the other's
    # hole cross-section over 1 mm of its 12.7 mm height (4.8 % of the hole) and overlaps its solid.
    rc, out, err = run(table(d, "offset.csv", [(0, 0, 6.35), (3, 0, 6.35 + h - 1.0)]), "--hole", "6")
    _, pairs = figures(out)
    check(rc == 0 and pairs == (2, 2), f"offset and sunk: two holes filled, both with overlap: {pairs}")
    # The same pair 0.01 mm apart: nothing overlaps and no hole is filled.
    rc, out, err = run(table(d, "apart.csv", [(0, 0, 6.35), (3, 0, 6.35 + h + 0.01)]), "--hole", "6")
    (mean, median, mx), pairs = figures(out)
    check(rc == 0 and mx == 0.0 and pairs == (0, 0), f"apart: max share {mx} %, pairs {pairs}")
    # Solid cylinders: no hole line, the same overlap share.
    rc, out, err = run(table(d, "solid.csv", [(0, 0, 6.35), (0, 0, 6.35 + h - depth)]))
    (mean, median, mx), pairs = figures(out)
    check(rc == 0 and abs(mx - expect) < 0.4 and pairs is None, f"solid cylinders: max share {mx} %, no hole line")
    # A table without the quaternion columns: exit 1, the file named.
    bad = Path(d) / "bad.csv"
    bad.write_text("id,x_mm,y_mm,z_mm\n0,0,0,6\n1,0,0,20\n")
    rc, out, err = run(bad)
    check(rc == 1 and "bad.csv" in err and "qw" in err, f"malformed table: exit {rc}, message {err.strip()!r}")

def accounting(path):
    p = subprocess.run([sys.executable, str(TOOL), "accounting", str(path), "--samples", "20000"],
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


HEADER = ("bed,shape,pellet_diameter_mm,pellet_height_mm,hole_count,hole_diameter_mm,d_pv_mm,column_inner_diameter_mm,"
          "d_t_over_d_pv,bed_height_mm,measured_trials,measured_bulk_voidage,measured_stdev,digipac_bulk_voidage,"
          "digipac_stdev,digicgp_bulk_voidage,digicgp_stdev")

with tempfile.TemporaryDirectory() as d:
    # A solid-cylinder bed at 0.38 and a ring bed (6 mm hole in 12.7 mm) whose envelopes'
    # union packs as the cylinders do with 20 % of every hole filled: envelope share
    # 0.62 / (1 - 0.2 h), voidage 1 - that (1 - h). The same ring bed at the cylinders'
    # envelope share needs no fill. DigiPac and DigiCGP columns carry those two cases.
    h = (6 / 12.7) ** 2
    filled = 1 - 0.62 / (1 - 0.2 * h) * (1 - h)
    plain = 1 - 0.62 * (1 - h)
    rows = [HEADER, "A,solid cylinder,12.7,12.7,0,0,14.5,103,7.1,56,5,0.38,0.02,0.38,0.02,0.38,0.02",
            f"B,ring,12.7,12.7,1,6,13.4,103,7.7,60,5,{filled},0.01,{plain},0.01,{filled},0.01"]
    table1 = Path(d) / "table1.csv"
    table1.write_text("\n".join(rows) + "\n")
    rc, out, err = accounting(table1)
    lines = {tuple(c.strip() for c in l.strip("|").split("|")[:2]): [c.strip() for c in l.strip("|").split("|")]
             for l in out.splitlines() if l.startswith("| B ")}
    check(rc == 0 and len(lines) == 3, f"accounting: exit 0 and three rows for the ring bed ({err.strip()})")
    m, p = lines.get(("B", "measured")), lines.get(("B", "DigiPac"))
    check(m is not None and m[5] == "0.20" and abs(float(m[4]) - 1 / (1 - 0.2 * h)) < 0.002,
          f"accounting: the bed built for f = 0.20 needs 0.20, gain 1/(1 - 0.2 h) = {1 / (1 - 0.2 * h):.3f}: {m}")
    check(p is not None and p[5] in ("0.00", "-0.00") and p[4] == "1.000", f"accounting: the plain bed needs none: {p}")
    seats = float(m[6]) if m else -1
    # 20,000 points give 0.038, the default 200,000 (and 400,000) 0.024.
    check(0.01 < seats < 0.05, f"accounting: edges at their deepest seats fill 1-5 % of a hole, far less than 0.20 ({seats})")
    # A ring bed of another outer size cannot be compared: exit 1, both sizes named.
    table1.write_text("\n".join([HEADER, rows[1], rows[2].replace("B,ring,12.7,12.7", "B,ring,10,12.7")]) + "\n")
    rc, out, err = accounting(table1)
    check(rc == 1 and "10 x 12.7 mm" in err and "12.7 x 12.7 mm" in err, f"accounting, other envelope: exit {rc}, {err.strip()!r}")
    # No solid-cylinder bed: exit 1, the file named.
    table1.write_text("\n".join([HEADER, rows[2]]) + "\n")
    rc, out, err = accounting(table1)
    check(rc == 1 and "table1.csv" in err and "solid-cylinder" in err, f"accounting without HC1: exit {rc}, {err.strip()!r}")

sys.exit(1 if FAILS else 0)
