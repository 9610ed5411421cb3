#!/usr/bin/python3
"""Contact force network of a slice of a run, like the paper's Fig 8a-c (direct shear).

usage: plot_force_network.py OUT.png SNAPSHOT.h5[=LABEL] [SNAPSHOT.h5[=LABEL] ...]
           --box XLO XHI YLO YHI ZLO ZHI [--slab Y0 HALF_WIDTH] [--wall-contacts]

For each snapshot (a pebbles_<step>.h5 of a dem run, docs/OUTPUTS.md), the pebble-pebble
contacts whose contact point lies in the box and within HALF_WIDTH of the plane y = Y0 are drawn
in the x-z plane as lines between the two pebble centres, their width proportional to the normal
force (the widest line is the largest force over all panels), one panel per snapshot. The title
gives the largest normal force of the slice.
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
import numpy as np  # noqa: E402


def slice_contacts(path, box, slab, wall_contacts):
    with h5py.File(path, "r") as f:
        ends = f["/contacts/ends"][...].reshape(-1, 2, 3)
        fn = f["/contacts/normal_force"][...]
        point = f["/contacts/point"][...]
        wall = f["/contacts/wall"][...]
        time = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
    keep = np.all((point >= box[0::2]) & (point <= box[1::2]), axis=1) & (fn > 0)
    if not wall_contacts:
        keep &= wall < 0
    if slab:
        keep &= np.abs(point[:, 1] - slab[0]) <= slab[1]
    return ends[keep], fn[keep], time


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("png")
    p.add_argument("snapshots", nargs="+")
    p.add_argument("--box", type=float, nargs=6, required=True)
    p.add_argument("--slab", type=float, nargs=2)
    p.add_argument("--wall-contacts", action="store_true")
    a = p.parse_args()
    panels = []
    for spec in a.snapshots:
        path, _, label = spec.partition("=")
        try:
            panels.append((label or path, *slice_contacts(path, np.array(a.box), a.slab, a.wall_contacts)))
        except (OSError, KeyError) as e:
            sys.exit(f"plot_force_network.py: {path}: {e}")
    fmax = max((fn.max() for _, _, fn, _ in panels if fn.size), default=1.0)
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 3.2 * len(panels)), squeeze=False)
    for ax, (label, ends, fn, time) in zip(axes[:, 0], panels):
        segments = ends[:, :, [0, 2]] * 1e3
        ax.add_collection(LineCollection(segments, linewidths=0.2 + 4.0 * fn / fmax, colors="k"))
        ax.set_xlim(a.box[0] * 1e3, a.box[1] * 1e3)
        ax.set_ylim(a.box[4] * 1e3, a.box[5] * 1e3)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_title(f"{label}: {len(fn)} contacts, max normal force {fn.max() if fn.size else 0:.0f} N")
    fig.tight_layout()
    fig.savefig(a.png, dpi=130)
    print(f"plot_force_network.py: wrote {a.png}")


if __name__ == "__main__":
    main()
