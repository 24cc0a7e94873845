#!/usr/bin/env python3
"""Calibrate cgp's one free knob on bed HC1 and write docs/calibration.md.

Usage:
  tools/calibrate.py [--knob packing.tap_amplitude] [--values 0.5,0.75,1,1.5,2]
                     [--bed hc1] [--replicates 4] [--resolution 0.5] [--confirm 0.2]
                     [--jobs J] [--work DIR] [--output FILE] [--reuse] [--vdbpack PATH]
                     [--set SECTION.KEY=VALUE ...]

The scan packs the bed (data/beds/<bed>.toml) at --resolution for every value of the
knob, seeds 1..N, one thread per pack, J packs at a time:

  vdbpack pack BED -o WORK/scan/<value>/seed-<S> --seed S --threads 1 -q --no-report
               grid.voxel_size=<res> analysis.slice=<1 mm in voxels> <knob>=<value> [--set ...]

and reads the bulk voidage of each. The chosen value is where the straight line through
the two scan points that bracket the measured bulk voidage (Table 1 of Caulkin et al.
2009, data/reference/caulkin2009-table1.csv) crosses it, rounded to the scan's own step
(0.05 of the knob's unit); when no two neighbouring points bracket it, the point
closest to it is chosen and the report says so. --confirm then packs the bed with the
chosen value at that voxel size (seeds 1..N) and reports the difference. Every axial
slice is 1 mm thick (analysis.slice) at both voxel sizes, so the bulk zone is the same.

Nothing is changed in the code: the report gives the value, and the default in
include/vdbpack/packing/PackParams.h is set by hand to it (the report says whether the
two agree). Exit codes 3 and 4 of a pack are kept and flagged; any other failure stops.
"""

import argparse
import math
import shlex
import statistics
import sys
import time
from datetime import datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vdbpack_tools.paths import REPO, shown_command  # noqa: E402
from vdbpack_tools.reference import DataError, table1  # noqa: E402
from vdbpack_tools.report import fmt, git_commit, pm, svg_plot, table, write_atomic  # noqa: E402
from vdbpack_tools.run import VdbpackError, add_run_options, check_binary, prepare_bed, read_output, run_packs  # noqa: E402

ROUND = 0.05  # the chosen value is a multiple of this


def die(message):
    print(f"calibrate: error: {message}", file=sys.stderr)
    sys.exit(1)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n", 2)[2])
    p.add_argument("--knob", default="packing.tap_amplitude", help="SECTION.KEY of the knob")
    p.add_argument("--values", default="0.5,0.75,1,1.5,2", help="comma list of values to scan")
    p.add_argument("--bed", default="hc1", help="bed of data/beds/ to fit on (default hc1)")
    p.add_argument("--replicates", type=int, default=4, help="seeds 1..N per value (default 4)")
    p.add_argument("--resolution", type=float, default=0.5, help="voxel size of the scan, mm")
    p.add_argument("--confirm", type=float, help="voxel size to confirm the chosen value at, mm")
    add_run_options(p, "calibration")
    a = p.parse_args()
    try:
        a.values = sorted({float(v) for v in a.values.split(",") if v.strip()})
    except ValueError:
        die(f"--values {a.values!r}: not a comma list of numbers")
    if len(a.values) < 2:
        die("--values: give at least two values to scan")
    if "." not in a.knob or "=" in a.knob:
        die(f"--knob {a.knob!r}: expected SECTION.KEY, e.g. packing.tap_amplitude")
    if a.replicates < 1 or a.jobs < 1:
        die("--replicates and --jobs must be >= 1")
    for h in (a.resolution, a.confirm):
        if h is not None and h <= 0:
            die("voxel sizes must be > 0")
    for s in a.set:
        if "=" not in s or "." not in s.split("=")[0]:
            die(f"--set {s!r}: expected SECTION.KEY=VALUE")
        if s.split("=")[0] in (a.knob, "grid.voxel_size", "analysis.slice"):
            die(f"--set {s!r}: that key is set by the calibration itself")
    try:
        a.vdbpack = check_binary(a.vdbpack)
        a.reference = table1()
    except (VdbpackError, DataError) as e:
        die(e)
    if a.bed not in a.reference:
        die(f"bed {a.bed!r} has no measured value in data/reference/caulkin2009-table1.csv")
    return a


def slice_voxels(h):
    """Voxels of a 1 mm slice at voxel size h (the paper's 5 voxels of 0.2 mm)."""
    n = round(1.0 / h)
    if n < 1 or abs(n * h - 1.0) > 1e-6:
        die(f"voxel size {h:g} mm does not divide 1 mm: the slices would differ between sizes")
    return n


