"""Polar plots of contact fabric records (core/fabric.hpp fabric_2d; MODELS.md f.1), like the paper's Fig. 8d-f.

For each record, one row of three polar plots over the x-z plane (theta = atan2(n_z, n_x): 0 along
+x, the shear direction, 90 degrees along +z, up):
  1. the contact normal distribution E(theta), the bins as bars and the second-order fit
     (1/2pi)[1 + a_c cos 2(theta - theta_c)] (eq 7) dashed;
  2. the mean normal force normalised by f0, fn/f0, with 1 + a_n cos 2(theta - theta_n) (eq 9);
  3. the mean tangential force |ft|/f0 (bars coloured by the sign of ft), with
     |a_t sin 2(theta - theta_t)| (eq 10).
A fit whose coefficients are missing, null or NaN is not drawn; without a finite, non-zero f0 the
two force plots are left empty.

    /usr/bin/python3 docs/tools/plot_fabric.py FABRIC.json OUT.png [--dpi 150] [--title TEXT]

FABRIC.json is a list of records, or an object whose key "fabric" is such a list (a single record
object is accepted too). A record:
    {"label": str, "bin_centres_rad": [...], "E": [...], "fn": [...], "ft": [...], "f0": x,
     "a_c": x, "theta_c": x, "a_n": x, "theta_n": x, "a_t": x, "theta_t": x}
with E, fn, ft one value per bin (fn, ft: mean forces of the bin, 0 for an empty bin), angles in
radians. The bins are taken to be equal, of width 2 pi / (number of bins).
"""

import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

COEFFICIENTS = ("a_c", "theta_c", "a_n", "theta_n", "a_t", "theta_t")


def parse_arguments():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("json_file", help="fabric records (a list, or an object with key 'fabric')")
    p.add_argument("png", help="output image")
    p.add_argument("--dpi", type=int, default=150)
    p.add_argument("--title", default=None, help="figure title")
    return p.parse_args()


def finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def load_records(path):
    with open(path) as f:
        data = json.load(f)
    if isinstance(data, dict):
        data = data["fabric"] if "fabric" in data else [data]
    if not isinstance(data, list) or not data:
        raise ValueError("expected a non-empty list of fabric records (or {\"fabric\": [...]})")
    records = []
    for i, r in enumerate(data):
        if not isinstance(r, dict):
            raise ValueError(f"record {i} is not an object")
        name = r.get("label", f"record {i}")
        for key in ("bin_centres_rad", "E", "fn", "ft"):
            if not isinstance(r.get(key), list):
                raise ValueError(f"{name}: '{key}' missing or not a list")
        n = len(r["bin_centres_rad"])
        if n < 3:
            raise ValueError(f"{name}: fewer than 3 bins")
        for key in ("E", "fn", "ft"):
            if len(r[key]) != n:
                raise ValueError(f"{name}: '{key}' has {len(r[key])} values for {n} bins")
        rec = {"label": str(name)}
        for key in ("bin_centres_rad", "E", "fn", "ft"):
            rec[key] = np.array([np.nan if v is None else float(v) for v in r[key]], dtype=float)
        rec["f0"] = r.get("f0")
        for key in COEFFICIENTS:
            rec[key] = r.get(key)
        records.append(rec)
    return records


def fit_line(ax, theta, values, **style):
    ax.plot(theta, values, "--", color="k", linewidth=1.4, **style)


def polar_panel(ax, title):
    ax.set_theta_zero_location("E")
    ax.set_theta_direction(1)
    ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
    ax.set_xticklabels(["0 (+x)", "45", "90 (+z)", "135", "180", "225", "270", "315"], fontsize=7)
    ax.yaxis.set_major_locator(MaxNLocator(4))
    ax.set_rlabel_position(67.5)
    ax.tick_params(axis="y", labelsize=6)
    ax.set_title(title, fontsize=9, pad=14)


def radial_limits(ax, values):
    top = max([v for v in values if math.isfinite(v)] + [0.0])
    ax.set_ylim(0.0, 1.08 * top if top > 0.0 else 1.0)


