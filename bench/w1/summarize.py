#!/usr/bin/env python3
"""Turn bench/work/w1_results.csv (written by bench/w1/run_w1.sh) into a markdown table.

usage: summarize.py [RESULTS.csv]      (default bench/work/w1_results.csv), prints markdown to stdout

Per (code, N, ranks), over the rows with status "ok":
  * median particle-steps/s per core (N * timed steps / loop seconds / ranks) and its min-max;
  * peak RSS (GNU time, summed over ranks; median over reps) and bytes per particle (RSS / N, so it
    includes the fixed footprint: Open MPI, libraries), plus the marginal bytes per particle
    (RSS_100k - RSS_20k) / 80,000 under the table;
  * "vs faster peer": median rate divided by the faster peer's median rate at the same N and ranks;
  * "paired": the median over rounds of (rate / faster peer's rate in the same round): the machine is
    noisy, and the runs of one round ran minutes apart, so this ratio is the one to quote.
"""
import csv
import statistics as st
import sys
from collections import defaultdict

PEERS = ("lammps", "liggghts")


def load(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok" or not r["particle_steps_per_s"]:
                continue
            r["N"] = int(r["N"])
            r["ranks"] = int(r["ranks"] or 1)
            r["rep"] = int(r["rep"])
            r["rate"] = float(r["particle_steps_per_s"]) / r["ranks"]
            r["rss"] = float(r["peak_rss_kb"]) if r["peak_rss_kb"] else None
            r["contacts"] = float(r["contacts_per_particle"]) if r["contacts_per_particle"] else None
            rows.append(r)
    return rows


def fmt(x, f="%.3g"):
    return "-" if x is None else f % x


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "bench/work/w1_results.csv"
    rows = load(path)
    groups = defaultdict(list)
    for r in rows:
        groups[(r["code"], r["N"], r["ranks"])].append(r)
    med = {k: st.median(r["rate"] for r in v) for k, v in groups.items()}
    by_round = {(r["code"], r["N"], r["ranks"], r["rep"]): r["rate"] for r in rows}

    def faster_peer(n, ranks):
        cands = [(med[(p, n, ranks)], p) for p in PEERS if (p, n, ranks) in med]
        return max(cands) if cands else (None, None)

    order = {c: i for i, c in enumerate(("dem",) + PEERS)}
    keys = sorted(groups, key=lambda k: (k[1], k[2], order.get(k[0], 9), k[0]))
    print("W1 dense bed, from `%s` (rates are particle-steps/s per core; medians over the rounds)\n" % path)
    print("| code | N | ranks | timed steps | reps | median p-steps/s/core | min-max | peak RSS MB |"
          " B/particle | contacts/particle | vs faster peer | paired vs faster peer |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rss_med = {}
    for k in keys:
        code, n, ranks = k
        g = groups[k]
        rates = [r["rate"] for r in g]
        rss = [r["rss"] for r in g if r["rss"] is not None]
        rss_med[k] = st.median(rss) if rss else None
        contacts = [r["contacts"] for r in g if r["contacts"] is not None]
        best, best_code = faster_peer(n, ranks)
        ratio = med[k] / best if best else None
        paired = []
        for r in g:
            peer_rates = [by_round[(p, n, ranks, r["rep"])] for p in PEERS
                          if (p, n, ranks, r["rep"]) in by_round]
            if peer_rates:
                paired.append(r["rate"] / max(peer_rates))
        steps = sorted({r["steps"] for r in g})
        print("| %s | %d | %d | %s | %d | %.3g | %.3g-%.3g | %s | %s | %s | %s | %s |" % (
            code, n, ranks, "/".join(steps), len(g), med[k], min(rates), max(rates),
            fmt(rss_med[k] / 1024 if rss_med[k] else None, "%.0f"),
            fmt(rss_med[k] * 1024 / n if rss_med[k] else None, "%.0f"),
            fmt(st.median(contacts) if contacts else None, "%.2f"),
            "%s (%s)" % (fmt(ratio, "%.2f"), best_code) if ratio else "-",
            fmt(st.median(paired) if paired else None, "%.2f")))
    lines = []
    for code in sorted({k[0] for k in keys}):
        for ranks in sorted({k[2] for k in keys}):
            a, b = rss_med.get((code, 20000, ranks)), rss_med.get((code, 100000, ranks))
            if a and b:
                lines.append("- %s, %d rank(s): %.0f B/particle" % (code, ranks, (b - a) * 1024 / 80000))
    if lines:
        print("\nMarginal memory: (RSS_100k - RSS_20k) / 80,000 particles")
        print("\n".join(lines))


if __name__ == "__main__":
    main()
