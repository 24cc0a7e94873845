#!/usr/bin/python3
"""Pressure-drop correlations for packed beds, for tools/cfd/run-case.sh.

All quantities are SI: U the superficial velocity (volumetric flow / empty column
cross-section, m/s), rho (kg/m^3), mu (Pa s), d_p the particle diameter (m; for
non-spherical pellets the diameter of the sphere of equal volume, d_pv =
(6 V_p / pi)^(1/3), as Eisfeld & Schnitzlein use it), D the column diameter (m),
eps the bed voidage. Re_p = rho U d_p / mu (particle Reynolds number on the
superficial velocity). Both correlations are written as the friction factor

    psi = (dp/L) d_p / (rho U^2)

Ergun (1952), Chem. Eng. Prog. 48(2) 89-94:

    psi = 150 (1-eps)^2 / (eps^3 Re_p) + 1.75 (1-eps) / eps^3

i.e. dp/L = 150 mu U (1-eps)^2 / (eps^3 d_p^2) + 1.75 rho U^2 (1-eps) / (eps^3 d_p).

Eisfeld & Schnitzlein (2001), "The influence of confining walls on the pressure
drop in packed beds", Chem. Eng. Sci. 56(14) 4321-4329, doi:10.1016/S0009-2509(00)00533-9,
Reichelt's wall-corrected form refitted to about 2300 measurements:

    psi = K1 A_w^2 (1-eps)^2 / (eps^3 Re_p) + A_w (1-eps) / (B_w eps^3)
    A_w = 1 + 2 / (3 (D/d_p) (1-eps))
    B_w = (k1 (d_p/D)^2 + k2)^2

with the constants of their fits (Tables 2 and 3 of the paper):

    spheres    K1 = 154, k1 = 1.15, k2 = 0.87
    cylinders  K1 = 190, k1 = 2.00, k2 = 0.77
    all shapes K1 = 155, k1 = 1.42, k2 = 0.83

For D/d_p -> infinity A_w -> 1 and B_w -> k2^2: the Ergun form with 154 and
1/0.87^2 = 1.3212 for spheres.

Usage:
    ergun.py --self-check
    ergun.py --re 5 --dp 0.01 --D 0.045 --eps 0.4 [--shape sphere] [--fluid water]
"""

import argparse
import json
import math
import sys

# Fluid properties at 20 degC, 1 atm. Water: IAPWS values (rho 998.21 kg/m^3,
# mu 1.0016 mPa s). Air: dry air (rho 1.2041 kg/m^3, mu 18.13 uPa s).
FLUIDS = {
    "water": {"rho": 998.21, "mu": 1.0016e-3},
    "air": {"rho": 1.2041, "mu": 1.813e-5},
}

# Eisfeld & Schnitzlein (2001), Tables 2 and 3: spheres, cylinders, all shapes.
EISFELD = {
    "sphere": {"K1": 154.0, "k1": 1.15, "k2": 0.87},
    "cylinder": {"K1": 190.0, "k1": 2.00, "k2": 0.77},
    "all": {"K1": 155.0, "k1": 1.42, "k2": 0.83},
}


def d_pv_cylinder(d, h):
    """Diameter of the sphere with the volume of a solid cylinder d x h:
    pi d_pv^3 / 6 = pi d^2 h / 4  =>  d_pv = (1.5 d^2 h)^(1/3)."""
    return (1.5 * d * d * h) ** (1.0 / 3.0)


def superficial_velocity(re_p, d_p, rho, mu):
    """U from Re_p = rho U d_p / mu."""
    return re_p * mu / (rho * d_p)


def ergun(U, d_p, eps, rho, mu, k_visc=150.0, k_inert=1.75):
    """dp/L in Pa/m, Ergun (1952)."""
    visc = k_visc * mu * U * (1 - eps) ** 2 / (eps ** 3 * d_p ** 2)
    inert = k_inert * rho * U * U * (1 - eps) / (eps ** 3 * d_p)
    return visc + inert


def eisfeld_coefficients(D, d_p, eps, shape="sphere"):
    """(K1 A_w^2, A_w / B_w, A_w, B_w): the viscous and inertial coefficients in
    the Ergun form, Eisfeld & Schnitzlein (2001)."""
    c = EISFELD[shape]
    A_w = 1.0 + 2.0 / (3.0 * (D / d_p) * (1.0 - eps))
    B_w = (c["k1"] * (d_p / D) ** 2 + c["k2"]) ** 2
    return c["K1"] * A_w ** 2, A_w / B_w, A_w, B_w


def eisfeld(U, d_p, eps, rho, mu, D, shape="sphere"):
    """dp/L in Pa/m, Eisfeld & Schnitzlein (2001), wall-corrected."""
    kv, ki, _, _ = eisfeld_coefficients(D, d_p, eps, shape)
    return ergun(U, d_p, eps, rho, mu, k_visc=kv, k_inert=ki)