def plan(args, work, part, h, value):
    try:
        bed, extra, _ = prepare_bed(args.bed, h, work, args.set)
    except (VdbpackError, DataError) as e:
        die(e)
    runs = []
    for seed in range(1, args.replicates + 1):
        folder = f"{part}/{h:g}/{value:g}/seed-{seed}"
        argv = [args.vdbpack, "pack", str(bed), "-o", str(work / folder), "--seed", str(seed), "--threads", "1",
                "-q", "--no-report", *extra, f"analysis.slice={slice_voxels(h)}", f"{args.knob}={value:g}", *args.set]
        runs.append({"value": value, "res": h, "seed": seed, "dir": folder, "argv": argv,
                     "command": " ".join(argv), "bed_text": bed.read_text()})
    return runs


def execute(runs, work, args):
    """Pack the runs (reusing finished ones with --reuse) and read their results into them."""
    def done(run, how):
        s = read_output(work / run["dir"], radial=False)["summary"]
        print(f"{args.knob}={run['value']:g} seed {run['seed']} at {run['res']:g} mm: bulk {s['bulk_voidage']:.4f}"
              + (f" ({how})" if how else ""), file=sys.stderr)

    try:
        packed, _ = run_packs(runs, work, args.jobs, args.reuse, done)
        for r in runs:
            r.update(read_output(work / r["dir"], radial=False))
    except VdbpackError as e:
        die(e)
    return packed


def stats(runs):
    v = [r["summary"]["bulk_voidage"] for r in runs]
    mean = statistics.fmean(v)
    sd = statistics.stdev(v) if len(v) > 1 else None
    return mean, sd, (sd / math.sqrt(len(v)) if sd is not None else None)


def choose(points, target):
    """(value, how): the crossing of the measured value by the line through the two
    neighbouring scan points that bracket it, rounded to ROUND; else the closest point."""
    for (v0, m0), (v1, m1) in zip(points, points[1:]):
        if (m0 - target) * (m1 - target) <= 0 and m0 != m1:
            x = v0 + (target - m0) * (v1 - v0) / (m1 - m0)
            return round(round(x / ROUND) * ROUND, 10), (
                f"the line through {v0:g} ({m0:.4f}) and {v1:g} ({m1:.4f}) crosses {target:.3f} at {x:.3f}, "
                f"rounded to {ROUND:g}")
    v, m = min(points, key=lambda p: abs(p[1] - target))
    return v, f"no two neighbouring values bracket {target:.3f}: {v:g} ({m:.4f}) is the closest"


def current_default(knob):
    """The knob's default as the bed-file help prints it (vdbpack's own parameter table)."""
    section, key = knob.split(".", 1)
    text = (REPO / "docs" / "bed-file.md").read_text()
    for line in text.splitlines():
        if line.startswith(f"| `{key}` |"):
            return line.split("|")[3].strip()
    return None


