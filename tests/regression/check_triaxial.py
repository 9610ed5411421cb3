#!/usr/bin/python3
"""Regression check of the triaxial mini case (cases/triaxial/mini.toml).

usage: check_triaxial.py RUN_DIR

Physical checks that would fail if the servo, the report or the contact law were wrong, and a
regression band around the recorded value of the elastic modulus (cases/triaxial/REPORT.md).
"""
import csv
import json
import sys

REFERENCE_E_MPA = 108.2      # mini.toml, recorded 2026-12-25 (0.2 s frictionless replacement; REPORT.md)
E_BAND = 0.10                # a change of the physics by more than 10% is a regression

from checks import check, finish  # noqa: E402 (tests/regression/checks.py)


run = sys.argv[1]
s = json.load(open(f"{run}/summary.json"))
r = s["report"]
ends = {st["name"]: st["end_reason"] for st in s["stages"]}
check(r["kind"] == "triaxial", "report kind triaxial")
check(ends["consolidate"] == "stop_ratio" and ends["settle"] == "stop_ratio",
      f"consolidate and settle reach equilibrium (end reasons {ends['consolidate']}, {ends['settle']})")
check(abs(r["confining_stress_kPa"] - 50.0) < 0.5, f"confining stress {r['confining_stress_kPa']:.3f} kPa within 1% of 50")
check(abs(r["axial_stress_at_start_kPa"] - 50.0) < 1.0 and abs(r["radial_stress_at_start_kPa"] - 50.0) < 1.0,
      f"isotropic 50 kPa before loading (axial {r['axial_stress_at_start_kPa']:.2f}, radial {r['radial_stress_at_start_kPa']:.2f})")
check(4.5e-4 < r["max_axial_strain"] < 5.5e-4, f"loaded to 0.05% strain ({100 * r['max_axial_strain']:.4f}%)")
e = r["elastic_modulus_MPa"]
check(e is not None and abs(e / REFERENCE_E_MPA - 1.0) < E_BAND,
      f"elastic modulus {e:.2f} MPa within {100 * E_BAND:.0f}% of {REFERENCE_E_MPA}")
check(r["elastic_modulus_reload_MPa"] is not None and abs(r["elastic_modulus_reload_MPa"] / e - 1.0) < 0.15,
      f"reload modulus {r['elastic_modulus_reload_MPa']:.2f} MPa within 15% of the unload modulus")
check(r["loading_secant_modulus_MPa"] < e, "first loading is softer than unloading (plastic strain)")
check(r["unload_points"] >= 50, f"unloading branch has {r['unload_points']} points")
check(0.0 < r["poisson_ratio_unload"] < 0.5, f"Poisson's ratio {r['poisson_ratio_unload']:.3f} in (0, 0.5)")
check(0.15 < r["porosity_at_start"] < 0.5, f"porosity {r['porosity_at_start']:.3f}")
rows = list(csv.DictReader(open(f"{run}/report_curve.csv")))
check(len(rows) == len(r["curve_axial_strain"]) and float(rows[0]["axial_strain"]) == 0.0,
      f"report_curve.csv has the {len(rows)} rows of the report, starting at zero strain")
peak = max(range(len(rows)), key=lambda i: float(rows[i]["axial_strain"]))
check(float(rows[peak]["deviator_kPa"]) > 0.5 * r["peak_deviator_kPa"], "the deviator peaks where the strain does")
finish("triaxial")
