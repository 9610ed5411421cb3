#!/usr/bin/env python3
"""Checks a run of mass_scale_stages.toml: the sheet sets the time step, so the automatic step
must grow by sqrt(100) = 10 in the stage that scales the sheet's inertia by 100, and come back
when the next stage restores the config's scale."""
import csv
import json
import sys

out = sys.argv[1]
summary = json.load(open(f"{out}/summary.json"))
rows = list(csv.DictReader(open(f"{out}/series.csv")))
ends, total = [], 0
for st in summary["stages"]:
    total += st["steps"]
    ends.append(total)
def stage_of(step):
    return next(k for k, e in enumerate(ends) if step <= e)
dts = {0: [], 1: [], 2: []}
for r in rows:
    dts[stage_of(int(r["step"]))].append(float(r["dt"]))
failures = []
base = dts[0][-1]
for k, expect in ((1, 10.0), (2, 1.0)):
    for dt in dts[k]:
        if abs(dt / base - expect) > 1e-2 * expect:
            failures.append(f"stage {k}: dt {dt} is not {expect} x {base}")
            break
print(f"dt per stage: {base:.4e}, {dts[1][0]:.4e}, {dts[2][-1]:.4e}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
