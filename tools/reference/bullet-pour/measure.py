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
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from vdbpack_tools.paths import BINARY, shown_path  # noqa: E402
from vdbpack_tools.reference import REFERENCE, DataError, bed_of_run, runs_with_poses  # noqa: E402
from vdbpack_tools.run import VdbpackError, analyze_poses, version  # noqa: E402

HC1_DPV = "14.5379"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vdbpack", default=str(BINARY))
    ap.add_argument("--voxel-size", type=float, default=0.2)
    ap.add_argument("--work", help="folder for the analyses (default: a temporary one)")
    ap.add_argument("--data", default=str(REFERENCE / "bullet"))
    a = ap.parse_args()
    try:
        print(table(a))
    except (VdbpackError, DataError) as e:
        sys.exit(f"measure.py: {e}")


def table(a):
    """The Markdown table of every run under a.data, measured by a.vdbpack at a.voxel_size."""
    runs = runs_with_poses(a.data)
    if not runs:
        raise DataError(f"no */poses.csv under {a.data}")
    work = pathlib.Path(a.work) if a.work else pathlib.Path(tempfile.mkdtemp(prefix="bullet-measure-"))
    rows, hc1 = [], {}
    for run in runs:
        bed, meta = bed_of_run(run)
        s = analyze_poses(a.vdbpack, run / "poses.csv", bed, a.voxel_size, work / run.name)["summary"]
        ring_family = bed.startswith("hc")  # the envelope gain compares ring beds with HC1's cylinders
        like = (analyze_poses(a.vdbpack, run / "poses.csv", bed, a.voxel_size, work / (run.name + "-dpv"),
                              ["--dpv", HC1_DPV])["summary"] if ring_family else None)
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
    out = [f"Measured at {a.voxel_size:g} mm with `{shown_path(a.vdbpack)}` ({version(a.vdbpack)}), "
           "`tools/reference/bullet-pour/measure.py`.", ""]
    out.append("| run | bed | setting | pellets | H mm | bulk | wall 0.5 d_pv | wall 1 d_pv | core | core coordination "
               "| envelope share | hole fill | holes > 1 % | tilt 50-70° | shared | in wall | envelope share, HC1's d_pv "
               "| gain over HC1, HC1's d_pv |")
    out.append("|" + "---|" * 18)
    for r in rows:
        ref = hc1.get(r["setting"])
        gain = f"{r['env_like'] / (sum(ref) / len(ref)):.3f}" if ref and r["env_like"] and r["bed"] != "hc1" else "-"
        like = "-" if r["env_like"] is None else f"{r['env_like']:.3f}"
        tilt = "-" if r["tilt"] is None else f"{100 * r['tilt']:.0f} %"
        out.append(f"| {r['run']} | {r['bed']} | {r['setting']} | {r['n']} | {r['H']:.1f} | {r['bulk']:.3f} | "
                   f"{r['w05']:.3f} | {r['w1']:.3f} | {r['core']:.3f} | {r['cn']:.2f} | {r['env']:.3f} | "
                   f"{pct(r['hole'])} | {pct(r['hole1'])} | {tilt} | {r['shared']:.3f} % | {r['wall']:.3f} % | "
                   f"{like} | {gain} |")
    return "\n".join(out)


if __name__ == "__main__":
    main()
