#!/usr/bin/python3
"""Plots of footing runs like the paper's Figs 14 and 16.

usage: plot_footing.py OUT_PREFIX RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Writes OUT_PREFIX_fig14.png (footing pressure against settlement, one line per run, settlement
downwards as in the paper) and, for the first run with a geogrid, OUT_PREFIX_fig16.png (each
sheet's particles seen from above, coloured by their fall from the start of loading to the end:
the snapshot written as the load stage began and the final one). Each RUN_DIR holds the
summary.json and snapshots of a `dem run` of a footing case.
"""
import glob
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from plotting import finish, read_runs  # noqa: E402

GRID_RADIUS = 0.002  # the geogrid particles (cases/footing/make_case.py)


def snapshot(folder, step):
    with h5py.File(f"{folder}/pebbles_{step:09d}.h5", "r") as f:
        return f["body_gid"][:], f["position"][:], f["radius"][:]


def sheet_fall(folder, summary):
    """gid-matched sheet particles: x, y at the start of loading, the fall (m), and the sheet."""
    steps = 0
    for st in summary["stages"]:
        if st["name"] == "load":
            break
        steps += st["steps"]
    files = sorted(glob.glob(f"{folder}/pebbles_*.h5"))
    g0, x0, r0 = snapshot(folder, steps)
    g1, x1, _ = snapshot(folder, int(files[-1][-12:-3]))
    grid = np.abs(r0 - GRID_RADIUS) < 1e-9
    g0, x0 = g0[grid], x0[grid]
    end = dict(zip(g1, x1))
    fall = np.array([x[2] - end[g][2] for g, x in zip(g0, x0)])
    # Sheets: particles whose heights are within 20 mm of each other, top first.
    z = x0[:, 2]
    order = np.argsort(-z)
    sheet = np.zeros(len(z), dtype=int)
    k = 0
    for a, b in zip(order, order[1:]):
        if z[a] - z[b] > 0.02:
            k += 1
        sheet[b] = k
    return x0, fall, sheet


def main(argv):
    prefix, read = read_runs(argv, __doc__)
    runs = [(folder, label or f"N = {s['geogrid_layers']}, {s['particles']}", s) for folder, label, s in read]
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for _, label, s in runs:
        ax.plot(s["pressure_MPa"], s["settlement_mm"], label=label)
    ax.invert_yaxis()
    finish(fig, ax, "footing pressure (MPa)", "settlement (mm)", "Load-settlement (Fig 14)",
           f"{prefix}_fig14.png")
    for folder, label, s in runs:
        if s["geogrid_layers"] == 0:
            continue
        x0, fall, sheet = sheet_fall(folder, s)
        n = sheet.max() + 1
        fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8), squeeze=False)
        for k in range(n):
            m = sheet == k
            ax = axes[0][k]
            sc = ax.scatter(x0[m, 0], x0[m, 1], c=1e3 * fall[m], s=2, cmap="viridis")
            ax.set_aspect("equal")
            ax.set_title(f"sheet {k + 1} (top first): max {1e3 * fall[m].max():.1f} mm", fontsize=8)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            fig.colorbar(sc, ax=ax, label="vertical displacement (mm)")
        fig.suptitle(f"Geogrid displacement at the end of loading (Fig 16): {label}", fontsize=9)
        fig.tight_layout()
        fig.savefig(f"{prefix}_fig16.png", dpi=130)
        break


if __name__ == "__main__":
    main(sys.argv)
