#!/usr/bin/env python3
"""Strong/weak scaling table from bench/work/scaling/scaling_results.csv (bench/scaling/run_scaling.sh).

Per code and round: rate = particle-steps/s (all ranks), per core = rate / ranks;
  strong efficiency = rate(100k, 2 ranks) / (2 x rate(100k, 1 rank)),
  weak efficiency   = rate(98,608 on 2 ranks) / (2 x rate(49,304 on 1 rank)),
both per round (the runs of one round are minutes apart), then the median over rounds.
With the pairs table (bench/work/scaling/scaling_pairs.csv, two independent 1-rank runs of the
half bed at the same time), also the machine's capacity for two busy processes,
  capacity = (rate(copy a) + rate(copy b)) / (2 x rate(49,304 on 1 rank alone)),
the ceiling of any 2-rank efficiency here, and each efficiency divided by it; and the slower
copy's rate over the lone one's, the pace of a run in lockstep (it waits for its slower rank).
"""
import csv
import statistics as st
import sys
from collections import defaultdict


def ok_rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["status"] == "ok" and r["particle_steps_per_s"]]


def capacities(path, rate):
    """From the pairs table, per code and round: the capacity (both copies' rates against the lone
    run's) and the slower copy's rate against it: ({code: {round: capacity}}, {code: {round: slower}})."""
    pair = defaultdict(list)  # (code, round) -> rates of the copies
    for r in ok_rows(path):
        pair[(r["code"], int(r["rep"]))].append(float(r["particle_steps_per_s"]))
    capacity, slower = defaultdict(dict), defaultdict(dict)
    for (code, rnd), rates in pair.items():
        alone = rate.get((code, 49304, 1), {}).get(rnd)
        if len(rates) == 2 and alone:
            capacity[code][rnd] = sum(rates) / (2 * alone)
            slower[code][rnd] = min(rates) / alone
    return capacity, slower


def main(path, pairs_path=None):
    rate = defaultdict(dict)  # (code, N, ranks) -> {round: rate}
    for r in ok_rows(path):
        rate[(r["code"], int(r["N"]), int(r["ranks"]))][int(r["rep"])] = float(r["particle_steps_per_s"])
    codes = sorted({k[0] for k in rate}, key=lambda c: ("dem", "lammps", "liggghts").index(c))
    print("| code | N | ranks | particle-steps/s per core (median) | rounds |")
    print("|---|---|---|---|---|")
    for key in sorted(rate, key=lambda k: (codes.index(k[0]), k[2], -k[1])):
        v = list(rate[key].values())
        print(f"| {key[0]} | {key[1]:,} | {key[2]} | {st.median(v) / key[2]:.3g} | {len(v)} |")
    print()
    print("| code | strong efficiency 100k 1->2 | weak efficiency 49k/rank 1->2 | per core at 2 ranks (100k) |")
    print("|---|---|---|---|")
    best_peer = 0.0
    rows = {}
    for c in codes:
        def eff(n1, n2):
            a, b = rate.get((c, n1, 1), {}), rate.get((c, n2, 2), {})
            e = [b[r] / (2 * a[r]) for r in a if r in b]
            return st.median(e) if e else None
        strong, weak = eff(100000, 100000), eff(49304, 98608)
        two = rate.get((c, 100000, 2), {})
        per_core = st.median(two.values()) / 2 if two else None
        rows[c] = (strong, weak, per_core)
        if c != "dem" and per_core:
            best_peer = max(best_peer, per_core)
    f = lambda x, p="%.2f": "-" if x is None else p % x
    for c, (s, w, p) in rows.items():
        print(f"| {c} | {f(s)} | {f(w)} | {f(p, '%.3g')} |")
    if "dem" in rows and rows["dem"][2] and best_peer:
        print(f"\ndem per core at 2 ranks / faster peer's: {rows['dem'][2] / best_peer:.2f}")
    if pairs_path:
        cap, slower = capacities(pairs_path, rate)
        print()
        print("| code | capacity, two busy processes (rounds) | slower copy | strong / capacity "
              "| weak / capacity |")
        print("|---|---|---|---|---|")
        for c in codes:
            if not cap.get(c):
                continue
            def per_round(n1, n2):  # efficiency / capacity, round by round
                a, b = rate.get((c, n1, 1), {}), rate.get((c, n2, 2), {})
                e = [b[r] / (2 * a[r]) / cap[c][r] for r in a if r in b and r in cap[c]]
                return st.median(e) if e else None
            v = ", ".join(f"{x:.2f}" for _, x in sorted(cap[c].items()))
            print(f"| {c} | {st.median(cap[c].values()):.2f} ({v}) | {st.median(slower[c].values()):.2f} "
                  f"| {f(per_round(100000, 100000))} | {f(per_round(49304, 98608))} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench/work/scaling/scaling_results.csv",
         sys.argv[2] if len(sys.argv) > 2 else None)
