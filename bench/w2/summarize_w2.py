#!/usr/bin/env python3
"""W2 table from bench/work/w2/w2_results.csv (bench/w2/run_w2.sh): per code and ranks, the median
pebble-steps/s per core and clump-steps/s per core (5 pebbles per clump), contacts per pebble, and
the paired ratio dem / LAMMPS (median over rounds of the ratio within a round)."""
import csv
import statistics as st
import sys
from collections import defaultdict

PEBBLES_PER_CLUMP = 5


def main(path):
    rate = defaultdict(dict)  # (code, ranks) -> {round: pebble-steps/s per core}
    contacts = defaultdict(list)
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok" or not r["particle_steps_per_s"]:
                continue
            ranks = int(r["ranks"])
            rate[(r["code"], ranks)][int(r["rep"])] = float(r["particle_steps_per_s"]) / ranks
            if r["contacts_per_particle"]:
                contacts[(r["code"], ranks)].append(float(r["contacts_per_particle"]))
    print("| code | ranks | pebble-steps/s per core | clump-steps/s per core | min-max | contacts/pebble | rounds |")
    print("|---|---|---|---|---|---|---|")
    for key in sorted(rate, key=lambda k: (k[1], k[0])):
        v = list(rate[key].values())
        c = st.median(contacts[key]) if contacts[key] else float("nan")
        print(f"| {key[0]} | {key[1]} | {st.median(v):.3g} | {st.median(v) / PEBBLES_PER_CLUMP:.3g} | "
              f"{min(v):.3g}-{max(v):.3g} | {c:.3f} | {len(v)} |")
    print()
    for ranks in (1, 2):
        d, l = rate.get(("dem", ranks), {}), rate.get(("lammps", ranks), {})
        paired = [d[r] / l[r] for r in d if r in l]
        if paired:
            print(f"dem / LAMMPS on {ranks} rank(s), paired median over {len(paired)} rounds: "
                  f"{st.median(paired):.2f} (range {min(paired):.2f}-{max(paired):.2f})")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench/work/w2/w2_results.csv")
