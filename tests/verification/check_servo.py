"""Checks the servo walls of tests/verification/servo_confine.toml from a run's outputs: the top
plate (A = pi R^2 of the cylinder) and the cylinder (A = 2 pi R H) each reach their target
stress within 1% and hold it (every series row of the last 30% of the stage within 1%; the
stress does not swing: in that window it stays on one side or within 0.1%).

    /usr/bin/python3 check_servo.py OUT_DIR [--target-kPa 20]
"""
import argparse
import csv
import json
import math
import sys


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--target-kPa", type=float, default=20.0)
    a = p.parse_args()
    summary = json.load(open(f"{a.out}/summary.json"))
    rows = list(csv.DictReader(open(f"{a.out}/series.csv")))
    settle = summary["stages"][0]
    start = next(i for i, r in enumerate(rows) if int(r["step"]) > settle["steps"])
    stage = rows[start:]
    walls = {w["name"]: w for w in summary["walls"]}
    radius = walls["side"]["radius"]
    target = 1e3 * a.target_kPa
    ok = True
    # The area follows the walls: take the final geometry (it changes by well under 1% in the
    # window) for the series, the exact final one for the summary.
    height = walls["top"]["origin"][2] - walls["floor"]["origin"][2]
    areas = {"top": math.pi * radius**2, "side": 2 * math.pi * radius * height}
    for name, area in areas.items():
        final = walls[name]["normal_force"] / area
        window = [float(r[f"{name}_fn"]) / area for r in stage[int(0.7 * len(stage)):]]
        errors = [s / target - 1.0 for s in window]
        worst = max(abs(e) for e in errors)
        swings = sum(1 for e0, e1 in zip(errors, errors[1:]) if e0 * e1 < 0 and max(abs(e0), abs(e1)) > 1e-3)
        good = abs(final / target - 1.0) < 0.01 and worst < 0.01 and swings == 0
        print(f"{name}: final {final / 1e3:.3f} kPa (target {a.target_kPa} kPa, {100 * (final / target - 1):+.3f}%), "
              f"last 30% of the stage within {100 * worst:.3f}%, {swings} swings: {'ok' if good else 'FAIL'}")
        ok &= good
    sys.exit(0 if ok else "FAIL: a servo wall did not reach or hold its target stress")


main()
