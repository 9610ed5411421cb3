#!/usr/bin/python3
"""Footing held at a constant pressure (default_n0_hold.toml, or the same with another
stress_kPa): settlement against time for each run, with the held pressure in the legend. A bed
that carries the load comes to rest; one past its capacity keeps sinking.

usage: plot_hold.py OUT.png RUN_DIR [RUN_DIR ...]
"""
import csv
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def hold_curve(run):
    """Time in the hold (s), settlement (mm), mean pressure (kPa) of the footing."""
    s = json.load(open(f"{run}/summary.json"))
    area = s["footing_area_m2"]
    rows = [r for r in csv.DictReader(open(f"{run}/series.csv")) if r["footing_z"]]
    start = sum(st["steps"] for st in s["stages"][:-1])  # the hold is the last stage
    rows = [r for r in rows if int(r["step"]) >= start]
    t0, z0 = float(rows[0]["time"]), float(rows[0]["footing_z"])
    t = [float(r["time"]) - t0 for r in rows]
    d = [1e3 * (z0 - float(r["footing_z"])) for r in rows]
    p = [float(r["footing_fn"]) / area / 1e3 for r in rows]
    held = [x for x, tt in zip(p, t) if tt > 0.1]
    return t, d, sum(held) / max(len(held), 1)


if len(sys.argv) < 3:
    sys.exit(__doc__)
fig, ax = plt.subplots(figsize=(5.5, 4))
for run in sys.argv[2:]:
    t, d, p = hold_curve(run)
    ax.plot(t, d, label=f"{p:.0f} kPa")
ax.set_xlabel("time held (s)")
ax.set_ylabel("footing settlement (mm)")
ax.set_title("Footing held at a constant pressure")
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=120)
print(sys.argv[1])