def self_check():
    """Known numbers, worked by hand (see the comments), to 1e-4 relative."""
    ok = True

    def check(what, got, want, rtol=1e-4):
        nonlocal ok
        good = abs(got - want) <= rtol * abs(want)
        ok &= good
        print(f"  {'ok  ' if good else 'FAIL'} {what}: {got:.6g} (expected {want:.6g})")

    print("ergun.py self-check")
    # Eisfeld, spheres, D/d_p = 5, eps = 0.4:
    #   A_w = 1 + 2/(3*5*0.6) = 1.222222, B_w = (1.15*0.04 + 0.87)^2 = 0.916^2 = 0.839056
    #   viscous K1 A_w^2 = 154 * 1.493827 = 230.0494; inertial A_w/B_w = 1.456665
    #   i.e. +49.4 % and +10.3 % over the infinite bed (154 and 1/0.87^2 = 1.321178)
    kv, ki, A_w, B_w = eisfeld_coefficients(5.0, 1.0, 0.4, "sphere")
    check("A_w (D/d=5, eps=0.4)", A_w, 1.2222222)
    check("B_w (spheres, D/d=5)", B_w, 0.839056)
    check("K1 A_w^2", kv, 230.04938)
    check("A_w/B_w", ki, 1.4566655)
    check("viscous gain over the infinite bed", kv / 154.0, 1.4938272)
    check("inertial gain over the infinite bed", ki / (1 / 0.87 ** 2), 1.1025482)
    # infinite bed: K1 and 1/k2^2
    kv, ki, _, _ = eisfeld_coefficients(1e9, 1.0, 0.4, "sphere")
    check("spheres, D/d -> inf, viscous", kv, 154.0)
    check("spheres, D/d -> inf, inertial", ki, 1.0 / 0.87 ** 2)
    kv, ki, _, _ = eisfeld_coefficients(1e9, 1.0, 0.4, "cylinder")
    check("cylinders, D/d -> inf, viscous", kv, 190.0)
    check("cylinders, D/d -> inf, inertial", ki, 1.0 / 0.77 ** 2)
    # Ergun, water (rho 998.21, mu 1.0016e-3), d_p = 10 mm, eps = 0.4, U = 5e-4 m/s:
    #   viscous  150 * 1.0016e-3 * 5e-4 * 0.36 / (0.064 * 1e-4)   = 4.22550 Pa/m
    #   inertial 1.75 * 998.21 * 2.5e-7 * 0.6 / (0.064 * 0.01)    = 0.409424 Pa/m
    check("Ergun dp/L, water, 10 mm, eps 0.4, U 0.5 mm/s", ergun(5e-4, 0.01, 0.4, 998.21, 1.0016e-3), 4.634924)
    # Re_p = 5 with water and d_p = 10 mm: U = 5 * 1.0016e-3 / (998.21 * 0.01) = 5.016982e-4 m/s
    check("U at Re_p 5", superficial_velocity(5.0, 0.01, 998.21, 1.0016e-3), 5.016982e-4)
    # d_pv of an equilateral cylinder d = h = 1: 1.5^(1/3) = 1.144714
    check("d_pv of a 1 x 1 cylinder", d_pv_cylinder(1.0, 1.0), 1.1447142)
    print("self-check " + ("passed" if ok else "FAILED"))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--self-check", action="store_true", help="check the correlations against known numbers")
    ap.add_argument("--re", type=float, help="particle Reynolds number rho U d_p / mu")
    ap.add_argument("--U", type=float, help="superficial velocity, m/s (instead of --re)")
    ap.add_argument("--dp", type=float, help="particle diameter (d_pv for non-spheres), m")
    ap.add_argument("--D", type=float, help="column diameter, m")
    ap.add_argument("--eps", type=float, help="bed voidage")
    ap.add_argument("--shape", choices=sorted(EISFELD), default="sphere")
    ap.add_argument("--fluid", choices=sorted(FLUIDS), default="water")
    a = ap.parse_args()
    if a.self_check:
        return 0 if self_check() else 1
    if None in (a.dp, a.D, a.eps) or (a.re is None and a.U is None):
        ap.error("give --self-check, or --re (or --U), --dp, --D and --eps")
    f = FLUIDS[a.fluid]
    U = a.U if a.U is not None else superficial_velocity(a.re, a.dp, f["rho"], f["mu"])
    kv, ki, A_w, B_w = eisfeld_coefficients(a.D, a.dp, a.eps, a.shape)
    out = {
        "fluid": a.fluid, "rho": f["rho"], "mu": f["mu"], "U": U,
        "Re_p": f["rho"] * U * a.dp / f["mu"], "d_p": a.dp, "D": a.D, "D_over_dp": a.D / a.dp,
        "eps": a.eps, "shape": a.shape,
        "dpdL_ergun": ergun(U, a.dp, a.eps, f["rho"], f["mu"]),
        "dpdL_eisfeld": eisfeld(U, a.dp, a.eps, f["rho"], f["mu"], a.D, a.shape),
        "eisfeld": {"A_w": A_w, "B_w": B_w, "viscous": kv, "inertial": ki, **EISFELD[a.shape]},
    }
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
