#!/usr/bin/python3
"""Bearing capacity of a square surface footing on cohesionless soil (Terzaghi), to judge a
footing run against the soil's own friction angle (from its direct shear) and unit weight (from
its bed profile).

  q_ult = 0.4 gamma B N_gamma    (square footing, no surcharge, no cohesion; Terzaghi 1943, with
                                  the shape factor 0.8 on 0.5 gamma B N_gamma)
  N_q   = exp(pi tan phi) tan^2(45 deg + phi/2)             (Prandtl-Reissner)
  N_gamma, Vesic (1973):    2 (N_q + 1) tan phi
  N_gamma, Meyerhof (1963): (N_q - 1) tan(1.4 phi)
The two N_gamma bound the usual spread of the factor (a factor 1.3 at 35 deg).

usage: bearing_capacity.py --phi-deg PHI --gamma-kN-m3 GAMMA --width-m B [--json]
       bearing_capacity.py --gamma-from-porosity N [--density RHO] ...   (gamma = (1-n) rho g)
"""
import argparse
import json
import math
import sys

G = 9.81


def n_q(phi_deg):
    t = math.tan(math.radians(phi_deg))
    return math.exp(math.pi * t) * math.tan(math.radians(45.0 + 0.5 * phi_deg)) ** 2


def n_gamma_vesic(phi_deg):
    return 2.0 * (n_q(phi_deg) + 1.0) * math.tan(math.radians(phi_deg))


def n_gamma_meyerhof(phi_deg):
    return (n_q(phi_deg) - 1.0) * math.tan(math.radians(1.4 * phi_deg))


def square_footing_kPa(phi_deg, gamma_kN_m3, width_m):
    """q_ult (kPa) with Vesic's and Meyerhof's N_gamma."""
    base = 0.4 * gamma_kN_m3 * width_m
    return {"vesic": base * n_gamma_vesic(phi_deg), "meyerhof": base * n_gamma_meyerhof(phi_deg)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--phi-deg", type=float, required=True)
    ap.add_argument("--width-m", type=float, required=True)
    ap.add_argument("--gamma-kN-m3", type=float)
    ap.add_argument("--gamma-from-porosity", type=float, metavar="N")
    ap.add_argument("--density", type=float, default=2650.0, help="solid density, kg/m^3")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    if (a.gamma_kN_m3 is None) == (a.gamma_from_porosity is None):
        sys.exit("bearing_capacity.py: give one of --gamma-kN-m3 and --gamma-from-porosity")
    if not 0.0 < a.phi_deg < 60.0:
        sys.exit(f"bearing_capacity.py: --phi-deg {a.phi_deg}: expected an angle in (0, 60) degrees")
    if a.gamma_from_porosity is not None and not 0.0 <= a.gamma_from_porosity < 1.0:
        sys.exit(f"bearing_capacity.py: --gamma-from-porosity {a.gamma_from_porosity}: expected [0, 1)")
    gamma = a.gamma_kN_m3 if a.gamma_kN_m3 is not None else \
        (1.0 - a.gamma_from_porosity) * a.density * G / 1e3
    q = square_footing_kPa(a.phi_deg, gamma, a.width_m)
    out = {"phi_deg": a.phi_deg, "gamma_kN_m3": gamma, "width_m": a.width_m,
           "N_q": n_q(a.phi_deg), "N_gamma_vesic": n_gamma_vesic(a.phi_deg),
           "N_gamma_meyerhof": n_gamma_meyerhof(a.phi_deg),
           "q_ult_kPa_vesic": q["vesic"], "q_ult_kPa_meyerhof": q["meyerhof"]}
    if a.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"phi {a.phi_deg:g} deg, gamma {gamma:.2f} kN/m3, B {a.width_m:g} m: "
              f"N_gamma {out['N_gamma_meyerhof']:.1f} (Meyerhof) - {out['N_gamma_vesic']:.1f} (Vesic), "
              f"q_ult {q['meyerhof']:.0f} - {q['vesic']:.0f} kPa")


if __name__ == "__main__":
    main()