def no_force(ax):
    ax.text(0.5, 0.5, "no force (f0 = 0 or missing)", transform=ax.transAxes, ha="center",
            va="center", fontsize=8, bbox=dict(facecolor="white", edgecolor="none"))


def coeff_text(rec, a, t):
    if finite(rec[a]) and finite(rec[t]):
        return f"{a} = {rec[a]:.4f}, {t} = {rec[t]:.4f} rad"
    return f"{a}: n/a"


def plot_record(axes, rec):
    centres = rec["bin_centres_rad"]
    width = 2.0 * math.pi / len(centres)
    theta = np.linspace(0.0, 2.0 * math.pi, 721)
    bar = dict(width=width, edgecolor="0.25", linewidth=0.4, align="center")

    # 1. Contact normals, eq 7.
    ax = axes[0]
    polar_panel(ax, f"{rec['label']}: contact normals $E(\\theta)$\n"
                    f"{coeff_text(rec, 'a_c', 'theta_c')}")
    e = np.nan_to_num(rec["E"])
    ax.bar(centres, e, color="#8fb3d9", **bar)
    drawn = list(e)
    if finite(rec["a_c"]) and finite(rec["theta_c"]):
        fit = (1.0 + rec["a_c"] * np.cos(2.0 * (theta - rec["theta_c"]))) / (2 * math.pi)
        fit_line(ax, theta, fit)
        drawn += list(fit)
    radial_limits(ax, drawn)

    f0 = rec["f0"]
    loaded = finite(f0) and f0 != 0.0
    # 2. Mean normal force, eq 9.
    ax = axes[1]
    polar_panel(ax, f"mean normal force $\\bar f_n/\\bar f_0$\n{coeff_text(rec, 'a_n', 'theta_n')}")
    if loaded:
        fn = np.nan_to_num(rec["fn"] / f0)
        ax.bar(centres, fn, color="#e3a66b", **bar)
        drawn = list(fn)
        if finite(rec["a_n"]) and finite(rec["theta_n"]):
            fit = 1.0 + rec["a_n"] * np.cos(2.0 * (theta - rec["theta_n"]))
            fit_line(ax, theta, fit)
            drawn += list(fit)
        radial_limits(ax, drawn)
    else:
        no_force(ax)

    # 3. Mean tangential force, eq 10 (magnitude; bar colour gives the sign of f_t . t_p).
    ax = axes[2]
    polar_panel(ax, f"mean tangential force $|\\bar f_t|/\\bar f_0$\n"
                    f"{coeff_text(rec, 'a_t', 'theta_t')}")
    if loaded:
        ft = np.nan_to_num(rec["ft"] / f0)
        colours = np.where(ft >= 0.0, "#7fbf7f", "#c77f9f")
        ax.bar(centres, np.abs(ft), color=colours, **bar)
        drawn = list(np.abs(ft))
        if finite(rec["a_t"]) and finite(rec["theta_t"]):
            fit = np.abs(rec["a_t"] * np.sin(2.0 * (theta - rec["theta_t"])))
            fit_line(ax, theta, fit)
            drawn += list(fit)
        radial_limits(ax, drawn)
        handles = [plt.Rectangle((0, 0), 1, 1, color="#7fbf7f"),
                   plt.Rectangle((0, 0), 1, 1, color="#c77f9f")]
        ax.legend(handles, ["ft ≥ 0", "ft < 0"], loc="lower left", bbox_to_anchor=(-0.15, -0.2),
                  fontsize=7, frameon=False)
    else:
        no_force(ax)


def main():
    args = parse_arguments()
    try:
        records = load_records(args.json_file)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"plot_fabric.py: {args.json_file}: {e}", file=sys.stderr)
        return 2
    rows = len(records)
    fig, axes = plt.subplots(rows, 3, subplot_kw={"projection": "polar"},
                             figsize=(12.0, 4.3 * rows), squeeze=False)
    for row, rec in zip(axes, records):
        plot_record(row, rec)
    if args.title:
        fig.suptitle(args.title)
        fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.35 / (4.3 * rows)))
    else:
        fig.tight_layout()
    fig.savefig(args.png, dpi=args.dpi)
    print(f"plot_fabric.py: wrote {args.png} ({rows} record{'s' if rows != 1 else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