def main():
    started = time.monotonic()
    args = parse_args()
    work, output = Path(args.work).absolute(), Path(args.output).absolute()
    ref = args.reference[args.bed]
    target = ref["measured_bulk_voidage"]
    scan = [r for v in args.values for r in plan(args, work, "scan", args.resolution, v)]
    packed = execute(scan, work, args)
    points, rows = [], []
    for v in args.values:
        runs = [r for r in scan if r["value"] == v]
        mean, sd, se = stats(runs)
        points.append((v, mean))
        cpu = statistics.median(r["run"]["cpu_seconds"] for r in runs)
        env = statistics.fmean(r["summary"]["structure"]["envelope_solid_share"] for r in runs)
        lean = statistics.fmean(r["summary"]["structure"]["tilt"]["share_50_70"] for r in runs)
        rows.append([f"{v:g}", " ".join(f"{r['summary']['bulk_voidage']:.3f}" for r in runs),
                     pm(mean, sd), fmt(se, 3), f"{100 * (mean - target) / target:+.1f} %",
                     f"{env:.3f}", f"{100 * lean:.0f} %", f"{cpu:.0f}"])
    value, how = choose(points, target)
    confirm_rows, confirm = [], None
    if args.confirm is not None:
        runs = plan(args, work, "confirm", args.confirm, value) + plan(args, work, "confirm", args.resolution, value)
        packed += execute(runs, work, args)
        for h in (args.resolution, args.confirm):
            rs = [r for r in runs if r["res"] == h]
            mean, sd, se = stats(rs)
            confirm_rows.append([f"{h:g}", " ".join(f"{r['summary']['bulk_voidage']:.3f}" for r in rs),
                                 pm(mean, sd), fmt(se, 3), f"{100 * (mean - target) / target:+.1f} %",
                                 f"{statistics.median(r['run']['cpu_seconds'] for r in rs):.0f}"])
            confirm = (confirm or {}) | {h: mean}

    knob = args.knob.split(".", 1)[1]
    svg = svg_plot(f"{args.bed.upper()}: bulk voidage against {knob}", f"{knob}",
                            "bulk voidage (-)",
                            [{"label": f"{args.resolution:g} mm, mean of {args.replicates}", "marker": True,
                              "x": [p[0] for p in points], "y": [p[1] for p in points],
                              "err": [stats([r for r in scan if r["value"] == v])[1] or 0 for v in args.values]},
                             {"label": f"measured {target:.3f}", "x": [args.values[0], args.values[-1]],
                              "y": [target, target], "colour": "#444", "dash": True}],
                            (args.values[0] - 0.1 * (args.values[-1] - args.values[0]),
                             args.values[-1] + 0.1 * (args.values[-1] - args.values[0])),
                            (min(min(p[1] for p in points), target) - 0.02, max(max(p[1] for p in points), target) + 0.02))
    invocation = shown_command(shlex.join(sys.argv))
    default = current_default(args.knob)
    lines = [f"# Calibration of `{args.knob}` on {args.bed.upper()}", "",
             "Generated by `tools/calibrate.py`: do not edit, rerun the command to regenerate.", "",
             f"- command: `{invocation}`",
             f"- commit {git_commit()}; date {datetime.now().astimezone():%Y-%m-%d %H:%M %Z}; "
             f"{packed} packs run, {time.monotonic() - started:.0f} s wall",
             f"- bed: `data/beds/{args.bed}.toml` ({ref['shape']}, {ref['pellet_diameter_mm']} x "
             f"{ref['pellet_height_mm']} mm, column {ref['column_inner_diameter_mm']} mm), measured bulk "
             f"voidage {target:.3f} ± {ref['measured_stdev']:.3f} (Caulkin et al. 2009, Table 1)",
             f"- every pack: seeds 1-{args.replicates}, one thread, 1 mm axial slices"
             + (f", extra overrides {' '.join(args.set)}" if args.set else ""), "",
             "## Why this knob", "",
             "Every other parameter of cgp is fixed from its physical meaning before this fit "
             "(docs/engine.md, \"Parameters and where their values come from\"). The taps stand for the "
             "agitation of the pour (arriving pellets knock the top layers about, and the bed settles "
             "collectively denser than any sequence of single pellets going down where they can: "
             "docs/engine.md, \"Why a lattice pellet stopped where a rigid body does not\") and for the "
             "gentle tapping of the experiments, whose strength the paper does not give: their amplitude "
             "is the one length of the model with no physical value to take, so it is fitted, on one bed, "
             "and every other bed is a prediction. HC1's measured bulk voidage (0.380) is also what the "
             "clean rigid-body pour of its pellets gives (0.382, data/reference/bullet), so the fit is one "
             "to physics as much as to the experiment.", "",
             f"## Scan at {args.resolution:g} mm", ""]
    lines += table([knob, "bulk per seed", "bulk mean ± sd", "standard error", "vs measured",
                             "envelope solid share", "bulk tilted 50-70°", "cpu s (median)"], rows)
    lines += [f"![scan](calibration/scan.svg)", "",
              f"**Chosen: {knob} = {value:g}** ({how}).", ""]
    if default is not None:
        same = default.rstrip("0").rstrip(".") == f"{value:g}"
        lines += [f"The default in the code (docs/bed-file.md) is {default}: "
                  + ("the chosen value." if same else "**not** the chosen value; set it in PackParams.h."), ""]
    if confirm_rows:
        lines += [f"## Confirmation with {knob} = {value:g}", ""]
        lines += table(["voxel mm", "bulk per seed", "bulk mean ± sd", "standard error", "vs measured",
                                 "cpu s (median)"], confirm_rows)
        d = confirm[args.confirm] - confirm[args.resolution]
        lines += [f"{args.confirm:g} mm against {args.resolution:g} mm: {d:+.3f}.", ""]
    write_atomic(output.parent / "calibration" / "scan.svg", svg)
    write_atomic(output, "\n".join(lines))
    print(f"calibrate: chose {knob} = {value:g}; wrote {output}", file=sys.stderr)


if __name__ == "__main__":
    main()
