#!/usr/bin/python3
"""Vertical sections through the footing like the paper's Figs 15 and 18.

usage: plot_sections.py OUT_PREFIX RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...] [--slab W] [--depth D]

The section is the vertical plane through the footing's centre along x (in a quarter model the
symmetry plane y = 0), a slab W thick (default 0.05 m, about a particle), D deep below the
footing's start (default 0.4 m) and ±D wide about the footing's centre line. Writes
- OUT_PREFIX_fig15.png (runs of clumps): the clumps of the slab at their centres, coloured by
  their rotation during loading (cyan < 0.2°, magenta 0.2-1°, black > 1°, as the paper) and sized
  by it; the geogrid sheets as grey lines. The rotations come from the snapshots written as
  loading began and at the end (footing_runs.clump_rotations_deg); the title gives the report's
  class fractions of the soil near the footing (summary.json rotation_class_fraction);
- OUT_PREFIX_fig18.png: the contact force network of the slab at the end, each contact a line
  between the two pebble centres with a width proportional to its normal force (one scale for
  all panels); a row per geogrid count, clumps on the left and spheres on the right.
"""
import argparse
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting import read_runs  # noqa: E402
from footing_runs import clump_rotations_deg, family, is_grid, load_snapshots, sheet_index  # noqa: E402

CLASSES = ((0.2, "c", "< 0.2°"), (1.0, "m", "0.2-1°"), (np.inf, "k", "> 1°"))


def section(summary, slab, depth):
    """The slab: (x centre, y lo, y hi, z top, z bottom, footing side, quarter, footing z at the end)."""
    w = next(w for w in summary["walls"] if w["name"] == "footing")
    a = np.sqrt(summary["footing_area_m2"])
    x0, y0 = w["origin"][:2]
    quarter = x0 == 0.0 and y0 == 0.0
    xc, yc = (0.0, 0.0) if quarter else (x0 + a / 2, y0 + a / 2)
    ylo, yhi = (0.0, slab) if quarter else (yc - slab / 2, yc + slab / 2)
    top = w["origin"][2] + summary["final_settlement_mm"] * 1e-3  # the footing at first contact
    return xc, ylo, yhi, top, top - depth, a, quarter, w["origin"][2]


def style(ax, sec, depth):
    """The footing at first contact (dashed) and at the end (solid), the axes' extent."""
    xc, _, _, top, bottom, a, quarter, z_end = sec
    span = [xc - (0 if quarter else a / 2), xc + a / 2 * (2 if quarter else 1)]
    ax.plot(span, [top, top], "r--", lw=1)
    ax.plot(span, [z_end, z_end], "r-", lw=3)
    ax.set_xlim(xc - (0 if quarter else depth), xc + depth)
    ax.set_ylim(bottom, top + 0.02)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")


def plot_rotations(runs, prefix, slab, depth):
    clump_runs = [r for r in runs if r[2]["particles"] == "clumps"]
    if not clump_runs:
        return
    fig, axes = plt.subplots(len(clump_runs), 1, figsize=(6.5, 3.6 * len(clump_runs)), squeeze=False)
    for ax, (folder, label, s) in zip(axes[:, 0], clump_runs):
        sec = section(s, slab, depth)
        start, end = load_snapshots(folder, s)
        _, c, ang = clump_rotations_deg(start, end)
        m = (c[:, 1] >= sec[1]) & (c[:, 1] <= sec[2]) & (c[:, 2] > sec[4])
        lo = 0.0
        for hi, colour, name in CLASSES:
            k = m & (ang >= lo) & (ang < hi)
            ax.scatter(c[k, 0], c[k, 2], s=4 + 6 * np.minimum(ang[k], 10.0), c=colour, label=name,
                       edgecolors="none")
            lo = hi
        grid = is_grid(end)
        if grid.any():
            x = end["position"][grid]
            sheet = sheet_index(start["position"][grid, 2])
            g = (x[:, 1] >= sec[1]) & (x[:, 1] <= sec[2])
            for k in np.unique(sheet):
                ax.scatter(x[g & (sheet == k), 0], x[g & (sheet == k), 2], s=0.3, c="0.5")
        style(ax, sec, depth)
        f = s["rotation_class_fraction"]
        ax.set_title(f"{label}: near the footing {100 * f[0]:.0f}% < 0.2°, {100 * f[1]:.0f}% 0.2-1°, "
                     f"{100 * f[2]:.0f}% > 1°", fontsize=7)
        ax.legend(fontsize=6, loc="lower right")
    fig.suptitle("Clump rotations during loading, section through the footing (Fig 15)", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{prefix}_fig15.png", dpi=130)


def slab_contacts(end, sec):
    c = end["contacts"]
    point, fn = c["point"], c["normal_force"]
    keep = (point[:, 1] >= sec[1]) & (point[:, 1] <= sec[2]) & (point[:, 2] > sec[4]) & (fn > 0) & (c["wall"] < 0)
    return c["ends"].reshape(-1, 2, 3)[keep], fn[keep]


def plot_networks(runs, prefix, slab, depth):
    ns = sorted({s["geogrid_layers"] for _, _, s in runs})
    fams = sorted({family(s) for _, _, s in runs})
    panels = {}
    for folder, label, s in runs:
        sec = section(s, slab, depth)
        _, end = load_snapshots(folder, s)
        panels[(s["geogrid_layers"], family(s))] = (label, sec, *slab_contacts(end, sec))
    fmax = max((p[3].max() for p in panels.values() if p[3].size), default=1.0)
    fig, axes = plt.subplots(len(ns), len(fams), figsize=(5.0 * len(fams), 3.4 * len(ns)), squeeze=False)
    for i, n in enumerate(ns):
        for j, fam in enumerate(fams):
            ax = axes[i][j]
            if (n, fam) not in panels:
                ax.set_visible(False)
                continue
            label, sec, ends, fn = panels[(n, fam)]
            ax.add_collection(LineCollection(ends[:, :, [0, 2]], linewidths=0.1 + 3.0 * fn / fmax, colors="k"))
            style(ax, sec, depth)
            ax.set_title(f"{label}: {len(fn)} contacts, max {fn.max() if fn.size else 0:.0f} N, "
                         f"mean {fn.mean() if fn.size else 0:.0f} N", fontsize=7)
    fig.suptitle(f"Contact force networks at the end of loading (Fig 18); widest line {fmax:.0f} N", fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{prefix}_fig18.png", dpi=130)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--slab", type=float, default=0.05)
    p.add_argument("--depth", type=float, default=0.4)
    a, rest = p.parse_known_args()
    prefix, read = read_runs([sys.argv[0]] + rest, __doc__)
    runs = [(folder, label or f"N = {s['geogrid_layers']}, {family(s)}", s) for folder, label, s in read]
    plot_rotations(runs, prefix, a.slab, a.depth)
    plot_networks(runs, prefix, a.slab, a.depth)


if __name__ == "__main__":
    main()
