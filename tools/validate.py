#!/usr/bin/env python3
"""Validation run of vdbpack: pack the beds of Caulkin et al. (2009), write docs/validation.md.

Usage:
  tools/validate.py [--beds hc|shell|all|hc1,hc4,ca3] [--modes cgp,walk] [--replicates N]
                    [--resolution MM] [--jobs J] [--work DIR] [--output FILE] [--reuse]
                    [--vdbpack PATH] [--set SECTION.KEY=VALUE ...]
                    [--resolution-study [--study-beds hc1,ca3] [--study-sizes 0.4,0.3,0.2]]
                    [--physics [--physics-fine spheres-dd5,hc1]]

Each run is `vdbpack pack BED -o WORK/<res>/<bed>/<mode>/seed-<S> --seed S --threads 1
--mode M -q --no-report grid.voxel_size=<res> [adaptations] [--set values]`, seeds 1..N,
J runs at a time. Exit codes 3 (feed blocked) and 4 (max steps) are kept and flagged in
the report; any other failure stops the validation (exit 1).

Coarse voxels: a voxel size above a bed's container wall or base thickness (0.6 mm) is
refused by vdbpack, and the container cannot be overridden, so the run then uses a copy
of the bed file (WORK/<res>/<bed>/bed.toml) with those thicknesses raised to one voxel
(outside the packing space). When rings would be narrower than one voxel,
analysis.rings=floor(R / voxel size) is passed. The report lists every adaptation.

The report is regenerated from WORK/index.json, which lists the runs of each section:
  - main: per bed and mode the runs of the latest invocation that packed them, so
    `--modes cgp` replaces a bed's cgp runs and keeps its walk runs. Runs of earlier
    invocations are kept when those used the same --set values, else dropped from the
    report (the run folders stay); each table says which voxel size its runs used.
  - study: per bed and voxel size the resolution-study runs, kept the same way.
  - physics: per bed and voxel size the runs of the comparison against physics (--physics):
    every bed of PHYSICS at its coarse voxel size (20-25 voxels per d_pv, as users run), and
    the --physics-fine beds also at half that size; cgp only. Each run's pellets.csv is
    measured again as a pose table at 0.2 mm (`vdbpack analyze --poses`), as the rigid-body
    beds of data/reference/bullet are, so that both are measured alike.
--resolution-study or --physics alone runs that part only (the main sections stay as they
were); with an explicit --beds it runs both. A run whose folder was later overwritten by a different
command is left out of the report with a note. --reuse skips runs whose run.json and
summary.json exist, whose run.json command_line is the same command and whose bed.toml
is the same bed file (a rebuilt vdbpack is not detected).
"""

import argparse
import json
import math
import os
import platform
import shlex
import statistics
import sys
import time
import tomllib
from datetime import datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from vdbpack_tools.paths import REPO, shown_command, shown_path  # noqa: E402,F401 (REPO: for the tests)
from vdbpack_tools.reference import BLENDER_RUNS, BULLET_RUNS, DataError, pose_table, table1  # noqa: E402
from vdbpack_tools.report import (PALETTE, fmt, fpct, git_commit, mean_sd, pct, pm, svg_plot, table,  # noqa: E402
                                  write_atomic, yn)
from vdbpack_tools.run import (VdbpackError, add_run_options, analyze_poses, check_binary, is_current,  # noqa: E402
                               prepare_bed, read_output, run_packs)
from vdbpack_tools import reference  # noqa: E402

HC_BEDS = ["hc1", "hc2", "hc3", "hc4", "hc5"]
SHELL_BEDS = ["ca3", "ca4", "ta1", "ta2", "oa1", "oa2"]
SPHERE_BEDS = ["spheres-dd3", "spheres-dd5", "spheres-dd10"]
GROUPS = {"hc": HC_BEDS, "shell": SHELL_BEDS, "spheres": SPHERE_BEDS, "all": HC_BEDS + SHELL_BEDS + SPHERE_BEDS}
MODES = ["cgp", "walk"]
# The bed cgp's one free knob is fitted on (tools/calibrate.py, docs/calibration.md); the
# others are predictions. HC5 stays out of the fit and the mean: its measured value does
# not fit its stated geometry (docs/engine.md, "HC5").
FITTED = {"hc1": "fitted (tap_amplitude, docs/calibration.md)"}
OUT_OF_MEAN = {"hc5": "outside the mean: the measured value does not fit the stated geometry (docs/engine.md)"}
MEAN_BEDS = [b for b in HC_BEDS if b not in OUT_OF_MEAN]
# Rigid-body reference beds measured with our analysis (data/reference/blender/README.md):
# (run, bed file, contact model). HC1's hull run is the like-for-like reference of our solid
# cylinders; the mesh runs share the rings' contact model.
RIGID_BODY = BLENDER_RUNS
# Rigid-body beds with clean contacts (data/reference/bullet/README.md: Bullet, every pellet a
# convex prism or a compound of convex ring sectors, friction 0.5, no taps): per bed, its runs.
# The like-for-like physics reference of every bed's structure, solid and ring alike.
RIGID_BODY_CLEAN = {b: BULLET_RUNS[b] for b in ("hc1", "hc2", "hc3", "hc4")}
# The comparison against physics: per bed, its coarse voxel size (about 20-25 voxels per
# d_pv, the resolution users run) and the clean rigid-body pours of the same pellets in
# data/reference/bullet (README there; friction 0.5, untapped). Every figure of both is
# measured on the pose table voxelised at PHYSICS_H.
PHYSICS = {
    "spheres-dd3": (0.4, BULLET_RUNS["spheres-dd3"]),
    "spheres-dd5": (0.4, BULLET_RUNS["spheres-dd5"]),
    "spheres-dd10": (0.4, BULLET_RUNS["spheres-dd10"]),
    "hc1": (0.5, BULLET_RUNS["hc1"]),
    "hc4": (0.5, BULLET_RUNS["hc4"]),
    "ta1": (0.4, BULLET_RUNS["ta1"]),
}
PHYSICS_H = 0.2
PHYSICS_RMS_RANGE = (0.1, 3.0)  # d_pv from the wall over which the radial profiles are compared
COLOURS = {"cgp": "#1f77b4", "walk": "#d62728"}


def die(message):
    print(f"validate: error: {message}", file=sys.stderr)
    sys.exit(1)


def csv_list(text, valid=None, what="value"):
    items = [t.strip() for t in text.split(",") if t.strip()]
    for item in items:
        if valid is not None and item not in valid:
            die(f"unknown {what} {item!r}; valid: {', '.join(valid)}")
    return items


def parse_beds(text):
    beds = []
    for token in csv_list(text.lower()):
        for bed in GROUPS.get(token, [token]):
            if bed not in GROUPS["all"]:
                die(f"unknown bed {token!r}; valid: hc, shell, all or a comma list of "
                    + ", ".join(GROUPS["all"]))
            if bed not in beds:
                beds.append(bed)
    return beds


