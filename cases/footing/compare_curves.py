#!/usr/bin/python3
"""How far two footing runs' load-settlement curves are apart (the quasi-static checks: loading
rate halved, density scaling changed; each must move the curve by less than 5%).

usage: compare_curves.py RUN_A RUN_B [--bin MM]

Each RUN holds the summary.json of a footing run. The pressure is averaged over settlement bins
(default 10 mm) on the settlement range both curves cover; for each bin and for the largest
pressure it prints both values and B/A - 1. The bins smooth the particle-scale saw-tooth of
coarse beds, whose pointwise pressures differ far more than their trend. Exit code 0 always:
the verdict (the largest |B/A - 1| against 5%) is printed for the report.
"""
import argparse
import json

import numpy as np


def curve(folder):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    return np.asarray(s["settlement_mm"]), np.asarray(s["pressure_MPa"])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--bin", type=float, default=10.0)
    a = p.parse_args()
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
