#!/usr/bin/python3
"""Plan and report of one packed-bed CFD case (tools/cfd/run-case.sh).

    case.py plan   --work DIR --stl FLUID.stl --diameter D --z0 Z0 --z1 Z1 --dp DP
                   --eps EPS [--shape sphere|cylinder] [--re 5] [--fluid water|air]
                   [--cells-per-dp 24] [--level 2] [--planes ZA ZB]
        checks the STL against the column, sizes the mesh, finds a point in the
        fluid, places the two measurement planes, computes the superficial
        velocity; writes DIR/plan.json and prints shell assignments (metres, SI).

    case.py report --work DIR
        reads the plan, the OpenFOAM logs and function-object output of the case,
        prints the figures and writes DIR/results.json and DIR/results.md.

Lengths given on the command line are millimetres (the STL's unit); everything
written for OpenFOAM is SI (the STL is scaled by 0.001).
"""

import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np

sys.dont_write_bytecode = True   # no __pycache__ in tools/cfd
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ergun  # noqa: E402
import fluidstl  # noqa: E402

MM = 1e-3
PARTS = ("inlet", "outlet", "wall", "pellets")


def fail(msg):
    sys.stderr.write(f"error: {msg}\n")
    sys.exit(2)


def cmd_plan(a):
    solids = fluidstl.read_stl(a.stl)
    missing = [p for p in PARTS if p not in solids and not (p == "pellets" and a.planes)]
    if missing:
        fail(f"{a.stl}: no solid named {', '.join(missing)} (found: {', '.join(solids) or 'none'}); "
             "the fluid STL must have the solids inlet, outlet, wall and pellets "
             "(pellets may be missing only with --planes: an empty tube)")
    extra = [s for s in solids if s not in PARTS]
    allt = np.concatenate([solids[p] for p in solids])
    pts = allt.reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    R = a.diameter / 2.0
    # a voxel-meshed export (vdbpack export: OpenVDB volumeToMesh) puts the wall within
    # an export voxel of r = D/2 and bevels the rims of the inlet and outlet by a
    # fraction of a voxel: allow 5 % of d_p on the bounds, and ask that most of the
    # inlet and outlet lie on their planes
    tol = max(1e-3 * a.diameter, 0.05 * a.dp)
    if abs(lo[2] - a.z0) > tol or abs(hi[2] - a.z1) > tol:
        fail(f"{a.stl} spans z {lo[2]:.4g}..{hi[2]:.4g} mm, but --z0/--z1 say {a.z0:g}..{a.z1:g} mm")
    rmax = float(np.max(np.hypot(pts[:, 0], pts[:, 1])))
    if abs(rmax - R) > tol:
        fail(f"{a.stl} reaches r = {rmax:.4g} mm from the axis, but --diameter says D/2 = {R:g} mm")
    ptol = max(1e-4 * a.diameter, 1e-3)
    for part, zp in (("inlet", a.z0), ("outlet", a.z1)):
        z = solids[part][:, :, 2]
        on = float(np.mean(np.abs(z - zp) <= ptol))
        if on < 0.9 or np.max(np.abs(z - zp)) > tol:
            fail(f"the {part} must be the plane z = {zp:g} mm: {100 * on:.1f} % of its vertices are on it, "
                 f"the farthest is {np.max(np.abs(z - zp)):.3g} mm off")
    size = float(np.max(hi - lo))
    open_edges, nonmanifold, degenerate = fluidstl.closedness(allt, 1e-6 * size)
    vol = fluidstl.signed_volume(allt)
    if "pellets" in solids:
        pz = solids["pellets"][:, :, 2]
        pz0, pz1 = float(pz.min()), float(pz.max())
    else:
        pz0, pz1 = a.z0, a.z1

    dp = a.dp
    h = dp / a.cells_per_dp                    # finest cell, mm
    d0 = h * 2 ** a.level                      # background cell, mm
    margin = 2.37 * d0                         # box margin, not a multiple of the cell
    half = R + margin
    nxy = int(math.ceil(2 * half / d0))
    half = nxy * d0 / 2.0
    zmin = a.z0 - margin
    nz = int(math.ceil((a.z1 + margin - zmin) / d0))
    zmax = zmin + nz * d0

    # measurement planes: one pellet diameter inside the pellets' extent (the ends of
    # a bed are looser), unless given; nudged off the background mesh faces
    if a.planes:
        za, zb = a.planes
    else:
        za, zb = pz0 + dp, pz1 - dp
        if zb - za < dp:
            mid, half_len = 0.5 * (pz0 + pz1), max(0.25 * (pz1 - pz0), 0.5 * dp)
            za, zb = mid - half_len, mid + half_len
    def nudge(z):
        k = (z - zmin) / h
        frac = k - math.floor(k)
        return z + (0.37 - frac) * h if abs(frac) < 0.1 or abs(frac - 1) < 0.1 or abs(frac - 0.5) < 0.1 else z
    za, zb = nudge(za), nudge(zb)
    if not (a.z0 < za < zb < a.z1):
        fail(f"measurement planes {za:g}, {zb:g} mm are not inside z0..z1")

    s = 1.0 if vol > 0 else -1.0
    v_slab = s * (fluidstl.volume_below(allt, zb) - fluidstl.volume_below(allt, za))
    eps_slab = v_slab / (math.pi * R * R * (zb - za))
    v_bed = s * (fluidstl.volume_below(allt, pz1) - fluidstl.volume_below(allt, pz0))
    eps_bed_extent = v_bed / (math.pi * R * R * (pz1 - pz0))

    inside, w = fluidstl.find_inside_point(allt, R, a.z0, a.z1, 2.0 * h,
                                           prefer=((a.z0, pz0), (pz1, a.z1)))
    if inside is None:
        fail("found no point inside the fluid, 2 cells away from every surface")

    f = ergun.FLUIDS[a.fluid]
    U = ergun.superficial_velocity(a.re, dp * MM, f["rho"], f["mu"])
    Q = U * math.pi * (R * MM) ** 2
    plan = {
        "stl": os.path.abspath(a.stl), "solids": {k: int(len(v)) for k, v in solids.items()},
        "extra_solids": extra, "triangles": int(len(allt)),
        "closed": open_edges == 0, "open_or_nonmanifold_edges": open_edges,
        "degenerate_triangles": degenerate,
        "fluid_volume_stl_mm3": abs(vol),
        "D_mm": a.diameter, "z0_mm": a.z0, "z1_mm": a.z1, "pellets_z_mm": [pz0, pz1],
        "has_pellets": "pellets" in solids,
        "shape": a.shape, "d_p_mm": dp, "eps_given": a.eps, "eps_source": a.eps_source,
        "Re_p": a.re, "fluid": a.fluid, "rho": f["rho"], "mu": f["mu"], "nu": f["mu"] / f["rho"],
        "U": U, "Q": Q,
        "cells_per_dp": a.cells_per_dp, "level": a.level, "cell_fine_mm": h, "cell_background_mm": d0,
        "block": {"x": [-half, half], "z": [zmin, zmax], "n": [nxy, nxy, nz]},
        "inside_point_mm": inside,
        "planes_mm": [za, zb], "L_planes_mm": zb - za,
        "eps_slab_stl": eps_slab, "eps_bed_extent_stl": eps_bed_extent,
        "max_iter": a.max_iter,
    }
    os.makedirs(a.work, exist_ok=True)
    with open(os.path.join(a.work, "plan.json"), "w") as fh:
        json.dump(plan, fh, indent=2)

    def sh(name, val):
        print(f"{name}={val}")
    sh("P_D0", f"{d0 * MM:.9g}")
    sh("P_XMIN", f"{-half * MM:.9g}")
    sh("P_XMAX", f"{half * MM:.9g}")
    sh("P_ZMIN", f"{zmin * MM:.9g}")
    sh("P_ZMAX", f"{zmax * MM:.9g}")
    sh("P_NXY", nxy)
    sh("P_NZ", nz)
    sh("P_INSIDE", "'(" + " ".join(f"{c * MM:.9g}" for c in inside) + ")'")
    sh("P_ZA", f"{za * MM:.9g}")
    sh("P_ZB", f"{zb * MM:.9g}")
    sh("P_U", f"{U:.9g}")
    sh("P_Q", f"{Q:.9g}")
    sh("P_NU", f"{f['mu'] / f['rho']:.9g}")
    sh("P_CLOSED", "yes" if open_edges == 0 else "no")
    sh("P_OPEN_EDGES", open_edges)
    sh("P_DEGENERATE", degenerate)
    sh("P_EXTRA", "'" + " ".join(extra) + "'")
    sh("P_HAS_PELLETS", "yes" if "pellets" in solids else "no")