def parse_sizes(text):
    try:
        sizes = [float(s) for s in csv_list(text)]
    except ValueError:
        die(f"--study-sizes {text!r}: not a comma list of numbers")
    if not sizes or min(sizes) <= 0:
        die("--study-sizes: voxel sizes must be > 0")
    return sizes


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n", 2)[2])
    p.add_argument("--beds", help="hc, shell, all or a comma list (default hc)")
    p.add_argument("--modes", default="cgp,walk", help="comma list of cgp, walk")
    p.add_argument("--replicates", type=int, default=4, help="seeds 1..N (default 4)")
    p.add_argument("--resolution", type=float, help="voxel size in mm (default: the bed file's)")
    add_run_options(p, "validation")
    p.add_argument("--resolution-study", action="store_true", help="run the resolution study")
    p.add_argument("--study-beds", default="hc1,ca3", help="beds of the study (default hc1,ca3)")
    p.add_argument("--study-sizes", default="0.4,0.3,0.2", help="voxel sizes of the study, mm")
    p.add_argument("--physics", action="store_true", help="run the comparison against physics (PHYSICS beds)")
    p.add_argument("--physics-fine", default="spheres-dd5,hc1",
                   help="beds of the comparison also packed at half their coarse voxel size (default spheres-dd5,hc1; '' for none)")
    args = p.parse_args()
    if args.replicates < 1 or args.jobs < 1:
        die("--replicates and --jobs must be >= 1")
    if args.resolution is not None and args.resolution <= 0:
        die("--resolution must be > 0")
    for s in args.set:
        if "=" not in s or "." not in s.split("=")[0]:
            die(f"--set {s!r}: expected SECTION.KEY=VALUE")
        if s.startswith("grid.voxel_size="):
            die("--set grid.voxel_size: use --resolution (or --study-sizes)")
    args.run_main = args.beds is not None or not (args.resolution_study or args.physics)
    args.beds = parse_beds(args.beds or "hc")
    args.modes = csv_list(args.modes, MODES, "mode")
    args.study_beds = parse_beds(args.study_beds)
    args.study_sizes = parse_sizes(args.study_sizes)
    args.physics_fine = [b for b in parse_beds(args.physics_fine)] if args.physics_fine else []
    for b in args.physics_fine:
        if b not in PHYSICS:
            die(f"--physics-fine: {b} is not a bed of the comparison ({', '.join(PHYSICS)})")
    return args


# ---------------------------------------------------------------- planning and running

def bed_file(bed):
    try:
        return reference.bed_file(bed)
    except DataError as e:
        die(e)


def plan_runs(beds, modes, sizes, args, work, adaptations):
    """Run records for beds x modes x sizes (None: the bed file's size) x seeds."""
    runs = []
    for bed in beds:
        for size in sizes:
            h = size if size is not None else tomllib.loads(bed_file(bed).read_text())["grid"]["voxel_size"]
            try:
                path, extra, notes = prepare_bed(bed, h, work, args.set)
            except VdbpackError as e:
                die(e)
            text = path.read_text()
            if notes:
                adaptations[(bed, h)] = notes
            for mode in modes:
                for seed in range(1, args.replicates + 1):
                    folder = f"{h:g}/{bed}/{mode}/seed-{seed}"
                    cmd = [args.vdbpack, "pack", str(path), "-o", str(work / folder), "--seed",
                           str(seed), "--threads", "1", "--mode", mode, "-q", "--no-report",
                           *extra, *args.set]
                    runs.append({"bed": bed, "mode": mode, "seed": seed, "res": h,
                                 "dir": folder, "command": " ".join(cmd), "argv": cmd,
                                 "bed_text": text})
    return runs


def execute(runs, work, args):
    """Pack every run (reusing finished ones with --reuse); stop everything on a failure."""
    try:
        return run_packs(runs, work, args.jobs, args.reuse, lambda run, how: progress(run, work, how))
    except VdbpackError as e:
        die(e)


def progress(run, work, how):
    out = read_output(work / run["dir"], radial=False)
    done, summary = out["run"], out["summary"]
    flag = "" if done["stopped"] == "complete" else f", stopped: {done['stopped']}"
    print(f"{run['bed']} {run['mode']} seed {run['seed']} at {run['res']:g} mm: bulk "
          f"{summary['bulk_voidage']:.4f}, wall {done['wall_seconds']:.1f} s{flag}"
          + (f" ({how})" if how else ""), file=sys.stderr)


# ---------------------------------------------------------------- results

def load_section(section, work, key, excluded):
    """{bed: {run[key]: [result, ...]}} for the runs of an index section that are still
    current (key "mode" for the main sections, "res" for the study)."""
    out = {}
    for bed, entry in section.items():
        for rec in entry["runs"]:
            if not is_current(work / rec["dir"], rec["command"]):
                excluded.append(f"{bed.upper()} {rec['mode']} seed {rec['seed']} at {rec['res']:g} mm")
                continue
            result = {**rec, **read_output(work / rec["dir"])}
            out.setdefault(bed, {}).setdefault(rec[key], []).append(result)
    order = (lambda k: MODES.index(k) if k in MODES else len(MODES)) if key == "mode" else (lambda k: k)
    return {bed: dict(sorted(parts.items(), key=lambda kv: order(kv[0]))) for bed, parts in out.items()}


def mean_profile(results):
    """Ring-by-ring mean and stdev across replicates: (x in d_pv, mean, stdev or None)."""
    rings = len(results[0]["radial"])
    if any(len(r["radial"]) != rings for r in results):
        die("replicates with different ring counts cannot be averaged")
    x = [row["wall_distance_dpv"] for row in results[0]["radial"]]
    stats = [mean_sd([r["radial"][i]["voidage"] for r in results]) for i in range(rings)]
    return x, [m for m, _ in stats], [s for _, s in stats]


def first_extrema(x, y):
    """Indexes of the first minimum and first peak of a profile (x in d_pv, the wall ring
    first), None when not found. The rule of vdbpack's own analysis (docs/analysis.md): the
    lowest ring within 1 d_pv of the wall, if below the wall ring, then the highest ring
    within 1 d_pv after it. A ring bed's shallower dip near the wall (the holes of rings
    standing on edge there) is not taken for the first minimum."""
    near = [i for i in range(len(y)) if x[i] <= 1.0]
    if len(y) < 3 or not near:
        return None, None
    lo = min(near, key=lambda i: (y[i], i))
    if not y[lo] < y[0]:
        return None, None
    after = [i for i in range(lo + 1, len(y)) if x[i] <= x[lo] + 1.0]
    hi = max(after, key=lambda i: (y[i], -i), default=None)
    if hi is not None and not y[hi] > y[lo]:
        hi = None
    return lo, hi


# ---------------------------------------------------------------- plotting

