#!/usr/bin/python3
"""Plots of footing runs like the paper's Figs 14, 16 and 17, and the bearing capacity ratio.

usage: plot_footing.py OUT_PREFIX RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR holds the summary.json and snapshots of a `dem run` of a footing case. Writes
- OUT_PREFIX_fig14.png: footing pressure against settlement (downwards, as in the paper); one
  panel per geogrid count N when the runs have several (Fig 14 a-d), clumps solid, spheres dashed;
- OUT_PREFIX_bcr.png (runs with N = 0 and N > 0 of one series): the bearing capacity ratio
  q_N(s) / q_0(s) against N at settlements of 10, 20 and 30 mm (where both curves reach them);
- OUT_PREFIX_fig16.png: each sheet of each run with a geogrid seen from above, its particles
  coloured by their fall from the start of loading to the end (a row per run, a column per sheet);
- OUT_PREFIX_fig17.png: the bond axial strain across the upper sheet at the end (a panel per run).
"""
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting import finish, read_runs  # noqa: E402
from footing_runs import family, is_grid, load_snapshots, sheet_index  # noqa: E402

BCR_SETTLEMENTS_MM = (10.0, 20.0, 30.0)


def pressure_at(summary, settlement_mm):
    """Footing pressure at a settlement on the loading curve (first crossing); None if not reached."""
    s, p = np.asarray(summary["settlement_mm"]), np.asarray(summary["pressure_MPa"])
    hit = np.flatnonzero(s >= settlement_mm)
    if len(hit) == 0 or hit[0] == 0:
        return None
    i = hit[0]
    return float(p[i - 1] + (p[i] - p[i - 1]) * (settlement_mm - s[i - 1]) / (s[i] - s[i - 1]))


def plot_curves(runs, prefix):
    ns = sorted({s["geogrid_layers"] for _, _, s in runs})
    cols = min(len(ns), 2)
    rows = (len(ns) + 1) // 2
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.0 * rows), squeeze=False)
    for ax, n in zip(axes.flat, ns):
        for _, label, s in runs:
            if s["geogrid_layers"] == n:
                style = "-" if s["particles"] == "clumps" else "--"
                ax.plot(s["pressure_MPa"], s["settlement_mm"], style, label=label)
        ax.invert_yaxis()
        ax.set_xlabel("footing pressure (MPa)")
        ax.set_ylabel("settlement (mm)")
        ax.set_title(f"N = {n}" if n else "unreinforced (N = 0)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(ns):]:
        ax.set_visible(False)
    fig.suptitle("Load-settlement (Fig 14)")
    fig.tight_layout()
    fig.savefig(f"{prefix}_fig14.png", dpi=130)


def bcr_table(runs):
    """{series: {N: [BCR at each of BCR_SETTLEMENTS_MM]}} for series that have an N = 0 run."""
    by = {}
    for _, _, s in runs:
        by.setdefault(family(s), {})[s["geogrid_layers"]] = s
    table = {}
    for fam, runs_n in by.items():
        if 0 not in runs_n:
            continue
        q0 = [pressure_at(runs_n[0], x) for x in BCR_SETTLEMENTS_MM]
        table[fam] = {n: [None if a is None or b is None or a <= 0 else b / a
                          for a, b in zip(q0, (pressure_at(s, x) for x in BCR_SETTLEMENTS_MM))]
                      for n, s in sorted(runs_n.items())}
    return table


def plot_bcr(runs, prefix):
    table = bcr_table(runs)
    if not any(len(t) > 1 for t in table.values()):
        return
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    for fam, t in table.items():
        for k, x in enumerate(BCR_SETTLEMENTS_MM):
            pts = [(n, v[k]) for n, v in t.items() if v[k] is not None]
            if pts:
                ax.plot(*zip(*pts), "o-" if fam.startswith("clumps") else "s--",
                        label=f"{fam}, s = {x:g} mm")
            for n, v in pts:
                print(f"plot_footing.py: BCR {fam} N = {n} at {x:g} mm: {v:.3f}")
    ax.set_xticks(range(4))
    finish(fig, ax, "geogrid layers N", "bearing capacity ratio q_N / q_0",
           "Bearing capacity ratio at equal settlement", f"{prefix}_bcr.png")


def plot_sheets(runs, prefix):
    """Figs 16 and 17 from the start-of-load and last snapshots of each run with a geogrid."""
    grid_runs = [(f, label, s) for f, label, s in runs if s["geogrid_layers"] > 0]
    if not grid_runs:
        return
    cols = max(s["geogrid_layers"] for _, _, s in grid_runs)
    fig16, ax16 = plt.subplots(len(grid_runs), cols, figsize=(4.4 * cols, 3.4 * len(grid_runs)), squeeze=False)
    fig17, ax17 = plt.subplots(len(grid_runs), 1, figsize=(5.2, 3.4 * len(grid_runs)), squeeze=False)
    for row, (folder, label, s) in enumerate(grid_runs):
        start, end = load_snapshots(folder, s)
        grid = is_grid(start)
        x0, fall = start["position"][grid], start["position"][grid, 2] - end["position"][grid, 2]
        sheet = sheet_index(x0[:, 2])
        for k in range(cols):
            ax = ax16[row][k]
            m = sheet == k
            if not m.any():
                ax.set_visible(False)
                continue
            sc = ax.scatter(x0[m, 0], x0[m, 1], c=1e3 * fall[m], s=1, cmap="viridis")
            ax.set_aspect("equal")
            ax.set_title(f"{label}: sheet {k + 1} of {s['geogrid_layers']}, max {1e3 * fall[m].max():.1f} mm",
                         fontsize=7)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            fig16.colorbar(sc, ax=ax, label="fall (mm)")
        plot_upper_strain(ax17[row][0], fig17, label, start, end, grid, sheet)
    fig16.suptitle("Geogrid vertical displacement during loading (Fig 16)", fontsize=9)
    fig16.tight_layout()
    fig16.savefig(f"{prefix}_fig16.png", dpi=130)
    fig17.suptitle("Bond axial strain across the upper sheet at the end (Fig 17)", fontsize=9)
    fig17.tight_layout()
    fig17.savefig(f"{prefix}_fig17.png", dpi=130)


def plot_upper_strain(ax, fig, label, start, end, grid, sheet):
    """Intact bonds of the top sheet at their midpoints, coloured by axial strain (tension +)."""
    b = end["bonds"]
    ends = b["ends"].reshape(-1, 2, 3)
    # A bond end is its pebble's centre: match it to the sheet through the end snapshot.
    top = {tuple(p) for p in end["position"][grid][sheet == 0]}
    mine = np.array([tuple(e[0]) in top for e in ends], dtype=bool) & (b["broken"] == 0)
    mid, strain = ends[mine].mean(axis=1), b["axial_strain"][mine]
    lim = max(abs(strain).max(), 1e-9) if strain.size else 1.0
    sc = ax.scatter(mid[:, 0], mid[:, 1], c=strain, s=1.5, cmap="coolwarm", vmin=-lim, vmax=lim)
    ax.set_aspect("equal")
    ax.set_title(f"{label}: max tensile strain {strain.max() if strain.size else 0:.4f}", fontsize=7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.colorbar(sc, ax=ax, label="axial strain")


def main(argv):
    prefix, read = read_runs(argv, __doc__)
    runs = [(folder, label or f"N = {s['geogrid_layers']}, {family(s)}", s) for folder, label, s in read]
    plot_curves(runs, prefix)
    plot_bcr(runs, prefix)
    plot_sheets(runs, prefix)


if __name__ == "__main__":
    main(sys.argv)
