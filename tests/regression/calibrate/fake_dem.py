#!/usr/bin/python3
"""A stand-in for `dem run` with known answers, to test cases/calibration/calibrate.py's search.

It reads the --set values and writes OUT/summary.json with
  elastic_modulus_MPa = 0.26 E* / 1e6 * (1 + 0.02 sin(E* / 1e8))   (nearly proportional, as dem)
  phi_peak_deg        = atan(0.45 + 0.6 mu / (1 + mu))              (rising, saturating)
so the E* and mu that meet given targets are known in closed form or by bisection.
"""
import json
import math
import os
import sys

args = sys.argv[1:]
assert args[0] == "run", args
out = args[args.index("--out") + 1]
values = {}
for k, a in enumerate(args):
    if a == "--set":
        key, _, value = args[k + 1].partition("=")
        values[key] = float(value)
emod = values["materials.limestone.emod"]
mu = values["materials.limestone.friction"]
os.makedirs(out, exist_ok=True)
summary = {"elastic_modulus_MPa": 0.26 * emod / 1e6 * (1 + 0.02 * math.sin(emod / 1e8)),
           "phi_peak_deg": math.degrees(math.atan(0.45 + 0.6 * mu / (1 + mu))),
           "phi_residual_deg": 30.0}
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(summary, f)