def radial_plot(bed, by_mode, xmax, measured):
    """Mean radial profile of each mode up to xmax d_pv, with the measured bulk voidage
    (None: none; the legend then goes to the bottom, clear of tube rings at 1.0)."""
    series = []
    for mode, results in by_mode.items():
        x, m, s = mean_profile(results)
        keep = [i for i, v in enumerate(x) if v <= xmax]
        x, m = [x[i] for i in keep], [m[i] for i in keep]
        band = None
        if s[0] is not None:
            band = ([m[k] - s[i] for k, i in enumerate(keep)], [m[k] + s[i] for k, i in enumerate(keep)])
        series.append({"label": f"{mode} (mean of {len(results)})", "x": x, "y": m,
                       "band": band, "colour": COLOURS[mode]})
    if measured is not None:
        series.append({"label": "measured bulk voidage", "x": [0, xmax], "y": [measured] * 2,
                       "colour": "#444", "dash": True})
    return svg_plot(f"{bed.upper()}: radial voidage", "distance from the column wall (d_pv)",
                    "voidage (-)", series, (0, xmax), (0, 1), legend_top=measured is not None)


def study_plot(study):
    series = []
    for bed, by_size in study.items():
        sizes = sorted(by_size, reverse=True)
        stats = [mean_sd([r["summary"]["bulk_voidage"] for r in by_size[h]]) for h in sizes]
        walls = [statistics.median(r["run"]["wall_seconds"] for r in by_size[h]) for h in sizes]
        series.append({"label": bed.upper(), "marker": True, "y": [m for m, _ in stats],
                       "x": [by_size[h][0]["summary"]["geometry"]["dpv_mm"] / h for h in sizes],
                       "err": [sd or 0 for _, sd in stats], "labels": [f"{w:.1f} s" for w in walls]})
    lo = min(y - e for s in series for y, e in zip(s["y"], s["err"]))
    hi = max(y + e for s in series for y, e in zip(s["y"], s["err"]))
    pad = max(0.01, 0.15 * (hi - lo))
    xmax = max(x for s in series for x in s["x"])
    return svg_plot("Bulk voidage against resolution (labels: median wall time)", "voxels per d_pv",
                    "bulk voidage (-)", series, (0, xmax * 1.15), (lo - pad, hi + pad))


# ---------------------------------------------------------------- report

def bulk(results):
    return mean_sd([r["summary"]["bulk_voidage"] for r in results or []])


def summary_section(main, ref, work, vdbpack):
    beds = [b for b in HC_BEDS if b in main]
    if not beds:
        return []
    # The clean rigid-body pour of the same pellets (data/reference/bullet), measured alike.
    rigid = {b: statistics.fmean(pose_analysis(pose_table("bullet", run), b,
                                               work / "rigid-body" / f"{PHYSICS_H:g}" / "bullet" / run,
                                               vdbpack)["summary"]["bulk_voidage"] for run in RIGID_BODY_CLEAN[b])
             for b in beds if b in RIGID_BODY_CLEAN}
    errors = {name: {} for name in ("cgp", "walk", "DigiCGP (paper)", "DigiPac (paper)")}
    rows = []
    for bed in beds:
        m = ref[bed]
        measured = m["measured_bulk_voidage"]
        role = FITTED.get(bed) or OUT_OF_MEAN.get(bed) or "prediction"
        row = [bed.upper(), role, pm(measured, m["measured_stdev"]),
               "–" if bed not in rigid else f"{rigid[bed]:.3f} ({fpct(pct(rigid[bed], measured))})"]
        for mode in MODES:
            mean, sd = bulk(main[bed].get(mode))
            errors[mode][bed] = pct(mean, measured)
            row += [pm(mean, sd), fpct(errors[mode][bed])]
        for name, col in (("DigiCGP (paper)", "digicgp"), ("DigiPac (paper)", "digipac")):
            errors[name][bed] = pct(m[f"{col}_bulk_voidage"], measured)
            row += [pm(m[f"{col}_bulk_voidage"], m[f"{col}_stdev"]), fpct(errors[name][bed])]
        rows.append(row)
    sizes = {mode: sorted({r["res"] for b in beds for r in main[b].get(mode, [])}) for mode in MODES}
    sizes = {mode: hs for mode, hs in sizes.items() if hs}
    if len({tuple(hs) for hs in sizes.values()}) <= 1:
        at = f"at {', '.join(f'{h:g}' for h in next(iter(sizes.values()), []))} mm voxels"
    else:
        at = "(" + "; ".join(f"{mode} at {', '.join(f'{h:g}' for h in hs)} mm voxels" for mode, hs in sizes.items()) + ")"
    out = ["## Bulk voidage of the conventional beds", "",
           f"Ours {at}: mean ± sample stdev over the "
           "replicates (seeds); measured: mean ± stdev of the paper's five trials; paper "
           "simulations at 0.2 mm; the clean rigid body: the untapped Bullet pours of the stated "
           "pellets (data/reference/bullet/, their seed mean at 0.2 mm, and its difference from the "
           "measured value), the physics the engine is compared with (section *Against physics*); "
           "% error = (value - measured) / measured. cgp's one free knob "
           "was fitted on HC1 (its row is not a prediction); every other bed is a prediction. "
           "The means and targets are over " + ", ".join(b.upper() for b in MEAN_BEDS) + ".", ""]
    out += table(["bed", "cgp", "measured", "clean rigid body", "ours cgp", "error", "ours walk", "error", "DigiCGP (paper)",
                  "error", "DigiPac (paper)", "error"], rows)
    mae = {}
    for name, per_bed in errors.items():
        known = [abs(p) for b, p in per_bed.items() if p is not None and b in MEAN_BEDS]
        mae[name] = statistics.fmean(known) if known else None
        if known:
            out.append(f"- mean absolute error over {', '.join(b.upper() for b in MEAN_BEDS if b in per_bed)}, "
                       f"{name}: {mae[name]:.1f} %")
    cgp = {b: p for b, p in errors["cgp"].items() if p is not None and b in MEAN_BEDS}
    far = [f"{b.upper()} {p:+.1f} %" for b, p in cgp.items() if abs(p) > 3]
    predicted = [abs(p) for b, p in cgp.items() if b not in FITTED]
    out.append("- target, every cgp bed of the mean within 3 % of the measured value: "
               + ("–" if not cgp else "yes" if not far else "no (" + ", ".join(far) + ")"))
    out.append("- target, cgp mean absolute error at most 2 %: "
               + yn(None if mae["cgp"] is None else mae["cgp"] <= 2))
    if predicted:
        out.append(f"- cgp mean absolute error of the predictions alone ({len(predicted)} beds): "
                   f"{statistics.fmean(predicted):.1f} %")
    return out + [""]


