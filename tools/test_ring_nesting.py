#!/usr/bin/python3
"""Tests of tools/ring-nesting.py overlap on pose tables whose answers are known:
coaxial rings sunk into each other by a given depth (overlap share = depth / height),
rings offset sideways and sunk (each fills the other's hole and overlaps its solid),
the same pair just apart (nothing), and a malformed table (a clear error, exit 1)."""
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

sys.exit(1 if FAILS else 0)
