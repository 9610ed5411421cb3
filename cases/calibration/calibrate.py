#!/usr/bin/python3
"""Calibration of the backfill's contact parameters on mini runs (paper section 2, issue 7).

usage: calibrate.py --dem build/dem --target-modulus-MPa 120 --target-phi-peak-deg 53
                    [--kratio 1.5] [--emod-start 318e6] [--friction-start 0.32]
                    [--triaxial cases/triaxial/mini.toml]
                    [--shear cases/direct_shear/mini_spheres.toml]
                    [--material limestone] [--wall-materials platen,box]
                    [--out out/calibration] [--ranks 1]

It fits two parameters to two targets, each from its own test:
1. E*, the effective contact modulus of the material and of the walls (paper eqs 1-4), from
   the elastic modulus of the triaxial case (its unloading branch, elastic_modulus_MPa). With
   linear contacts at a fixed fabric the modulus is proportional to E*. The search is that
   fixed-point iteration, E*_{n+1} = E*_n E_target / E_n, until |E / E_target - 1| < tol_E
   (3%). Usually two or three runs.
2. mu, the particle friction, from the peak friction angle of the direct shear case
   (phi_peak_deg). It uses the E* found in step 1. phi_peak rises with mu, so the search is a
   secant on tan(phi_peak) against mu, bracketed in [0.02, 2]. Stop when |phi - target| < tol_phi
   (1 degree) or after max_runs.
kappa = kn/ks is held at --kratio (the paper's 1.5): two targets do not fix three parameters.
kappa mostly sets Poisson's ratio, which the triaxial report gives too (poisson_ratio_unload).

Each run is `dem run CASE --out OUT/NAME --quiet --set materials.M.emod=... ...`. The result,
calibration.json in --out, holds the fitted values, every run (parameters, measured values,
wall seconds) and the total time. Exit 0 when both targets were met, 3 when not (the json says
which), 2 on bad arguments.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time


def run_case(args, case, name, emod, friction):
    out = os.path.join(args.out, name)
    cmd = ([] if args.ranks == 1 else ["mpirun", "--oversubscribe", "-np", str(args.ranks)]) + [
        args.dem, "run", case, "--out", out, "--quiet",
        "--set", f"materials.{args.material}.emod={emod!r}",
        "--set", f"materials.{args.material}.kratio={args.kratio!r}",
        "--set", f"materials.{args.material}.friction={friction!r}"]
    for wall in args.wall_materials:
        cmd += ["--set", f"materials.{wall}.emod={emod!r}", "--set", f"materials.{wall}.kratio={args.kratio!r}"]
    start = time.monotonic()
    done = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.monotonic() - start
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        sys.exit(f"calibrate.py: {' '.join(cmd)} failed (exit {done.returncode})")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), seconds


def wall_materials(text):
    return [m for m in text.split(",") if m]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dem", required=True)
    p.add_argument("--target-modulus-MPa", type=float, required=True)
    p.add_argument("--target-phi-peak-deg", type=float, required=True)
    p.add_argument("--kratio", type=float, default=1.5)
    p.add_argument("--emod-start", type=float, default=318e6)
    p.add_argument("--friction-start", type=float, default=0.32)
    p.add_argument("--triaxial", default="cases/triaxial/mini.toml")
    p.add_argument("--shear", default="cases/direct_shear/mini_spheres.toml")
    p.add_argument("--material", default="limestone")
    p.add_argument("--wall-materials", type=wall_materials, default=["platen", "box"],
                   help="comma-separated wall materials that get the same E* (those a case lacks are skipped)")
    p.add_argument("--out", default="out/calibration")
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--tol-modulus", type=float, default=0.03)
    p.add_argument("--tol-phi-deg", type=float, default=1.0)
    p.add_argument("--max-runs", type=int, default=6)
    args = p.parse_args()
    if not (args.target_modulus_MPa > 0 and 0 < args.target_phi_peak_deg < 90 and args.kratio > 0
            and args.emod_start > 0 and args.friction_start >= 0 and args.ranks >= 1):
        p.error("targets, kratio, emod-start and ranks must be positive, phi in (0, 90)")
    for case in (args.triaxial, args.shear):
        if not os.path.isfile(case):
            p.error(f"no case file {case}")
    os.makedirs(args.out, exist_ok=True)
    start = time.monotonic()
    log = {"targets": {"elastic_modulus_MPa": args.target_modulus_MPa,
                       "phi_peak_deg": args.target_phi_peak_deg},
           "kratio": args.kratio, "triaxial_case": args.triaxial, "shear_case": args.shear, "runs": []}

    def materials_of(case):  # the wall materials this case has (--set on a missing one is an error)
        with open(case) as f:
            text = f.read()
        return [w for w in args.wall_materials if f'name = "{w}"' in text]

    # 1. E* from the triaxial modulus.
    all_walls = args.wall_materials
    args.wall_materials = materials_of(args.triaxial)
    emod, modulus, met_modulus = args.emod_start, None, False
    for k in range(args.max_runs):
        s, seconds = run_case(args, args.triaxial, f"triaxial_{k}", emod, args.friction_start)
        modulus = s["elastic_modulus_MPa"]
        log["runs"].append({"case": "triaxial", "emod": emod, "friction": args.friction_start,
                            "elastic_modulus_MPa": modulus, "wall_seconds": seconds})
        print(f"triaxial run {k}: E* = {emod / 1e6:.1f} MPa -> E = {modulus:.2f} MPa ({seconds:.0f} s)", flush=True)
        if abs(modulus / args.target_modulus_MPa - 1.0) < args.tol_modulus:
            met_modulus = True
            break
        if k + 1 < args.max_runs:
            emod *= args.target_modulus_MPa / modulus
    # 2. mu from the peak friction angle, at that E*.
    args.wall_materials = [w for w in all_walls if w in materials_of(args.shear)]
    lo, hi = 0.02, 2.0
    mu, phi, met_phi = args.friction_start, None, False
    tried, best = [], None  # best: (|phi - target|, mu, phi) over the runs
    for k in range(args.max_runs):
        s, seconds = run_case(args, args.shear, f"shear_{k}", emod, mu)
        phi = s["phi_peak_deg"]
        tried.append((mu, math.tan(math.radians(phi))))
        log["runs"].append({"case": "direct_shear", "emod": emod, "friction": mu, "phi_peak_deg": phi,
                            "phi_residual_deg": s["phi_residual_deg"], "wall_seconds": seconds})
        print(f"shear run {k}: mu = {mu:.4f} -> phi_peak = {phi:.2f} deg ({seconds:.0f} s)", flush=True)
        if best is None or abs(phi - args.target_phi_peak_deg) < best[0]:
            best = (abs(phi - args.target_phi_peak_deg), mu, phi)
        if abs(phi - args.target_phi_peak_deg) < args.tol_phi_deg:
            met_phi = True
            break
        if phi < args.target_phi_peak_deg:
            lo = mu
        else:
            hi = mu
        target = math.tan(math.radians(args.target_phi_peak_deg))
        if len(tried) >= 2 and tried[-1][1] != tried[-2][1]:
            (m1, t1), (m2, t2) = tried[-2], tried[-1]
            guess = m2 + (target - t2) * (m2 - m1) / (t2 - t1)
        else:
            guess = mu * target / tried[-1][1]
        mu = min(max(guess, lo + 0.1 * (hi - lo)), hi - 0.1 * (hi - lo))  # stay inside the bracket
    _, mu, phi = best  # the run closest to the target
    log.update({"emod": emod, "kratio": args.kratio, "friction": mu,
                "elastic_modulus_MPa": modulus, "phi_peak_deg": phi,
                "met": {"elastic_modulus": met_modulus, "phi_peak": met_phi},
                "wall_seconds": time.monotonic() - start})
    with open(os.path.join(args.out, "calibration.json.tmp"), "w") as f:
        json.dump(log, f, indent=2)
    os.replace(os.path.join(args.out, "calibration.json.tmp"), os.path.join(args.out, "calibration.json"))
    print(f"E* = {emod / 1e6:.1f} MPa, kappa = {args.kratio:g}, mu = {mu:.4f}: E = {modulus:.2f} MPa, "
          f"phi_peak = {phi:.2f} deg in {len(log['runs'])} runs, {log['wall_seconds']:.0f} s")
    sys.exit(0 if met_modulus and met_phi else 3)


if __name__ == "__main__":
    main()