def replicate_table(by_mode):
    rows, within = [], []
    for mode, results in by_mode.items():
        for r in sorted(results, key=lambda r: r["seed"]):
            s, run = r["summary"], r["run"]
            contacts = s.get("contacts") or {}
            z = contacts.get("coordination_number_interior") if contacts.get("available") else None
            rows.append([mode, r["seed"], fmt(s["bulk_voidage"], 4), fmt(s["bulk_voidage_stdev"], 4),
                         s["bulk_slices"], fmt(s["packing_height_mm"], 1), run["pellets_fed"],
                         run["steps"], run["stopped"], fmt(run["wall_seconds"], 1),
                         fmt(run["cpu_seconds"], 1), fmt(run["peak_memory_mb"], 0), fmt(z, 2)])
        mean = mean_sd([r["summary"]["bulk_voidage_stdev"] for r in results])[0]
        within.append(f"{mode} {fmt(mean, 4)}")
    out = table(["mode", "seed", "bulk", "within-bed stdev", "slices", "H mm", "fed", "steps",
                 "stopped", "wall s", "cpu s", "peak MB", "Z interior"], rows)
    return out + ["Mean within-bed stdev (slice to slice): " + ", ".join(within) + ".", ""]


def extrema_table(by_mode, targets):
    rows = []
    for mode, results in by_mode.items():
        x, y, _ = mean_profile(results)
        lo, hi = first_extrema(x, y)
        row = [mode, fmt(y[0]), "–" if lo is None else f"{x[lo]:.2f} d_pv, {y[lo]:.3f}",
               "–" if hi is None else f"{x[hi]:.2f} d_pv, {y[hi]:.3f}"]
        if targets:
            row += [yn(y[0] > 0.9), yn(None if lo is None else 0.4 <= x[lo] <= 0.8),
                    yn(None if hi is None else 0.8 <= x[hi] <= 1.3)]
        rows.append(row)
    head = ["mode", "wall ring", "first minimum", "first peak"]
    if targets:
        head += ["wall ring > 0.9", "minimum at 0.4-0.8 d_pv", "peak at 0.8-1.3 d_pv"]
    return table(head, rows)


def geometry_line(by_mode):
    g = next(iter(by_mode.values()))[0]["summary"]["geometry"]
    sizes = {mode: sorted({r["summary"]["geometry"]["voxel_size_mm"] for r in rs}) for mode, rs in by_mode.items()}
    if len({tuple(v) for v in sizes.values()}) == 1:
        voxels = (f"voxel size {g['voxel_size_mm']:g} mm "
                  f"({g['dpv_mm'] / g['voxel_size_mm']:.1f} voxels per d_pv)")
    else:
        voxels = "voxel size " + ", ".join(
            f"{'/'.join(f'{h:g}' for h in hs)} mm in {mode} ({g['dpv_mm'] / hs[0]:.1f} voxels per d_pv)"
            for mode, hs in sizes.items())
    return f"d_pv {g['dpv_mm']:.2f} mm, d_ps {g['dps_mm']:.2f} mm, {voxels}."


SHORT_BED = 0.9  # a bed settled below this fraction of the measured height is flagged


def bed_sections(main, ref, svg_dir, svgs):
    if not any(b in main for b in HC_BEDS):
        return []
    out = ["## The conventional beds one by one", "",
           f"Radial profiles: the replicates' `radial.csv` averaged ring by ring, the band is ± one "
           f"stdev across replicates. First minimum (of the mean profile): the lowest ring within "
           f"1 d_pv of the wall; first peak: the highest ring within 1 d_pv after it (the rule of "
           f"vdbpack's own summary.json, docs/analysis.md). The ring beds also show a shallower "
           f"dip nearer the wall, from the holes of rings standing on edge there. The targets "
           f"take d_p as d_pv.", ""]
    for bed in (b for b in HC_BEDS if b in main):
        by_mode = main[bed]
        name = f"{bed}-radial.svg"
        x = mean_profile(next(iter(by_mode.values())))[0]
        svgs[name] = radial_plot(bed, by_mode, min(3.5, x[-1]), ref[bed]["measured_bulk_voidage"])
        out += [f"### {bed.upper()} ({ref[bed]['shape']})", "", geometry_line(by_mode), ""]
        out += replicate_table(by_mode)
        height = float(ref[bed]["bed_height_mm"])
        short = [f"{r['mode']} seed {r['seed']} (H {r['summary']['packing_height_mm']:.0f} mm, "
                 f"{r['summary']['bulk_slices']} bulk slices)"
                 for rs in by_mode.values() for r in sorted(rs, key=lambda r: r["seed"])
                 if r["summary"]["packing_height_mm"] < SHORT_BED * height]
        if short:
            out += [f"Settled below {SHORT_BED:.0%} of the measured bed height ({height:g} mm), so the bulk "
                    f"figure comes from a thin zone: {', '.join(short)}.", ""]
        out += [f"![{bed.upper()} radial voidage]({svg_dir}/{name})", ""]
        out += extrema_table(by_mode, targets=True)
    return out


def trend_section(main, ref):
    pairs = [("hc1", "<", "hc2"), ("hc2", "<", "hc3"), ("hc3", "<", "hc4"), ("hc5", ">", "hc3")]
    targets = {("hc1", "hc2"), ("hc2", "hc3"), ("hc3", "hc4")}
    if not any(b in main for b in HC_BEDS):
        return []
    values = {"measured": {b: ref[b]["measured_bulk_voidage"] for b in HC_BEDS}}
    for mode in MODES:
        values[f"ours {mode}"] = {b: bulk(main[b].get(mode))[0] for b in HC_BEDS if b in main}
    rows = []
    for a, op, b in pairs:
        cells = []
        for v in values.values():
            if v.get(a) is None or v.get(b) is None:
                cells.append("–")
            else:
                holds = v[a] < v[b] if op == "<" else v[a] > v[b]
                cells.append(f"{yn(holds)} ({v[a]:.3f}, {v[b]:.3f})")
        rows.append([f"{a.upper()} {op} {b.upper()}", yn((a, b) in targets)] + cells)
    return (["## Hole-size trend", "",
             "Bulk voidage should rise with the hole size; the values in brackets are the two "
             "beds' bulk voidages (left bed first). The target is HC1 < HC2 < HC3 < HC4; HC5 is "
             "shown, not a target (its measured value does not fit its geometry).", ""]
            + table(["inequality", "target"] + list(values), rows))


STRUCTURE = [  # (column, value from summary.json's "structure", digits as %)
    ("wall 0.5 d_pv", lambda t: t.get("wall_0_5_dpv_voidage"), False),
    ("wall 1 d_pv", lambda t: t.get("wall_1_dpv_voidage"), False),
    ("core", lambda t: t.get("core_voidage"), False),
    ("envelope solid share", lambda t: t.get("envelope_solid_share"), False),
    ("hole fill", lambda t: t["hole_fill"]["bulk"]["mean"] if t.get("hole_fill", {}).get("available") else None, True),
    ("holes > 1 %", lambda t: t["hole_fill"]["bulk"]["above_1pct"] if t.get("hole_fill", {}).get("available") else None, True),
    ("tilt 50-70°", lambda t: t["tilt"]["share_50_70"] if t.get("tilt", {}).get("available") else None, True),
]


def structure_values(summaries):
    """Mean of each STRUCTURE figure over the summaries (None when unavailable)."""
    out = []
    for _, get, _ in STRUCTURE:
        vals = [get(s.get("structure") or {}) for s in summaries]
        out.append(mean_sd(vals)[0])
    return out


