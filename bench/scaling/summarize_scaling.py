#!/usr/bin/env python3
"""Strong/weak scaling table from bench/work/scaling/scaling_results.csv (bench/scaling/run_scaling.sh).

Per code and round: rate = particle-steps/s (all ranks), per core = rate / ranks;
  strong efficiency = rate(100k, 2 ranks) / (2 x rate(100k, 1 rank)),
  weak efficiency   = rate(98,608 on 2 ranks) / (2 x rate(49,304 on 1 rank)),
both per round (the runs of one round are minutes apart), then the median over rounds.
"""
import csv
import statistics as st
import sys
from collections import defaultdict


def main(path):
    rate = defaultdict(dict)  # (code, N, ranks) -> {round: rate}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] == "ok" and r["particle_steps_per_s"]:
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


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench/work/scaling/scaling_results.csv")
