#!/usr/bin/python3
"""Regression check of `dem run --step-trace` (cases/step_trace.hpp) on a 2-rank run.

usage: check_step_trace.py RUN_DIR RANKS

One file per rank; a row per step of the run, steps in order; a column per stage of the summary's
timer table; each rank's column sums are its stage timers, so their mean over the ranks is the
summary's `avg` (the trace would be wrong if a step were lost or a stage booked twice).
"""
import csv
import math
import sys

from checks import check, finish  # noqa: E402 (tests/regression/checks.py)

run, ranks = sys.argv[1], int(sys.argv[2])
summary = __import__("json").load(open(f"{run}/summary.json"))
timers = summary["timers"]
sums = []
for r in range(ranks):
    with open(f"{run}/step_trace_rank{r}.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cols = [c for c in rows[0] if c != "step"]
    check(sorted(c[:-2] for c in cols) == sorted(timers), f"rank {r}: a column per timer ({len(cols)})")
    steps = [int(x["step"]) for x in rows]
    check(steps == list(range(steps[0], steps[0] + summary["steps"])),
          f"rank {r}: {len(steps)} rows, the steps {steps[0]}..{steps[-1]} in order ({summary['steps']} run)")
    check(all(float(x[c]) >= 0.0 for x in rows for c in cols), f"rank {r}: no negative time")
    sums.append({c[:-2]: sum(float(x[c]) for x in rows) for c in cols})
for name, t in timers.items():
    mean = sum(s[name] for s in sums) / ranks
    check(math.isclose(mean, t["avg"], rel_tol=1e-3, abs_tol=1e-5),
          f"{name}: trace {mean:.6f} s, timers avg {t['avg']:.6f} s")
check(sum(t["avg"] for t in timers.values()) > 0.0, "the timers measured something")
finish("step_trace")