def structure_cells(values):
    return [("–" if v is None else f"{100 * v:.1f} %" if as_pct else f"{v:.3f}")
            for v, (_, _, as_pct) in zip(values, STRUCTURE)]


def analyse_pose_table(source, run, bed, work, h, vdbpack):
    """summary.json of `vdbpack analyze --poses data/reference/SOURCE/RUN/poses.csv --bed BED` at h."""
    try:
        return analyze_poses(vdbpack, pose_table(source, run), bed, h, work / "rigid-body" / f"{h:g}" / source / run,
                             reuse=False)["summary"]
    except (VdbpackError, DataError) as e:
        die(e)


def rigid_body_figures(work, h, vdbpack):
    """Our analysis of the rigid-body pose tables at voxel size h: ({run: (contact model,
    summary)} of data/reference/blender, {bed: [summary of each run]} of the clean beds of
    data/reference/bullet)."""
    blender = {run: (contact, analyse_pose_table("blender", run, bed, work, h, vdbpack)) for run, bed, contact in RIGID_BODY}
    clean = {bed: [analyse_pose_table("bullet", run, bed, work, h, vdbpack) for run in runs]
             for bed, runs in RIGID_BODY_CLEAN.items()}
    return blender, clean


def pose_analysis(poses, bed, folder, vdbpack):
    """{"summary", "radial"} of `vdbpack analyze --poses POSES --bed BED --voxel-size PHYSICS_H`
    into folder; an analysis newer than its pose table is reused."""
    try:
        return analyze_poses(vdbpack, poses, bed, PHYSICS_H, folder, reuse=True)
    except (VdbpackError, DataError) as e:
        die(e)


PHYSICS_FIGURES = [  # (name, value from summary.json, digits)
    ("bulk", lambda s: s["bulk_voidage"]),
    ("wall 0.5 d_pv", lambda s: s["structure"]["wall_0_5_dpv_voidage"]),
    ("core", lambda s: s["structure"]["core_voidage"]),
    ("core coordination", lambda s: s["contacts"]["coordination_number_interior"]),
]


def radial_rms(ours, rigid):
    """Root mean square of the difference of the mean radial profiles over PHYSICS_RMS_RANGE."""
    xo, mo, _ = mean_profile(ours)
    xr, mr, _ = mean_profile(rigid)
    if len(xo) != len(xr):
        die("the comparison against physics needs the same rings for both beds")
    d = [(a - b) ** 2 for x, a, b in zip(xr, mo, mr) if PHYSICS_RMS_RANGE[0] <= x <= PHYSICS_RMS_RANGE[1]]
    return math.sqrt(statistics.fmean(d)) if d else None


def physics_section(physics, work, vdbpack, svg_dir, svgs):
    beds = [b for b in PHYSICS if b in physics]
    if not beds:
        return []
    rows, misses, plots = [], {"bulk": [], "wall": [], "core": [], "rms": [], "cn": [], "res": []}, []
    checked = {k: [] for k in misses}
    for bed in beds:
        h0, runs = PHYSICS[bed]
        rigid = [pose_analysis(pose_table("bullet", run), bed,
                               work / "rigid-body" / f"{PHYSICS_H:g}" / "bullet" / run, vdbpack) for run in runs]
        rv = [[get(r["summary"]) for r in rigid] for _, get in PHYSICS_FIGURES]
        rm = [statistics.fmean(v) for v in rv]
        by_size = {}
        for h in sorted(physics[bed], reverse=True):
            ours = [pose_analysis(work / r["dir"] / "pellets.csv", bed, work / "physics-analysis" / r["dir"], vdbpack)
                    for r in physics[bed][h]]
            ov = [mean_sd([get(o["summary"]) for o in ours]) for _, get in PHYSICS_FIGURES]
            rms = radial_rms(ours, rigid)
            by_size[h] = (ours, ov)
            dpv = ours[0]["summary"]["geometry"]["dpv_mm"]
            err = pct(ov[0][0], rm[0])
            rows.append([bed.upper() if not bed.startswith("spheres") else f"spheres, D/d = {bed[len('spheres-dd'):]}",
                         f"{h:g} ({dpv / h:.0f})", f"{pm(*ov[0])} ({len(ours)})",
                         f"{rm[0]:.3f} ({' '.join(f'{v:.3f}' for v in rv[0])})", fpct(err),
                         f"{ov[1][0]:.3f} / {rm[1]:.3f} ({ov[1][0] - rm[1]:+.3f})",
                         f"{ov[2][0]:.3f} / {rm[2]:.3f} ({ov[2][0] - rm[2]:+.3f})", fmt(rms),
                         f"{ov[3][0]:.2f} / {rm[3]:.2f} ({ov[3][0] - rm[3]:+.2f})"])
            if h == h0:
                for key, ok in (("bulk", abs(err) <= 2), ("wall", abs(ov[1][0] - rm[1]) <= 0.02),
                                ("core", abs(ov[2][0] - rm[2]) <= 0.02), ("rms", rms is not None and rms <= 0.03),
                                ("cn", abs(ov[3][0] - rm[3]) <= 0.3)):
                    checked[key].append(bed)
                    if not ok:
                        misses[key].append(bed)
        if len(by_size) > 1:
            coarse, fine = by_size[max(by_size)][1][0][0], by_size[min(by_size)][1][0][0]
            checked["res"].append(bed)
            if abs(coarse - fine) > 0.01:
                misses["res"].append(f"{bed} ({coarse - fine:+.3f})")
        name = f"physics-{bed}-radial.svg"
        x, m, _ = mean_profile(rigid)
        xmax = min(x[-1], 4.0)
        series = []
        for k, (h, (ours, _)) in enumerate(sorted(by_size.items(), reverse=True)):
            xo, mo, so = mean_profile(ours)
            keep = [i for i, v in enumerate(xo) if v <= xmax]
            band = ([mo[i] - so[i] for i in keep], [mo[i] + so[i] for i in keep]) if so[0] is not None else None
            series.append({"label": f"ours cgp, {h:g} mm (mean of {len(ours)})", "x": [xo[i] for i in keep],
                           "y": [mo[i] for i in keep], "band": band, "colour": PALETTE[2 * k]})
        keep = [i for i, v in enumerate(x) if v <= xmax]
        series.append({"label": f"rigid body (mean of {len(rigid)})", "x": [x[i] for i in keep], "y": [m[i] for i in keep],
                       "colour": "#444", "dash": True})
        svgs[name] = svg_plot(f"{bed}: radial voidage against the rigid body", "distance from the column wall (d_pv)",
                              "voidage (-)", series, (0, xmax), (0, 1))
        plots += [f"![{bed} radial voidage against the rigid body]({svg_dir}/{name})", ""]

    def target(key, text):
        beds_ = checked[key]
        if not beds_:
            return []
        return [f"- target, {text}: " + ("yes" if not misses[key] else
                                          f"no ({', '.join(misses[key])} of {len(beds_)} beds)")]
    out = ["## Against physics: the clean rigid-body pour", "",
           "The same pellets poured, untapped, by a rigid-body solver with clean contacts "
           "(Bullet, `tools/reference/bullet-pour`, friction 0.5, restitution 0.1; the pose tables "
           "and their settings are data/reference/bullet/), against ours with the shipped defaults "
           f"(cgp) at the coarse voxel size users run and, for some beds, at half of it. Every figure "
           f"of both is measured alike: the pose table (our `pellets.csv`) voxelised at "
           f"{PHYSICS_H:g} mm by `vdbpack analyze --poses`, the bed file's analysis (bulk zone and "
           "bands in d_pv). Wall band: voidage within 0.5 d_pv of the column wall; core: beyond "
           "1 d_pv of it (for TA1 also beyond the tubes' bands); core coordination: the mean "
           "number of touching neighbours of the interior pellets (docs/analysis.md). rms: of the "
           "difference between the two mean radial profiles over "
           f"{PHYSICS_RMS_RANGE[0]:g}-{PHYSICS_RMS_RANGE[1]:g} d_pv from the wall. Ours: mean ± "
           "stdev over the seeds; the rigid body: the mean of its seeds (each in brackets). "
           "Nothing of ours was fitted on these beds except HC1 (docs/calibration.md fits the tap "
           "amplitude on HC1's measured bulk voidage, 0.380, which the rigid body matches, 0.382); "
           "every other row is a prediction of physics.", ""]
    out += table(["bed", "voxel mm (per d_pv)", "ours bulk (seeds)", "rigid body bulk (seeds)", "ours vs rigid",
                  "wall band ours / rigid", "core ours / rigid", "radial rms", "core coordination ours / rigid"], rows)
    out += (target("bulk", "bulk within 2 % of the rigid body's seed mean at the coarse size")
            + target("wall", "wall band within 0.02")
            + target("core", "core within 0.02")
            + target("rms", "radial-profile rms at most 0.03")
            + target("cn", "core coordination within 0.3")
            + target("res", "the coarse and the fine size within 0.01 of each other (bulk)"))
    return out + [""] + plots


