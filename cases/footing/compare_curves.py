#!/usr/bin/python3
"""How far two footing runs' load-settlement curves are apart (the quasi-static checks: loading
rate halved, density scaling changed; each must move the curve by less than 5%).

usage: compare_curves.py RUN_A RUN_B [--bin MM]

Each RUN holds the summary.json of a footing run. The pressure is averaged over settlement bins
(default 10 mm) on the settlement range both curves cover; for each bin and for the largest
pressure it prints both values and B/A - 1. The bins smooth the particle-scale saw-tooth of
coarse beds, whose pointwise pressures differ far more than their trend. Exit code 0 always:
the verdict (the largest |B/A - 1| against 5%) is printed for the report.

Maintained-load runs (both with held loads, make_case.py ladder_kPa) are compared load by load
instead: the settlement at each load both ran and the load states, B/A - 1 judged on the loads
at rest in both runs with A >= 1 mm (below that, a fraction of a particle's size, and under a
load that creeps, whose settlement grows with the hold by definition, it is printed but not
judged), the largest load at rest and the plunge load.
"""
import argparse
import json

import numpy as np


def curve(folder):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    return np.asarray(s["settlement_mm"]), np.asarray(s["pressure_MPa"])


def compare_held(fa, fb):
    ra, rb = (json.load(open(f"{f}/summary.json"))["report"] for f in (fa, fb))
    worst = 0.0
    print(f"{'load (kPa)':>10} {'A (mm)':>8} {'B (mm)':>8} {'B/A - 1':>8}  states")
    for k, t in enumerate(ra["held_target_MPa"]):
        if t not in rb["held_target_MPa"]:
            break
        j = rb["held_target_MPa"].index(t)
        a, b = ra["held_settlement_mm"][k], rb["held_settlement_mm"][j]
        d = b / a - 1.0 if a > 0 else float("nan")
        judged = a >= 1.0 and ra["held_state"][k] == rb["held_state"][j] == "settled"
        if judged:
            worst = max(worst, abs(d))
        print(f"{1e3 * t:10.0f} {a:8.2f} {b:8.2f} {100 * d:7.1f}%{'' if judged else ' (not judged)'}"
              f"  {ra['held_state'][k]} / {rb['held_state'][j]}")
    for key in ("max_settled_MPa", "capacity_bracket_MPa"):
        print(f"{key}: A {ra.get(key)}  B {rb.get(key)}")
    print(f"largest difference on the loads at rest {100 * worst:.1f}% "
          f"({'within' if worst < 0.05 else 'NOT within'} 5%)")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--bin", type=float, default=10.0)
    a = p.parse_args()
    if all("held_state" in json.load(open(f"{f}/summary.json"))["report"] for f in (a.a, a.b)):
        return compare_held(a.a, a.b)
    (sa, pa), (sb, pb) = curve(a.a), curve(a.b)
    top = min(sa.max(), sb.max())
    worst = 0.0
    print(f"{'settlement (mm)':>16} {'A (MPa)':>9} {'B (MPa)':>9} {'B/A - 1':>8}")
    for lo in np.arange(0.0, top - a.bin + 1e-9, a.bin):
        ma = pa[(sa >= lo) & (sa < lo + a.bin)].mean()
        mb = pb[(sb >= lo) & (sb < lo + a.bin)].mean()
        d = mb / ma - 1.0
        worst = max(worst, abs(d))
        print(f"{lo:7.0f} - {lo + a.bin:<6.0f} {ma:9.4f} {mb:9.4f} {100 * d:7.1f}%")
    d = pb.max() / pa.max() - 1.0
    print(f"{'max pressure':>16} {pa.max():9.4f} {pb.max():9.4f} {100 * d:7.1f}%")
    worst_all = max(worst, abs(d))
    print(f"largest difference {100 * worst_all:.1f}% ({'within' if worst_all < 0.05 else 'NOT within'} 5%)")


if __name__ == "__main__":
    main()
