#!/usr/bin/python3
"""Compares the shear curves of two direct shear runs box by box (the half-rate check of REPORT.md).

usage: compare_runs.py A B [--upto MM] [--window MM]

A and B are each a run folder (its summary.json, or while it runs its series.csv), a
summary.json, or a stored shear_curves.json (results/*/). Per box, up to the slide both reached
(or MM): the largest tau, the largest mean tau over a window of slide (1 mm, the report's
peak_window_mm), tau at 5 and 10 mm, and the change of A against B in per cent.
"""
import argparse
import json
import os
import sys

import numpy as np


def from_series(path, length, width):
    """tau(d) from a running case's series.csv (report rule, eqs 5-6): F_S the mean of the halves'
    reactions along x, area L (B - d)."""
    with open(path) as f:
        lines = f.read().splitlines()
    hdr = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:] if len(line.split(",")) == len(hdr)]
    d = np.array(rows, float)
    col = {h: i for i, h in enumerate(hdr)}
    out = {}
    for name in hdr:
        if not (name.startswith("lower_") and name.endswith("_x")):
            continue
        box = name[len("lower_"):-2]
        x = d[:, col[name]]
        moved = np.nonzero(np.abs(x - x[0]) > 1e-9)[0]
        if len(moved) == 0:
            continue
        i0 = max(moved[0] - 1, 0)
        slide = x[i0:] - x[i0]
        area = length * (width - slide)
        tau = 0.5 * (d[i0:, col[f"upper_{box}_fx"]] - d[i0:, col[f"lower_{box}_fx"]]) / area
        out[f"lower_{box}"] = (slide * 1e3, tau * 1e-3)
    return out


def curves(path, length, width):
    """{box: (slide mm, tau kPa)} from a run folder, a summary.json or a shear_curves.json."""
    if os.path.isdir(path):
        if os.path.exists(os.path.join(path, "summary.json")):
            path = os.path.join(path, "summary.json")
        elif os.path.exists(os.path.join(path, "series.csv")):
            return from_series(os.path.join(path, "series.csv"), length, width)
        else:
            sys.exit(f"compare_runs.py: {path}: no summary.json and no series.csv")
    with open(path) as f:
        j = json.load(f)
    boxes = {b["lower"]: b for b in j["report"]["boxes"]} if "report" in j else \
        {k: v for k, v in j.items() if isinstance(v, dict)}
    out = {}
    for name, b in boxes.items():
        if "curve_slide_mm" not in b:
            sys.exit(f"compare_runs.py: {path}: box {name} has no curves (a summary stripped of them?)")
        out[name] = (np.array(b["curve_slide_mm"]), np.array(b["curve_shear_stress_kPa"]))
    return out


def window_peak(slide, tau, upto, width):
    """The largest mean tau over a whole window of slide ending at or before upto."""
    best = np.nan
    for i in np.nonzero((slide <= upto) & (slide - width >= slide[0]))[0]:
        mean = tau[(slide >= slide[i] - width) & (slide <= slide[i])].mean()
        best = mean if np.isnan(best) else max(best, mean)
    return best


def at(slide, tau, mm):
    k = np.searchsorted(slide, mm)
    return tau[k] if k < len(slide) else np.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--upto", type=float, help="compare up to this slide (mm)")
    ap.add_argument("--window", type=float, default=1.0, help="window of the smoothed peak (mm)")
    ap.add_argument("--box-size", type=float, nargs=2, default=[0.3048, 0.3048], metavar=("L", "B"),
                    help="box size (m) for a series.csv (default: the full box)")
    args = ap.parse_args()
    a, b = curves(args.a, *args.box_size), curves(args.b, *args.box_size)
    change = lambda x, y: f"{100 * (x / y - 1):+.1f} %"  # noqa: E731
    print(f"A = {args.a}\nB = {args.b}")
    print("| box | to slide (mm) | largest tau A / B (kPa) | change | largest "
          f"{args.window:g} mm mean A / B | change | tau at 5 mm A / B | tau at 10 mm A / B |")
    print("|---|---|---|---|---|---|---|---|")
    for name in sorted(set(a) & set(b)):
        (sa, ta), (sb, tb) = a[name], b[name]
        upto = min(sa[-1], sb[-1], args.upto if args.upto else np.inf)
        pa, pb = ta[sa <= upto].max(), tb[sb <= upto].max()
        wa, wb = window_peak(sa, ta, upto, args.window), window_peak(sb, tb, upto, args.window)
        print(f"| {name} | {upto:.1f} | {pa:.2f} / {pb:.2f} | {change(pa, pb)} | {wa:.2f} / {wb:.2f} | "
              f"{change(wa, wb)} | {at(sa, ta, 5):.2f} / {at(sb, tb, 5):.2f} | {at(sa, ta, 10):.2f} / {at(sb, tb, 10):.2f} |")


if __name__ == "__main__":
    main()
