#!/usr/bin/python3
"""Plots of direct shear runs like the paper's Figs 6 and 7.

usage: plot_direct_shear.py OUT_PREFIX RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Writes OUT_PREFIX_fig6.png (shear stress against shear displacement, one line per normal stress
and run) and OUT_PREFIX_fig7.png (peak and residual shear stress against normal stress, with the
Mohr-Coulomb lines through the origin whose angles are phi_peak_deg and phi_residual_deg).
Each RUN_DIR holds the summary.json of a `dem run` of a direct_shear case.
"""
import os
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from plotting import finish, read_runs  # noqa: E402

PAPER = {"normal": [25, 50, 75], "peak": [36, 67, 102], "phi_peak": 53.0, "phi_residual": 36.0}


def main(argv):
    prefix, read = read_runs(argv, __doc__)
    runs = [(label or s["case"], s["report"]) for _, label, s in read]
    styles = ["-", "--", ":", "-."]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, (label, r) in enumerate(runs):
        for box in r["boxes"]:
            ax.plot(box["curve_slide_mm"], box["curve_shear_stress_kPa"], styles[k % 4], lw=1.0,
                    label=f"{label}, σn = {box['normal_stress_kPa']:g} kPa")
    finish(fig, ax, "shear displacement (mm)", "shear stress τ (kPa)", "Direct shear (paper Fig 6)",
           f"{prefix}_fig6.png")

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    top = max(max(r["normal_stress_kPa"]) for _, r in runs) * 1.1
    for k, (label, r) in enumerate(runs):
        for key, sig, marker, phi in (("peak", "normal_stress_at_peak_kPa", "o", r["phi_peak_deg"]),
                                      ("residual", "residual_normal_stress_kPa", "s", r["phi_residual_deg"])):
            values = r[f"{key}_shear_stress_kPa"]
            x = r.get(sig, r["normal_stress_kPa"])  # summaries before the measured sigma_n: the targets
            line, = ax.plot(x, values, marker, label=f"{label} {key}: φ = {phi:.1f}°")
            ax.plot([0, top], [0, top * math.tan(math.radians(phi))], styles[k % 4], color=line.get_color(), lw=0.8)
    ax.plot(PAPER["normal"], PAPER["peak"], "k^", label=f"paper peak (φ ≈ {PAPER['phi_peak']:g}°)")
    ax.plot([0, top], [0, top * math.tan(math.radians(PAPER["phi_residual"]))], "k:", lw=0.8,
            label=f"paper residual φ ≈ {PAPER['phi_residual']:g}°")
    ax.set_xlim(0, top)
    ax.set_ylim(0, None)
    finish(fig, ax, "normal stress σn (kPa)", "shear stress τ (kPa)", "Mohr-Coulomb envelopes (paper Fig 7)",
           f"{prefix}_fig7.png")


if __name__ == "__main__":
    main(sys.argv)
