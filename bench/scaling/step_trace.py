#!/usr/bin/env python3
"""Where the ranks of a run lose time: reads the per-step stage times of `dem run --step-trace`
(OUT/step_trace_rank<R>.csv, one file per rank) and prints, per rank, the step time and the
compute time (every stage but the collectives) as median and percentiles, the steps whose compute
took more than 1.5x its median (bursts: the host took the vCPU) and the seconds they cost, and the
waits; for two or more ranks, the time lost to lockstep: per step the slowest rank's compute minus
the mean one's.

usage: step_trace.py RUN_DIR [FIRST_STEP]   (steps before FIRST_STEP are left out, e.g. a re-settle)
"""
import csv
import glob
import statistics as st
import sys

WAITS = ("rebuild_check_s", "ghost_update_s", "fault_check_s", "wall_reduce_s")


def read(path, first):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if int(r["step"]) >= first]
    return {int(r["step"]): {k: float(v) for k, v in r.items() if k != "step"} for r in rows}


def pct(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(p / 100 * len(v)))]


def main():
    run = sys.argv[1]
    first = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    files = sorted(glob.glob(f"{run}/step_trace_rank*.csv"), key=lambda p: int(p.rsplit("rank", 1)[1][:-4]))
    if not files:
        sys.exit(f"step_trace.py: no step_trace_rank*.csv in {run} (run dem with --step-trace)")
    ranks = [read(p, first) for p in files]
    steps = sorted(set.intersection(*(set(r) for r in ranks)))
    print(f"{run}: {len(files)} rank(s), {len(steps)} steps from {steps[0]} to {steps[-1]}")
    print("| rank | step s (sum) | compute s (sum) | compute ms median / p90 / p99 | bursts > 1.5x median | "
          "their excess s | pair_forces s | waits s (" + ", ".join(w[:-2] for w in WAITS) + ") |")
    print("|---|---|---|---|---|---|---|---|")
    compute = []
    for k, r in enumerate(ranks):
        c = [sum(v for name, v in r[s].items() if name not in WAITS) for s in steps]
        compute.append(c)
        med = st.median(c)
        bursts = [x for x in c if x > 1.5 * med]
        total = sum(sum(r[s].values()) for s in steps)
        waits = [sum(r[s].get(w, 0.0) for s in steps) for w in WAITS]
        print(f"| {k} | {total:.2f} | {sum(c):.2f} | {1e3 * med:.2f} / {1e3 * pct(c, 90):.2f} / {1e3 * pct(c, 99):.2f} | "
              f"{len(bursts)} | {sum(x - med for x in bursts):.2f} | {sum(r[s]['pair_forces_s'] for s in steps):.2f} | "
              + ", ".join(f"{w:.2f}" for w in waits) + " |")
    if len(ranks) > 1:
        per_step = list(zip(*compute))
        lost = sum(max(c) - st.mean(c) for c in per_step)
        slowest = [max(range(len(c)), key=lambda k: c[k]) for c in per_step]
        share = ", ".join(f"rank {k} {slowest.count(k) / len(slowest):.2f}" for k in range(len(ranks)))
        print(f"lockstep: the slowest rank's compute minus the mean, summed over steps: {lost:.2f} s "
              f"(of {sum(max(c) for c in per_step):.2f} s of slowest compute); slowest in a step: {share}")


if __name__ == "__main__":
    main()
