#!/usr/bin/env python3
"""Measure the Bullet reference beds (data/reference/bullet/*/poses.csv) with vdbpack's own
analysis and print the table of data/reference/bullet/README.md.

    tools/reference/bullet-pour/measure.py [--vdbpack build/bin/vdbpack] [--voxel-size 0.2] [--work DIR]

Each run's bed file follows from its meta.json (a sphere: spheres-ddN for a column of N
sphere diameters; a cylinder with tubes: ta1; else the hole: 0 -> hc1, 2 -> hc2, 4 -> hc3,
6 -> hc4); every figure is `vdbpack analyze --poses RUN/poses.csv --bed data/beds/BED.toml
--voxel-size H`, the bed's [analysis] defaults (bulk and bands in the bed's d_pv). The
last two columns repeat the envelope share and the rings' envelope gain with HC1's d_pv
(14.54 mm) for every bed (`--dpv 14.5379`), so that ring and solid beds are cut alike.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[3]
BEDS = {0.0: "hc1", 2.0: "hc2", 4.0: "hc3", 6.0: "hc4"}
HC1_DPV = "14.5379"


def bed_of(run, meta):
    """The bed file (data/beds/NAME.toml) of a run, from its meta.json."""
    pellet = meta["pellet"]
    if pellet.get("shape") == "sphere":
        ratio = meta["column_inner_diameter_mm"] / pellet["diameter_mm"]
        name = f"spheres-dd{ratio:g}"
    elif meta.get("tubes"):
        name = "ta1"
    else:
        hole = float(pellet["hole_mm"])
        if hole not in BEDS:
            sys.exit(f"measure.py: {run}/meta.json: hole_mm {hole} is none of {sorted(BEDS)}")
        name = BEDS[hole]
    if not (REPO / "data" / "beds" / f"{name}.toml").is_file():
        sys.exit(f"measure.py: {run}/meta.json: no bed file data/beds/{name}.toml for this run")
    return name


def analyse(vdbpack, poses, bed, h, folder, extra=()):
    cmd = [vdbpack, "analyze", "--poses", str(poses), "--bed", str(REPO / "data" / "beds" / f"{bed}.toml"),
           "--voxel-size", f"{h:g}", "-o", str(folder), "--no-report", "-q", *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"measure.py: {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr.strip()}")
    return json.loads((folder / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vdbpack", default=str(REPO / "build" / "bin" / "vdbpack"))
    ap.add_argument("--voxel-size", type=float, default=0.2)
    ap.add_argument("--work", help="folder for the analyses (default: a temporary one)")
    ap.add_argument("--data", default=str(REPO / "data" / "reference" / "bullet"))
    a = ap.parse_args()
    runs = sorted(p.parent for p in pathlib.Path(a.data).glob("*/poses.csv"))
    if not runs:
        sys.exit(f"measure.py: no */poses.csv under {a.data}")
    work = pathlib.Path(a.work) if a.work else pathlib.Path(tempfile.mkdtemp(prefix="bullet-measure-"))
    rows, hc1 = [], {}
    for run in runs:
        meta = json.loads((run / "meta.json").read_text())
        bed = bed_of(run, meta)
        s = analyse(a.vdbpack, run / "poses.csv", bed, a.voxel_size, work / run.name)
        ring_family = bed.startswith("hc")  # the envelope gain compares ring beds with HC1's cylinders
        like = (analyse(a.vdbpack, run / "poses.csv", bed, a.voxel_size, work / (run.name + "-dpv"), ["--dpv", HC1_DPV])
                if ring_family else None)
        st, pt = s["structure"], s["pose_table"]
        hole = float(meta["pellet"]["hole_mm"])
        taps = meta.get("taps", {}).get("count", 0)
        setting = f"friction {meta['friction']:g}" + (f", {taps} taps of {meta['taps']['amplitude_mm']:g} mm" if taps else "")
        env_like = like["structure"]["envelope_solid_share"] if like else None
        if bed == "hc1":
            hc1.setdefault(setting, []).append(env_like)
        hf = st["hole_fill"]["bulk"] if st["hole_fill"].get("available") and hole > 0 else None
        rows.append(dict(run=run.name, bed=bed, setting=setting, n=meta["n"], H=s["packing_height_mm"], bulk=s["bulk_voidage"],
                         w05=st["wall_0_5_dpv_voidage"], w1=st["wall_1_dpv_voidage"], core=st["core_voidage"],
                         env=st["envelope_solid_share"], env_like=env_like,
                         hole=None if hf is None else hf["mean"], hole1=None if hf is None else hf["above_1pct"],
                         tilt=None if bed.startswith("spheres") else st["tilt"]["share_50_70"],
                         cn=s["contacts"]["coordination_number_interior"],
                         shared=pt["shared_percent"], wall=pt["container_percent"]))
    pct = lambda v: "-" if v is None else f"{100 * v:.2f} %"
    tool = pathlib.Path(a.vdbpack).resolve()
    shown = tool.relative_to(REPO) if REPO in tool.parents else tool
    version = subprocess.run([a.vdbpack, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"Measured at {a.voxel_size:g} mm with `{shown}` ({version}), `tools/reference/bullet-pour/measure.py`.\n")
    print("| run | bed | setting | pellets | H mm | bulk | wall 0.5 d_pv | wall 1 d_pv | core | core coordination "
          "| envelope share | hole fill | holes > 1 % | tilt 50-70° | shared | in wall | envelope share, HC1's d_pv "
          "| gain over HC1, HC1's d_pv |")
    print("|" + "---|" * 18)
    for r in rows:
        ref = hc1.get(r["setting"])
        gain = f"{r['env_like'] / (sum(ref) / len(ref)):.3f}" if ref and r["env_like"] and r["bed"] != "hc1" else "-"
        like = "-" if r["env_like"] is None else f"{r['env_like']:.3f}"
        tilt = "-" if r["tilt"] is None else f"{100 * r['tilt']:.0f} %"
        print(f"| {r['run']} | {r['bed']} | {r['setting']} | {r['n']} | {r['H']:.1f} | {r['bulk']:.3f} | {r['w05']:.3f} | "
              f"{r['w1']:.3f} | {r['core']:.3f} | {r['cn']:.2f} | {r['env']:.3f} | {pct(r['hole'])} | {pct(r['hole1'])} | "
              f"{tilt} | {r['shared']:.3f} % | {r['wall']:.3f} % | {like} | {gain} |")


if __name__ == "__main__":
    main()
