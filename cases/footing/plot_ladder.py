#!/usr/bin/python3
"""Maintained-load footing tests (make_case.py ladder_kPa: default_ml.toml, default_n0_ml.toml):
the end point of each held load, settled (filled), creeping (open) or plunged (cross), with the
largest load held at rest and the plunge load in the legend; beside them, as thin lines, driven footing curves (a run whose
summary has no held points) for the rate comparison.

usage: plot_ladder.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from plotting import finish, read_runs  # noqa: E402

MARKERS = {"settled": dict(marker="o"), "creeping": dict(marker="o", mfc="none"),
           "plunged": dict(marker="x", ms=9)}


def main():
    out, runs = read_runs(sys.argv, __doc__)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, (folder, label, s) in enumerate(runs):
        r = s["report"]
        name = label or os.path.basename(folder.rstrip("/"))
        color = f"C{k}"
        if "held_state" not in r:
            ax.plot([1e3 * p for p in r["pressure_MPa"]], r["settlement_mm"], lw=0.8, color=color,
                    label=f"{name} (driven)")
            continue
        rest, plunge = r.get("max_settled_MPa"), r["capacity_bracket_MPa"][1]
        words = [f"at rest up to {1e3 * rest:g} kPa" if rest is not None else "never at rest",
                 f"plunged at {1e3 * plunge:g} kPa" if plunge is not None else "no plunge"]
        p = [1e3 * x for x in r["held_pressure_MPa"]]
        ax.plot(p, r["held_settlement_mm"], "-", lw=0.8, color=color,
                label=f"{name}: {', '.join(words)}")
        for x, y, st in zip(p, r["held_settlement_mm"], r["held_state"]):
            ax.plot([x], [y], ls="none", color=color, **MARKERS[st])
    ax.invert_yaxis()
    finish(fig, ax, "footing pressure (kPa)", "settlement (mm)",
           "held loads: settled (filled), creeping (open), plunged (x)", out)


if __name__ == "__main__":
    main()