def structure_section(main, study, work, vdbpack):
    beds = [b for b in HC_BEDS if b in main]
    if not beds:
        return []
    sizes = sorted({r["res"] for b in beds for rs in main[b].values() for r in rs}, reverse=True)
    sizes += [h for h in sorted({h for b in ("hc1", "hc4") for h in study.get(b, {})}, reverse=True) if h not in sizes]
    heads = [c for c, _, _ in STRUCTURE]
    out = ["## Structure of the beds", "",
           "From summary.json's `structure` (docs/analysis.md): voidage of the bands within 0.5 and "
           "1 d_pv of the column wall and of the core beyond 1 d_pv, the envelope solid share (solid "
           "fraction over the solid share of the pellet's outer cylinder: how densely the outer shapes "
           "pack), the share of a bulk ring's hole that other pellets fill (mean, and the share of "
           "rings above 1 %), and the share of bulk pellets tilted 50-70° from vertical. All over the "
           "bulk zone, means over the replicates. The rigid-body beds are measured by the same "
           "analysis at the same voxel size (`vdbpack analyze --poses`): those poured with Blender "
           "(data/reference/blender/README.md), whose triangle-mesh contacts let pellets overlap a "
           "little, which packs them denser (HC1: 0.378 with hull contacts, 0.32-0.33 with mesh "
           "contacts at 0.2 mm), and the clean ones poured with Bullet itself "
           "(data/reference/bullet/README.md: every pellet a convex prism or a compound of convex "
           "ring sectors, so solid and ring beds share one contact model that does not overlap; "
           "a mean over its seeds).", ""]
    refs = {}
    for h in sizes:
        refs[h] = rigid_body_figures(work, h, vdbpack)
        rows = []
        for bed in beds:
            for mode, results in main[bed].items():
                rs = [r for r in results if r["res"] == h] or [r for r in study.get(bed, {}).get(h, []) if mode == "cgp"]
                if rs:
                    rows.append([bed.upper(), f"ours {mode} ({len(rs)})"] + structure_cells(structure_values([r["summary"] for r in rs])))
        blender, clean = refs[h]
        for run, (contact, summary) in blender.items():
            rows.append([run, f"rigid body, {contact}"] + structure_cells(structure_values([summary])))
        for bed, summaries in clean.items():
            rows.append([bed.upper(), f"rigid body, clean contacts ({len(summaries)})"] + structure_cells(structure_values(summaries)))
        out += [f"### At {h:g} mm", ""] + table(["bed", "source"] + heads, rows)
    # The targets: HC1 against the hull reference; the rings' envelope gain; leaning rings.
    lines = []
    for h in sizes:
        ours = [r["summary"] for r in main.get("hc1", {}).get("cgp", []) if r["res"] == h] or \
               [r["summary"] for r in study.get("hc1", {}).get(h, [])]
        if not ours:
            continue
        v = structure_values(ours)
        blender, clean = refs[h]
        for name, hull in (("the hull reference (Blender, HC1_n180_s1)", structure_values([blender["HC1_n180_s1"][1]])),
                           ("the clean rigid-body beds (Bullet, mean)", structure_values(clean["hc1"]))):
            dw, dc = v[0] - hull[0], v[2] - hull[2]
            lines.append(f"- HC1 cgp at {h:g} mm against {name}: wall layer (0.5 d_pv) {dw:+.3f} "
                         f"(target within 0.05: {yn(abs(dw) <= 0.05)}), core {dc:+.3f} (target within 0.03: "
                         f"{yn(abs(dc) <= 0.03)})")
    h = sizes[0]
    env = {b: {mode: structure_values([r["summary"] for r in rs if r["res"] == h])[3]
               for mode, rs in main[b].items()} for b in beds}
    for mode in MODES:
        if env.get("hc1", {}).get(mode) and any(env.get(b, {}).get(mode) for b in ("hc2", "hc3", "hc4")):
            gains = ", ".join(f"{b.upper()} {env[b][mode] / env['hc1'][mode]:.3f}" for b in ("hc2", "hc3", "hc4")
                              if env.get(b, {}).get(mode))
            lines.append(f"- envelope gain over HC1 (envelope solid share / HC1's), {mode} at {h:g} mm: {gains}"
                         + (f" (target HC4 at least 1.04: {yn(env['hc4'][mode] / env['hc1'][mode] >= 1.04)})"
                            if mode == "cgp" and env.get("hc4", {}).get(mode) else ""))
    blender, clean = refs[h]
    mesh = [structure_values([blender[r][1]])[3] for r in ("HC1mesh_n180_s1", "HC1mesh_n180_s2")]
    ring = structure_values([blender["HC4_n205_s1"][1]])[3]
    clean_env = {b: structure_values(summaries)[3] for b, summaries in clean.items()}
    lines.append(f"- envelope gain, clean rigid body at {h:g} mm (Bullet, seed means): "
                 + ", ".join(f"{b.upper()} {clean_env[b] / clean_env['hc1']:.3f}" for b in ("hc2", "hc3", "hc4")))
    lines.append(f"- envelope gain, rigid body with mesh rings at {h:g} mm: HC4_n205_s1 over the HC1 mesh runs {ring / statistics.fmean(mesh):.3f}, "
                 f"over the HC1 hull run {ring / structure_values([blender['HC1_n180_s1'][1]])[3]:.3f}; measured "
                 f"(Table 1, (1 - voidage) / solid share): HC4 over HC1 "
                 f"{(1 - REFERENCE['hc4']['measured_bulk_voidage']) / (1 - (6 / 12.7) ** 2) / (1 - REFERENCE['hc1']['measured_bulk_voidage']):.3f}")
    if "hc4" in main and "cgp" in main["hc4"]:
        lean = structure_values([r["summary"] for r in main["hc4"]["cgp"] if r["res"] == h])[6]
        if lean is not None:
            lines.append(f"- HC4 cgp bulk rings tilted 50-70°: {100 * lean:.1f} % (target under 15 %: {yn(lean < 0.15)}; "
                         f"the clean rigid body {100 * structure_values(clean['hc4'])[6]:.1f} %)")
    return out + lines + [""]


