#!/usr/bin/python3
"""Keeps a finished direct shear run in results/: its summary.json without the per-box curves,
and every 5th curve point in shear_curves.json (what compare_runs.py and the plots read).

usage: save_results.py RUN_DIR OUT_DIR NOTE      (NOTE: how the run was made, stored in the summary)
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    run, out, note = sys.argv[1:]
    try:
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        boxes = summary["report"]["boxes"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"save_results.py: {run}/summary.json: not a finished direct shear run ({e})")
    curves = {"note": "every 5th point of the report curves of summary.json "
                      "(the full run writes one every series_interval steps)"}
    for box in boxes:
        curves[box["lower"]] = {k: box.pop(k)[::5] for k in list(box) if k.startswith("curve_")}
    summary["note"] = note
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(out, "shear_curves.json"), "w") as f:
        json.dump(curves, f)


if __name__ == "__main__":
    main()
