#!/usr/bin/python3
"""Regression check of the footing mini case (cases/footing/mini.toml).

usage: check_footing.py RUN_DIR

Checks that would fail if the layering (bodies inserted at stages, platens switched on and off),
the footing loading or the footing report were wrong, and a regression band around the recorded
load-settlement response (cases/footing/REPORT.md).
"""
import csv
import json
import os
import sys

# mini.toml: the largest footing pressure over the 24 mm. The coarse bed is noisy: five
# realizations (the sums taken in other orders, 2026-12-17 to 2026-12-20; the first before the
# sheet's mend) gave 0.385, 0.472, 0.238, 0.572 and 0.353 MPa. The band holds them all, with room, and fails a
# footing that does not load the bed or a pressure off by a factor of three.
PRESSURE_RANGE_MPA = (0.15, 0.9)

from checks import check, finish  # noqa: E402 (tests/regression/checks.py)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/footing"))
from footing_runs import clump_rotations_deg, load_snapshots  # noqa: E402


run = sys.argv[1]
s = json.load(open(f"{run}/summary.json"))
ends = {st["name"]: st["end_reason"] for st in s["stages"]}
check(s["report"]["kind"] == "footing", "report kind footing")
check(ends["approach"] == "stop_wall_stress", f"the footing approach stops on contact ({ends['approach']})")
check(all(ends[f"fill_{i}"] == "max_time" for i in (1, 2, 3)), "every layer pressed to its height")
# The relaxations are quenched (velocities zeroed every step): each ends with the bed at rest.
relax = [st["final"]["rms_speed"] for st in s["stages"] if st["name"].startswith("relax_")]
check(len(relax) == 3 and all(v == 0.0 for v in relax), f"every relaxation ends at rest (rms speeds {relax})")

# Every layer and the sheet entered the run: bodies = 3 layers + the geogrid particles.
rows = list(csv.DictReader(open(f"{run}/series.csv")))
check(s["final"]["bodies"] == 1623, f"all 3 layers and the sheet are in the run ({s['final']['bodies']} bodies)")
nan_sheet = [r for r in rows if r["sheet_1_z"] == "nan"]
check(len(nan_sheet) > 0 and rows[-1]["sheet_1_z"] != "nan",
      "the sheet is absent (NaN centre) before its stage and present after")

# The platens: each pressed its layer and went; the footing is the only loaded wall at the end.
final = {w["name"]: w for w in s["walls"]}
check(final["platen_1"]["normal_force"] == 0.0 and final["top"]["normal_force"] == 0.0,
      "inactive platens carry nothing at the end")
weight = final["floor"]["normal_force"]
check(weight > 0.0, f"the floor carries the bed ({weight:.1f} N)")

# The layers are stacked: the sheet lies between the soil's floor and its surface.
sheet_z = float(rows[-1]["sheet_1_z"])
footing_z = final["footing"]["origin"][2]
check(0.05 < sheet_z < footing_z, f"the sheet (z {sheet_z:.4f} m) lies inside the bed, below the footing ({footing_z:.4f} m)")

# The footing curve: rising pressure with settlement, reported consistently.
p, d = s["pressure_MPa"], s["settlement_mm"]
check(len(p) == len(d) and len(p) >= 20, f"the curve has {len(p)} points")
check(d[0] == 0.0 and all(b >= a - 1e-9 for a, b in zip(d, d[1:])), "settlement starts at 0 and never decreases")
check(23.5 < d[-1] < 25.5, f"loaded to the stage's 25 mm less the ramp's 1 mm ({d[-1]:.2f} mm)")
check(max(p) == s["max_pressure_MPa"] and p[-1] > 10 * p[0], "pressure rises from first contact")
csv_rows = list(csv.DictReader(open(f"{run}/report_curve.csv")))
check(len(csv_rows) == len(p), "report_curve.csv holds the curve")
check(set(s["settlement_at_MPa"]) == {"1", "2", "4", "5", "6"}, "settlement_at_MPa keys")

# Geogrid and rotations against the state as loading began.
disp, strain = s["geogrid_max_displacement_mm"], s["geogrid_max_strain"]
check(len(disp) == 1 and 0.0 < disp[0] < d[-1] + 5.0,
      f"the sheet moves down under the footing, not more than it ({disp[0]:.2f} mm vs {d[-1]:.2f} mm)")
check(len(strain) == 1 and 0.0 < strain[0] < 0.1, f"largest sheet bond strain {strain[0]:.4f} in (0, 0.1)")
f = s["rotation_class_fraction"]
check(abs(sum(f) - 1.0) < 1e-12 and sum(s["rotation_class_count"]) > 200, f"rotation classes {f} sum to 1")
# The same classes from the snapshots, by another route: each clump's turn fitted to its pebble
# centres (Kabsch; the plot scripts' footing_runs.py) instead of the report's quaternions. In
# the mini the near-footing selection holds every clump.
start, end = load_snapshots(run, s)
_, _, angle = clump_rotations_deg(start, end)
edges = [0.0] + s["rotation_class_limits_deg"] + [1e9]
counts = [int(((angle >= a) & (angle < b)).sum()) for a, b in zip(edges, edges[1:])]
near_edge = int(sum((abs(angle - x) < 1e-4).sum() for x in s["rotation_class_limits_deg"]))
check(sum(abs(a - b) for a, b in zip(counts, s["rotation_class_count"])) <= near_edge,
      f"rotation classes from the pebbles {counts} = the report's {s['rotation_class_count']}")

check(PRESSURE_RANGE_MPA[0] < s["max_pressure_MPa"] < PRESSURE_RANGE_MPA[1],
      f"peak pressure {s['max_pressure_MPa']:.3f} MPa within {PRESSURE_RANGE_MPA} MPa")
finish("footing")