def last_time_dir(base):
    """postProcessing/<name>/<time>: the latest start time (restarts add one)."""
    ds = [d for d in glob.glob(os.path.join(base, "*")) if os.path.isdir(d)]
    if not ds:
        return None
    return max(ds, key=lambda d: float(os.path.basename(d)))


def read_fo(case, name):
    """Columns of postProcessing/<name>/<t>/*.dat as (iterations, values (n, k))."""
    d = last_time_dir(os.path.join(case, "postProcessing", name))
    if d is None:
        return None, None
    files = sorted(glob.glob(os.path.join(d, "*.dat")))
    if not files:
        return None, None
    rows = []
    for line in open(files[0]):
        if line.startswith("#") or not line.strip():
            continue
        rows.append([float(x) for x in line.replace("(", " ").replace(")", " ").split()])
    if not rows:
        return None, None
    arr = np.array(rows)
    return arr[:, 0], arr[:, 1:]


def grep(path, pattern, group=1, last=True):
    if not os.path.exists(path):
        return None
    found = None
    for line in open(path, errors="replace"):
        m = re.search(pattern, line)
        if m:
            found = m.group(group)
            if not last:
                break
    return found


def cmd_report(a):
    work = a.work
    case = os.path.join(work, "case")
    plan = json.load(open(os.path.join(work, "plan.json")))
    rho, mu, U = plan["rho"], plan["mu"], plan["U"]
    D = plan["D_mm"] * MM
    dp = plan["d_p_mm"] * MM
    za, zb = (z * MM for z in plan["planes_mm"])
    L = zb - za

    times = {}
    tpath = os.path.join(work, "timings.tsv")
    if os.path.exists(tpath):
        for line in open(tpath):
            k, v = line.split()
            times[k] = float(v)

    cells = grep(os.path.join(case, "log.checkMesh"), r"^\s*cells:\s+(\d+)")
    cells = int(cells) if cells else None
    mesh_ok = grep(os.path.join(case, "log.checkMesh"), r"(Mesh OK\.|Failed \d+ mesh checks)", group=1)
    max_nonortho = grep(os.path.join(case, "log.checkMesh"), r"Mesh non-orthogonality Max:\s*([0-9.eE+-]+)")
    slog = os.path.join(case, "log.simpleFoam")
    converged = grep(slog, r"SIMPLE solution converged in\s+(\d+)")
    last_iter = grep(slog, r"^Time = (\d+)")
    res_p = grep(slog, r"Solving for p, Initial residual = ([0-9.eE+-]+)")
    res_uz = grep(slog, r"Solving for Uz, Initial residual = ([0-9.eE+-]+)")
    cont = grep(slog, r"time step continuity errors : sum local = ([0-9.eE+-]+)")

    it, pa = read_fo(case, "pPlaneA")
    _, pb = read_fo(case, "pPlaneB")
    _, pin = read_fo(case, "pInlet")
    _, pout = read_fo(case, "pOutlet")
    _, qin = read_fo(case, "qInlet")
    _, qout = read_fo(case, "qOutlet")
    _, qa = read_fo(case, "qPlaneA")
    _, qb = read_fo(case, "qPlaneB")
    if it is None or pb is None:
        fail(f"no function-object output in {case}/postProcessing (did simpleFoam run?)")
    n = min(len(pa), len(pb))
    dpdl_hist = rho * (pa[:n, 0] - pb[:n, 0]) / L
    dpdl = float(dpdl_hist[-1])
    window = max(50, n // 10)
    if n > window:
        change = float(abs(dpdl_hist[-1] - dpdl_hist[-1 - window]) / abs(dpdl))
    else:
        change = None

    # patch to patch, less the empty entry and exit tube (Hagen-Poiseuille, 32 mu U / D^2)
    pz0, pz1 = (z * MM for z in plan["pellets_z_mm"])
    l_empty = max(0.0, pz0 - plan["z0_mm"] * MM) + max(0.0, plan["z1_mm"] * MM - pz1)
    dp_patch = rho * float(pin[-1, 0] - pout[-1, 0]) if pin is not None and pout is not None else None
    dp_empty = 32.0 * mu * U / D ** 2 * l_empty
    dpdl_patch = (dp_patch - dp_empty) / (pz1 - pz0) if dp_patch is not None else None

    # voidage of the slab between the planes in the mesh (cell centres between the planes)
    ms = None
    mpath = os.path.join(work, "meshslab.json")
    if os.path.exists(mpath):
        ms = json.load(open(mpath))
    eps_mesh = ms["slab_volume"] / (math.pi * (D / 2) ** 2 * L) if ms else None

    shape = {"sphere": "sphere", "cylinder": "cylinder"}.get(plan["shape"], "all")
    corr = {}
    for key, eps in (("slab_stl", plan["eps_slab_stl"]), ("given", plan["eps_given"])):
        if eps is None or not 0 < eps < 0.99:
            continue
        e = ergun.ergun(U, dp, eps, rho, mu)
        es = ergun.eisfeld(U, dp, eps, rho, mu, D, shape)
        corr[key] = {"eps": eps, "dpdL_ergun": e, "dpdL_eisfeld": es,
                     "cfd_over_ergun": dpdl / e, "cfd_over_eisfeld": dpdl / es}
    prim = corr.get("slab_stl") or corr.get("given") or {"cfd_over_eisfeld": None, "cfd_over_ergun": None}
    dpdl_hp = 32.0 * mu * U / D ** 2   # empty tube, fully developed laminar (Hagen-Poiseuille)
    res = {
        "case": work, "stl": plan["stl"], "fluid": plan["fluid"], "rho": rho, "mu": mu,
        "D_mm": plan["D_mm"], "d_p_mm": plan["d_p_mm"], "D_over_dp": plan["D_mm"] / plan["d_p_mm"],
        "shape": plan["shape"], "Re_p": rho * U * dp / mu, "U": U, "Q": plan["Q"],
        "cells": cells, "checkMesh": mesh_ok, "max_non_orthogonality": float(max_nonortho) if max_nonortho else None,
        "cell_fine_mm": plan["cell_fine_mm"], "cell_background_mm": plan["cell_background_mm"],
        "cells_per_dp": plan["cells_per_dp"],
        "iterations": int(last_iter) if last_iter else None,
        "converged_residual_control": converged is not None,
        "final_initial_residual_p": float(res_p) if res_p else None,
        "final_initial_residual_Uz": float(res_uz) if res_uz else None,
        "continuity_sum_local": float(cont) if cont else None,
        "dpdL_relative_change_last_window": change, "dpdL_window_iterations": window,
        "planes_mm": plan["planes_mm"], "L_mm": L / MM,
        "pellets_z_mm": plan["pellets_z_mm"],
        "dpdL_cfd": dpdl,
        "dpdL_cfd_patches": dpdl_patch, "dpdL_poiseuille_empty_tube": dpdl_hp, "dp_empty_sections_Pa": dp_empty,
        "flow_rate": {"set": plan["Q"],
                      "inlet": -float(qin[-1, 0]) if qin is not None else None,
                      "outlet": float(qout[-1, 0]) if qout is not None else None,
                      "plane_a": float(qa[-1, 2]) if qa is not None and qa.shape[1] >= 3 else (float(qa[-1, 0]) if qa is not None else None),
                      "plane_b": float(qb[-1, 2]) if qb is not None and qb.shape[1] >= 3 else (float(qb[-1, 0]) if qb is not None else None)},
        "eps_given": plan["eps_given"], "eps_given_source": plan["eps_source"],
        "eps_slab_stl": plan["eps_slab_stl"], "eps_slab_mesh": eps_mesh,
        "eps_bed_extent_stl": plan["eps_bed_extent_stl"],
        "fluid_volume_stl_m3": plan["fluid_volume_stl_mm3"] * MM ** 3,
        "fluid_volume_mesh_m3": ms["mesh_volume"] if ms else None,
        "correlations": corr,
        "ratio_cfd_over_eisfeld": prim["cfd_over_eisfeld"],
        "ratio_cfd_over_ergun": prim["cfd_over_ergun"],
        "within_20pct_of_eisfeld": (abs(prim["cfd_over_eisfeld"] - 1) <= 0.20) if prim["cfd_over_eisfeld"] else None,
        "times_s": times,
    }
    with open(os.path.join(work, "results.json"), "w") as fh:
        json.dump(res, fh, indent=2)

    def f(x, fmt="{:.4g}"):
        return "n/a" if x is None else fmt.format(x)

    lines = []
    lines.append(f"# CFD case {os.path.basename(os.path.normpath(work))}\n")
    lines.append(f"- geometry: `{plan['stl']}`; D = {plan['D_mm']:g} mm, d_p = {plan['d_p_mm']:.4g} mm ({plan['shape']}), "
                 f"D/d_p = {res['D_over_dp']:.3g}, z {plan['z0_mm']:g}..{plan['z1_mm']:g} mm, pellets z "
                 f"{plan['pellets_z_mm'][0]:.4g}..{plan['pellets_z_mm'][1]:.4g} mm")
    lines.append(f"- fluid {plan['fluid']} (rho {rho:g} kg/m3, mu {mu:g} Pa s), Re_p = {res['Re_p']:.4g}, "
                 f"superficial velocity U = {U:.5g} m/s, Q = {plan['Q']:.5g} m3/s")
    lines.append(f"- mesh: {f(cells, '{:d}')} cells, finest cell {plan['cell_fine_mm']:.4g} mm "
                 f"({plan['cells_per_dp']:g} per d_p), background {plan['cell_background_mm']:.4g} mm; checkMesh: {mesh_ok}; "
                 f"max non-orthogonality {f(res['max_non_orthogonality'])}")
    lines.append(f"- simpleFoam: {f(res['iterations'], '{:d}')} iterations, "
                 f"{'converged (residual control)' if converged else 'NOT converged by residual control'}; final initial residuals "
                 f"p {f(res['final_initial_residual_p'])}, Uz {f(res['final_initial_residual_Uz'])}; "
                 f"dp/L changed {f(change * 100 if change is not None else None, '{:.3g}')} % over the last {window} iterations")
    fr = res["flow_rate"]
    lines.append(f"- flow rate (m3/s): set {f(fr['set'])}, inlet {f(fr['inlet'])}, plane A {f(fr['plane_a'])}, "
                 f"plane B {f(fr['plane_b'])}, outlet {f(fr['outlet'])}")
    lines.append(f"- measurement planes z = {plan['planes_mm'][0]:.4g} and {plan['planes_mm'][1]:.4g} mm "
                 f"(L = {L / MM:.4g} mm); voidage between them: {plan['eps_slab_stl']:.4f} (fluid STL), "
                 f"{f(eps_mesh, '{:.4f}')} (mesh); given bed voidage {f(plan['eps_given'], '{:.4f}')} "
                 f"({plan['eps_source'] or 'given'})")
    lines.append(f"- fluid volume: STL {res['fluid_volume_stl_m3']:.5g} m3, mesh {f(res['fluid_volume_mesh_m3'], '{:.5g}')} m3\n")
    lines.append("| stage | wall time (s) |")
    lines.append("|---|---|")
    for k, v in times.items():
        lines.append(f"| {k} | {v:.1f} |")
    lines.append("")
    lines.append("| dp/L (Pa/m) | value | CFD / it |")
    lines.append("|---|---|---|")
    lines.append(f"| CFD, planes (area-average p) | {dpdl:.5g} | |")
    lines.append(f"| CFD, inlet-outlet patches less empty sections, over the pellets' extent | {f(dpdl_patch, '{:.5g}')} | |")
    for key, lab in (("slab_stl", "voidage of the slab"), ("given", "given bed voidage")):
        if key in corr:
            c = corr[key]
            lines.append(f"| Ergun (150, 1.75), {lab} {c['eps']:.4f} | {c['dpdL_ergun']:.5g} | {c['cfd_over_ergun']:.3f} |")
            lines.append(f"| Eisfeld-Schnitzlein ({shape} constants), {lab} {c['eps']:.4f} | {c['dpdL_eisfeld']:.5g} | {c['cfd_over_eisfeld']:.3f} |")
    lines.append(f"| empty tube, Hagen-Poiseuille 32 mu U / D^2 | {dpdl_hp:.5g} | {dpdl / dpdl_hp:.3f} |")
    lines.append("")
    if not plan.get("has_pellets", True):
        lines.append(f"No pellets (an empty tube): CFD / Hagen-Poiseuille = {dpdl / dpdl_hp:.4f}")
    else:
        verdict = "MET" if res["within_20pct_of_eisfeld"] else "NOT MET"
        if not 0.3 <= plan["eps_slab_stl"] <= 0.65:
            verdict += (f" -- but the slab voidage {plan['eps_slab_stl']:.3f} is outside the range of packed beds the "
                        "correlations were fitted to (about 0.35-0.6): this is no test of the correlations")
        lines.append(f"Target (CFD within 20 % of Eisfeld-Schnitzlein at the slab voidage): {verdict} "
                     f"(CFD / E-S = {prim['cfd_over_eisfeld']:.3f})")
    md = "\n".join(lines) + "\n"
    with open(os.path.join(work, "results.md"), "w") as fh:
        fh.write(md)
    sys.stdout.write(md)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("plan")
    p.add_argument("--work", required=True)
    p.add_argument("--stl", required=True)
    p.add_argument("--diameter", type=float, required=True)
    p.add_argument("--z0", type=float, required=True)
    p.add_argument("--z1", type=float, required=True)
    p.add_argument("--dp", type=float, required=True)
    p.add_argument("--eps", type=float)
    p.add_argument("--eps-source", default="")
    p.add_argument("--shape", choices=("sphere", "cylinder", "other"), default="sphere")
    p.add_argument("--re", type=float, default=5.0)
    p.add_argument("--fluid", choices=sorted(ergun.FLUIDS), default="water")
    p.add_argument("--cells-per-dp", type=float, default=24.0)
    p.add_argument("--level", type=int, default=2)
    p.add_argument("--planes", type=float, nargs=2)
    p.add_argument("--max-iter", type=int, default=3000)
    p.set_defaults(func=cmd_plan)
    p = sub.add_parser("report")
    p.add_argument("--work", required=True)
    p.set_defaults(func=cmd_report)
    a = ap.parse_args()
    a.func(a)


if __name__ == "__main__":
    main()