def study_offsets(main, study):
    """What the resolution study says of the shell-side beds' voxel size: for each study bed
    also packed in the main part at a size the study has, with a finer size beside it, the
    study's mean there minus its mean at its finest size."""
    lines = []
    for bed in [b for b in SHELL_BEDS if b in main and b in study]:
        sizes = sorted(study[bed])
        for h in sorted({r["res"] for results in main[bed].values() for r in results}):
            if h in study[bed] and sizes[0] < h:
                here, finest = bulk(study[bed][h])[0], bulk(study[bed][sizes[0]])[0]
                lines.append(f"- resolution: in the resolution study below, {bed.upper()} at {h:g} mm packs "
                             f"{here - finest:+.3f} against its value at {sizes[0]:g} mm "
                             f"({len(study[bed][h])} and {len(study[bed][sizes[0]])} seeds); read the "
                             f"bulk voidages above at {h:g} mm with that offset in mind, and expect a "
                             f"larger one for beds with fewer voxels per d_pv")
    return lines + [""] if lines else []


def shell_section(main, svg_dir, svgs, study):
    beds = [b for b in SHELL_BEDS if b in main]
    if not beds:
        return ["## Shell-side beds", "",
                "Not packed for this report: `tools/validate.py --beds shell` adds them "
                "(README.md, *Validation*).", ""]
    rows, plots = [], []
    for bed in beds:
        by_mode = main[bed]
        s = next(iter(by_mode.values()))[0]["summary"]
        dte, dps = s["dte_mm"], s["geometry"]["dps_mm"]
        for mode, results in by_mode.items():
            rows.append([bed.upper(), mode, f"{results[0]['res']:g}",
                         f"{s['geometry']['dpv_mm'] / results[0]['res']:.1f}", pm(*bulk(results)), len(results), fmt(dte, 1),
                         fmt(s["dte_over_dpv"], 2), fmt(None if dte is None else dte / dps, 2)])
        name = f"{bed}-radial.svg"
        svgs[name] = radial_plot(bed, by_mode, mean_profile(next(iter(by_mode.values())))[0][-1], None)
        plots += [f"### {bed.upper()}", "", geometry_line(by_mode), ""]
        plots += replicate_table(by_mode)
        plots += [f"![{bed.upper()} radial voidage]({svg_dir}/{name})", ""]
        plots += extrema_table(by_mode, targets=False)
    return (["## Shell-side beds", "",
             "No measured values are held for these beds (the paper describes their profiles "
             "only, data/reference/beds.md). Radial plots: distance from the outer wall over the "
             "whole radius; rings crossing a tube read high (tube voxels are never solid).", ""]
            + table(["bed", "mode", "voxel mm", "voxels per d_pv", "bulk voidage", "runs", "d_te mm", "d_te/d_pv",
                     "d_te/d_ps"], rows)
            + study_offsets(main, study) + plots)


def study_section(study, svg_dir, svgs):
    if not study:
        return []
    rows, advice, needed, unconverged = [], [], [], []
    for bed, by_size in study.items():
        sizes = sorted(by_size)
        means = {h: bulk(by_size[h]) for h in sizes}
        finest = means[sizes[0]][0]
        good = None
        for k, h in enumerate(sizes):
            if all(abs(means[t][0] - finest) <= 0.01 for t in sizes[:k + 1]):
                good = h
        dpv = by_size[sizes[0]][0]["summary"]["geometry"]["dpv_mm"]
        for h in reversed(sizes):
            results = by_size[h]
            rows.append([bed.upper(), f"{h:g}", f"{dpv / h:.1f}", pm(*means[h]), len(results),
                         f"{means[h][0] - finest:+.3f}",
                         fmt(statistics.median(r["run"]["wall_seconds"] for r in results), 1),
                         fmt(statistics.median(r["run"]["peak_memory_mb"] for r in results), 0)])
        if good == sizes[0] and len(sizes) > 1:
            advice.append(f"- {bed.upper()}: not converged within 0.01 at the sizes studied: the next "
                          f"coarser size, {sizes[1]:g} mm, differs from the finest, {sizes[0]:g} mm "
                          f"({dpv / good:.1f} voxels per d_pv), by {means[sizes[1]][0] - finest:+.3f}; "
                          f"a finer size would tell where it settles")
            unconverged.append(bed.upper())
        else:
            advice.append(f"- {bed.upper()}: {good:g} mm ({dpv / good:.1f} voxels per d_pv) is the "
                          f"coarsest size whose mean bulk voidage, and that of every finer size, is "
                          f"within 0.01 of the finest size's ({sizes[0]:g} mm)")
        needed.append(dpv / good)
    svgs["resolution.svg"] = study_plot(study)
    out = ["## Resolution study", "",
           "cgp mode; bulk voidage mean ± stdev over the replicates; wall time and peak memory are "
           "medians per run (one thread).", ""]
    out += table(["bed", "voxel mm", "voxels per d_pv", "bulk voidage", "runs", "vs finest",
                  "wall s", "peak MB"], rows)
    out += [f"![bulk voidage against resolution]({svg_dir}/resolution.svg)", ""] + advice
    if len(needed) > 1:
        out.append(f"- advice: use at least {max(needed):.1f} voxels per d_pv (the most any study "
                   f"bed needed" + (f"; {', '.join(unconverged)} had not converged even there"
                                    if unconverged else "") + ")")
    return out + [""]


