#!/usr/bin/env python3
"""Checks a settled-bed run: the last stage ended by the unbalanced-force ratio (< 1e-5, the
paper's criterion), and the floor carries the whole weight (frictionless side walls carry no
vertical load), which holds only at static equilibrium."""
import json
import math
import sys

summary = json.load(open(sys.argv[1]))
params = summary["parameters"]
last = summary["stages"][-1]
ratio = last["final"]["unbalanced_ratio"]
failures = []
if last["end_reason"] != "stop_ratio":
    failures.append(f"last stage ended by {last['end_reason']}, not by the ratio")
if ratio is None or not ratio < 1e-5:
    failures.append(f"unbalanced-force ratio {ratio} is not < 1e-5")
density = next(m["density"] for m in params["materials"] if not m["wall"])
radius = float(sys.argv[2])
n = params["bodies"]
weight = n * density * 4.0 / 3.0 * math.pi * radius**3 * 9.81
floor = next(w for w in summary["walls"] if w["name"] == "floor")
fz = -floor["force"][2]
if abs(fz - weight) > 1e-4 * weight:
    failures.append(f"floor force {fz} N differs from the weight {weight} N by more than 1e-4")
print(f"bodies {n}, steps {summary['steps']}, ratio {ratio}, floor {fz:.6f} N, weight {weight:.6f} N,"
      f" coordination {last['final']['coordination']}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
