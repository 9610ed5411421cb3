#!/usr/bin/python3
"""Stress-strain plot of triaxial runs like the paper's Fig 4 (loading-unloading at 50 kPa).

usage: plot_triaxial.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR holds the summary.json and report_curve.csv of a `dem run` of a triaxial case. The
plot shows the deviator stress q against the axial strain (%) from the start of loading, with
the least-squares line of the unloading branch whose slope is elastic_modulus_MPa.
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_run(folder):
    with open(f"{folder}/summary.json") as f:
        summary = json.load(f)
    with open(f"{folder}/report_curve.csv") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return summary, rows


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for spec in argv[2:]:
        folder, _, label = spec.partition("=")
        summary, rows = read_run(folder)
        report = summary["report"]
        label = label or summary["case"]
        strain = [100.0 * r["axial_strain"] for r in rows]
        q = [r["deviator_kPa"] for r in rows]
        line, = ax.plot(strain, q, "-", lw=1.2, label=f"{label}: E = {report['elastic_modulus_MPa']:.0f} MPa")
        # The unloading branch's fitted line, drawn over that branch.
        unload_stage = report.get("unload_stage", report["load_stage"] + 1)
        unload = [i for i, r in enumerate(rows) if int(r["stage"]) == unload_stage]
        if unload:
            i0 = max(unload[0] - 1, 0)
            e = [strain[i] for i in range(i0, unload[-1] + 1)]
            e_mean = sum(e) / len(e)
            q_mean = sum(q[i] for i in range(i0, unload[-1] + 1)) / len(e)
            slope = report["elastic_modulus_MPa"] * 1e3 / 100.0  # kPa per % strain
            ax.plot([min(e), max(e)], [q_mean + slope * (min(e) - e_mean), q_mean + slope * (max(e) - e_mean)],
                    "--", color=line.get_color(), lw=0.9)
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("deviator stress q = σa − σr (kPa)")
    ax.set_title("Triaxial loading-unloading, σr = 50 kPa (paper Fig 4)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[1], dpi=130)


if __name__ == "__main__":
    main(sys.argv)