def write_report(index, work, output, invocation, packed, started, vdbpack):
    excluded, svgs = [], {}
    main = load_section(index["main"], work, "mode", excluded)
    study = load_section(index["study"], work, "res", excluded)
    physics = load_section(index.get("physics", {}), work, "res", excluded)
    svg_dir = output.stem
    body = (summary_section(main, REFERENCE, work, vdbpack) + bed_sections(main, REFERENCE, svg_dir, svgs)
            + trend_section(main, REFERENCE) + physics_section(physics, work, vdbpack, svg_dir, svgs)
            + structure_section(main, study, work, vdbpack)
            + shell_section(main, svg_dir, svgs, study)
            + study_section(study, svg_dir, svgs))
    results = list({r["dir"]: r for sec in (main, study, physics) for d in sec.values()
                    for rs in d.values() for r in rs}.values())
    versions = sorted({f"vdbpack {r['run']['vdbpack_version']} (OpenVDB {r['run']['openvdb_version']})"
                       for r in results})
    sources, notes = {}, []
    for name, section in (("main", index["main"]), ("study", index["study"]), ("physics", index.get("physics", {}))):
        for bed, entry in section.items():
            per = entry.get("invocations") or {"": entry["invocation"]}
            for part, inv in per.items():
                took = (f", {inv['wall_seconds']} s wall, {inv['packs_run']} packs run"
                        if "wall_seconds" in inv else "")
                key = f"`{shown_command(inv['command'])}` ({inv['date']}, commit {inv['commit']}{took})"
                what = f"{float(part):g} mm" if part and name in ("study", "physics") else part
                sources.setdefault(key, []).append(f"{bed.upper()} {name}" + (f" {what}" if what else ""))
            notes += [f"- {bed.upper()} {name}, {n}" for n in entry["adaptations"]]
            if entry["config"]["sets"]:
                notes.append(f"- {bed.upper()} {name}: extra overrides " + " ".join(entry["config"]["sets"]))
    notes += [f"- {r['bed'].upper()} {r['mode']} seed {r['seed']} at {r['res']:g} mm stopped "
              f"{r['run']['stopped']} (analysed as it stands)"
              for r in results if r["run"]["stopped"] != "complete"]
    notes += [f"- left out, its folder now holds another command's run: {e}" for e in excluded]
    head = ["# Validation against Caulkin et al. (2009)", "",
            "Generated by `tools/validate.py`: do not edit, rerun the command to regenerate.", "",
            f"- command: `{shown_command(invocation['command'])}`",
            f"- commit {git_commit()}; {', '.join(versions) or 'no results'}",
            f"- date {invocation['date']}; wall time of the invocation "
            f"{time.monotonic() - started:.0f} s (packs run {packed[0]}, reused {packed[1]})",
            f"- machine: {platform.machine()}, nproc {os.cpu_count()}; one thread per pack",
            f"- the {len(results)} runs shown took {sum(r['run']['wall_seconds'] for r in results):.0f} s wall "
            f"and {sum(r['run']['cpu_seconds'] for r in results):.0f} s CPU in all (one after another)",
            f"- results: {shown_path(work / 'index.json')}; this report shows the runs of:"]
    head += [f"  - {k}: {', '.join(v)}" for k, v in sources.items()]
    if notes:
        body += ["## Notes", ""] + notes + [""]
    for name, text in svgs.items():
        write_atomic(output.parent / svg_dir / name, text)
    write_atomic(output, "\n".join(head + [""] + body))


def update_index(index, name, runs, config, invocation, adaptations):
    """Replace, per bed and mode (per bed and voxel size in the study), the runs of the
    section by this invocation's. The other modes' runs of a bed stay when they were made
    with the same --set values, so `--modes cgp` does not drop the walk runs."""
    section = index[name]
    key = "mode" if name == "main" else "res"
    new = [b for b in GROUPS["all"] if any(r["bed"] == b for r in runs)]
    for bed in [b for b in section if b not in new and section[b]["config"].get("sets") != config["sets"]]:
        print(f"validate: {bed} dropped from the {name} part of the report (other options)", file=sys.stderr)
        del section[bed]
    for bed in new:
        mine = [{k: r[k] for k in ("bed", "mode", "seed", "res", "dir", "command")} for r in runs if r["bed"] == bed]
        old = section.get(bed)
        kept, kept_inv, kept_notes = [], {}, []
        if old and old["config"].get("sets") == config["sets"]:
            done = {r[key] for r in mine}
            kept = [r for r in old["runs"] if r[key] not in done]
            inv = old.get("invocations") or {str(r[key]): old["invocation"] for r in old["runs"]}
            kept_inv = {k: v for k, v in inv.items() if k in {str(r[key]) for r in kept}}
            sizes = {f"{r['res']:g} mm: " for r in kept}
            kept_notes = [n for n in old.get("adaptations", []) if any(n.startswith(z) for z in sizes)]
        elif old:
            print(f"validate: {bed}: earlier {name} runs dropped (other options)", file=sys.stderr)
        notes = [f"{h:g} mm: {n}" for (b, h), ns in adaptations.items() if b == bed for n in ns]
        section[bed] = {
            "config": config, "invocation": invocation, "runs": kept + mine,
            "invocations": {**kept_inv, **{str(r[key]): invocation for r in mine}},
            "adaptations": list(dict.fromkeys(kept_notes + notes))}
    index[name] = {b: section[b] for b in GROUPS["all"] if b in section}


REFERENCE = table1()


def main():
    started = time.monotonic()
    args = parse_args()
    try:
        args.vdbpack = check_binary(args.vdbpack)
    except VdbpackError as e:
        die(e)
    work, output = Path(args.work).absolute(), Path(args.output).absolute()
    index_path = work / "index.json"
    index = json.loads(index_path.read_text()) if index_path.is_file() else {"main": {}, "study": {}}
    index.setdefault("physics", {})
    invocation = {"command": shlex.join(sys.argv), "commit": git_commit(),
                  "date": datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")}
    main_runs, study_runs, physics_runs, main_notes, study_notes, physics_notes = [], [], [], {}, {}, {}
    if args.run_main:
        main_runs = plan_runs(args.beds, args.modes, [args.resolution], args, work, main_notes)
    if args.resolution_study:
        study_runs = plan_runs(args.study_beds, ["cgp"], args.study_sizes, args, work, study_notes)
    if args.physics:
        for bed, (h, _) in PHYSICS.items():
            sizes = [h] + ([h / 2] if bed in args.physics_fine else [])
            physics_runs += plan_runs([bed], ["cgp"], sizes, args, work, physics_notes)
    packed = execute(list({r["dir"]: r for r in main_runs + study_runs + physics_runs}.values()), work, args)
    invocation.update(wall_seconds=round(time.monotonic() - started), packs_run=packed[0],
                      packs_reused=packed[1])
    if main_runs:
        update_index(index, "main", main_runs, {"sets": args.set},
                     invocation, main_notes)
    if study_runs:
        update_index(index, "study", study_runs, {"sets": args.set}, invocation, study_notes)
    if physics_runs:
        update_index(index, "physics", physics_runs, {"sets": args.set}, invocation, physics_notes)
    write_atomic(index_path, json.dumps(index, indent=1) + "\n")
    write_report(index, work, output, invocation, packed, started, args.vdbpack)
    print(f"validate: wrote {output}", file=sys.stderr)


if __name__ == "__main__":
    main()
