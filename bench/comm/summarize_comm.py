#!/usr/bin/env python3
"""Tables and the parallel-efficiency projection of the communication sweep (bench/comm/run_comm.sh).

  python3 bench/comm/summarize_comm.py bench/work/comm [--rate R] [--rebuild-interval K] ...

Reads DIR/runs/<method>_np<N>_seg<S>/summary.json and writes
  DIR/comm_runs.csv        every figure of every launch
  DIR/comm_table.csv/.md   one row per (method, N): partition quality, ghosts, traffic per step
  DIR/comm_projection.md   efficiency at 64 and 256 ranks (strong: 1M footing box; weak: 50k/rank)
and prints both markdown files.

What is measured (dem's own counters, summary.json "halo" and "final"): blocks, edge cut,
imbalance (max/mean owned pebbles at the end), owned_max, ghosts_max/mean and neighbours_max/mean
(at the last ghost exchange), bytes_sent and messages_sent (sum over ranks, whole run; only
non-empty data messages are counted, not the count messages that precede them), steps, rebuilds.
Per-step traffic of ghost updates: the difference of the runs with the short and the long segment
divided by the extra steps (when both runs have the same number of rebuilds, so the extra steps are
all ghost updates); otherwise 104 B x ghosts (GhostState: 13 doubles a ghost, parallel/mpi_halo.cpp).
Rebuild traffic: what remains of the long run's bytes after its ghost updates, per rebuild.
Everything in the projection beyond these counts is a model, with the assumptions printed.
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import sys

GHOST_STATE_BYTES = 104   # x[3], q[4], v[3], w[3] doubles per ghost per update
BODY_RECORD_BYTES = 192   # a full body at a ghost exchange or migration (185 B padded)


def load_runs(root):
    runs = []
    for path in sorted(glob.glob(os.path.join(root, "runs", "*_np*_seg*", "summary.json"))):
        m = re.match(r"(\w+)_np(\d+)_seg(\d+)$", os.path.basename(os.path.dirname(path)))
        if not m:
            continue
        with open(path) as f:
            s = json.load(f)
        h, fin, t = s.get("halo", {}), s.get("final", {}), s.get("timers", {})
        wall = None
        tp = os.path.join(os.path.dirname(path), "time.txt")
        if os.path.exists(tp):
            with open(tp) as f:
                wall = float(f.read().strip() or "nan")
        runs.append({
            "method": m.group(1), "np": int(m.group(2)), "seg": int(m.group(3)),
            "ranks": s["ranks"], "steps": s["steps"], "rebuilds": s["rebuilds"],
            "bodies": s["parameters"]["bodies"],
            "blocks": h.get("blocks", 1), "edge_cut": h.get("edge_cut", 0),
            "imbalance": fin.get("imbalance", 1.0),
            "imb_before": h.get("last_imbalance_before", 1.0),
            "imb_after": h.get("last_imbalance_after", 1.0),
            "rebalances": h.get("rebalances", 0),
            "owned_max": h.get("owned_max", s["parameters"]["bodies"]),
            "ghosts_max": h.get("ghosts_max", 0.0), "ghosts_mean": h.get("ghosts_mean", 0.0),
            "neigh_max": h.get("neighbours_max", 0.0), "neigh_mean": h.get("neighbours_mean", 0.0),
            "bytes": h.get("bytes_sent", 0), "messages": h.get("messages_sent", 0),
            "peak_rss_kb": s.get("peak_rss_kb", 0),
            "pf_min": t.get("pair_forces", {}).get("min", 0.0),
            "pf_avg": t.get("pair_forces", {}).get("avg", 0.0),
            "pf_max": t.get("pair_forces", {}).get("max", 0.0),
            "state_hash": s.get("state_hash", ""),
            "wall_seconds": wall,
        })
    return runs


def write_csv(path, rows, cols):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([fmt_csv(r.get(c)) for c in cols])


def fmt_csv(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def table_rows(runs):
    """One row per (method, N) from the long and the short run."""
    by = {}
    for r in runs:
        by.setdefault((r["method"], r["np"]), []).append(r)
    methods = sorted({r["method"] for r in runs if r["np"] > 1}, key=lambda m: (m != "metis", m))
    out = []
    for (method, np_), group in by.items():
        group.sort(key=lambda r: r["seg"])
        L, S = group[-1], group[0]
        row = {k: L[k] for k in ("method", "np", "steps", "rebuilds", "bodies", "blocks", "edge_cut",
                                 "imbalance", "imb_before", "imb_after", "rebalances", "owned_max",
                                 "ghosts_max", "ghosts_mean", "neigh_max", "neigh_mean",
                                 "peak_rss_kb", "state_hash")}
        n = np_
        owned_mean = L["bodies"] / n
        row["owned_mean"] = owned_mean
        row["ghost_ratio"] = L["ghosts_mean"] / owned_mean
        row["ghost_ratio_max"] = L["ghosts_max"] / L["owned_max"] if L["owned_max"] else 0.0
        row["bytes_step_rank_all"] = L["bytes"] / L["steps"] / n
        row["msgs_step_rank_all"] = L["messages"] / L["steps"] / n
        model_u = GHOST_STATE_BYTES * L["ghosts_mean"]          # per rank per update
        if L is not S and L["rebuilds"] == S["rebuilds"] and L["steps"] > S["steps"]:
            ds = L["steps"] - S["steps"]
            row["upd_bytes_rank"] = (L["bytes"] - S["bytes"]) / ds / n
            row["upd_msgs_rank"] = (L["messages"] - S["messages"]) / ds / n
            row["upd_source"] = "difference"
        else:
            row["upd_bytes_rank"] = model_u
            row["upd_msgs_rank"] = None
            row["upd_source"] = "104 B x ghosts"
        row["upd_bytes_model"] = model_u
        row["upd_bytes_rank_max_recv"] = GHOST_STATE_BYTES * L["ghosts_max"]
        updates = L["steps"] - L["rebuilds"]
        rebuild_total = L["bytes"] - updates * row["upd_bytes_rank"] * n
        row["rebuild_bytes_rank"] = rebuild_total / L["rebuilds"] / n if L["rebuilds"] else 0.0
        if row["upd_msgs_rank"] is not None:
            rm = L["messages"] - updates * row["upd_msgs_rank"] * n
            row["rebuild_msgs_rank"] = rm / L["rebuilds"] / n if L["rebuilds"] else 0.0
        else:
            row["rebuild_msgs_rank"] = None
        row["pf_min_over_avg"] = L["pf_min"] / L["pf_avg"] if L["pf_avg"] > 0 else None
        out.append(row)
    # a run of one rank stands for every method
    singles = [r for r in out if r["np"] == 1]
    for s1 in singles:
        for m in methods:
            if m != s1["method"]:
                c = dict(s1)
                c["method"] = m
                out.append(c)
    out.sort(key=lambda r: ((r["method"] != "metis", r["method"]), r["np"]))
    return out


def f(v, spec):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return format(v, spec)


def table_md(rows):
    lines = [
        "| method | N | blocks | edge cut | imbalance (max/mean pebbles) | rebalances (last before→after) "
        "| owned max | owned mean | ghosts max | ghosts mean | ghosts/owned (mean; max/max) "
        "| neighbours max / mean | update B/step/rank mean (max recv) | update msgs/step/rank "
        "| rebuild kB/rank/rebuild | all B/step/rank | all msgs/step/rank | rebuilds / steps "
        "| pair_forces min/avg |",
        "|" + "---|" * 19,
    ]
    for r in rows:
        reb = "-" if r["np"] == 1 or r["method"] != "metis" else (
            f"{r['rebalances']}" + (f" ({r['imb_before']:.3f}→{r['imb_after']:.3f})" if r["rebalances"] else ""))
        lines.append(
            f"| {r['method']} | {r['np']} | {r['blocks'] if r['np'] > 1 else '-'} "
            f"| {r['edge_cut'] if r['np'] > 1 else '-'} | {r['imbalance']:.3f} | {reb} "
            f"| {r['owned_max']:.0f} | {r['owned_mean']:.0f} | {r['ghosts_max']:.0f} | {r['ghosts_mean']:.0f} "
            f"| {r['ghost_ratio']:.3f}; {r['ghost_ratio_max']:.3f} "
            f"| {r['neigh_max']:.0f} / {r['neigh_mean']:.2f} "
            f"| {f(r['upd_bytes_rank'] / 1e3, '.1f')} kB ({f(r['upd_bytes_rank_max_recv'] / 1e3, '.1f')} kB) "
            f"| {f(r['upd_msgs_rank'], '.2f')} "
            f"| {f(r['rebuild_bytes_rank'] / 1e3, '.1f')} "
            f"| {f(r['bytes_step_rank_all'] / 1e3, '.1f')} kB | {f(r['msgs_step_rank_all'], '.2f')} "
            f"| {r['rebuilds']} / {r['steps']} | {f(r['pf_min_over_avg'], '.2f')} |")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# projection

def rate_from_results(path):
    """The dem W1 100k one-rank median rate of bench/RESULTS.md (particle-steps/s/core)."""
    try:
        with open(path) as fh:
            for line in fh:
                m = re.match(r"\|\s*dem\s*\|\s*100,000\s*\|\s*\d+\s*\|\s*\d+\s*\|\s*([0-9.]+e[0-9+]+)\s*\|", line)
                if m:
                    return float(m.group(1))
    except OSError:
        pass
    return None


def log2ceil(p):
    return math.ceil(math.log2(p)) if p > 1 else 0


def project(rows, a):
    metis = {r["np"]: r for r in rows if r["method"] == "metis" and r["np"] > 1}
    bricks = {r["np"]: r for r in rows if r["method"] == "bricks" and r["np"] > 1}
    if not metis:
        return "(no multi-rank metis runs: no projection)\n"
    ref_np = max(metis)
    ref = metis[ref_np]
    # surface/volume trend: ghosts = c * owned^(2/3), c from the largest METIS run
    c_mean = ref["ghosts_mean"] / ref["owned_mean"] ** (2 / 3)
    max_over_mean = ref["ghosts_max"] / ref["ghosts_mean"] if ref["ghosts_mean"] else 1.0
    trend = ", ".join(f"N={n}: {metis[n]['ghosts_mean'] / metis[n]['owned_mean'] ** (2 / 3):.2f}"
                      for n in sorted(metis))
    # interior cube of owned bodies, all six faces shared (upper bound of the ghost shell)
    vol_per_body = 4 / 3 * math.pi * a.radius ** 3 / a.solid_fraction

    def cube_ghosts(owned):
        edge = (owned * vol_per_body) ** (1 / 3)
        return ((edge + 2 * a.reach) ** 3 - edge ** 3) / vol_per_body

    nets = [("InfiniBand-class", a.ib_latency, a.ib_bandwidth), ("10 GbE", a.eth_latency, a.eth_bandwidth)]
    coll_per_step = a.coll_per_step + a.measure_allreduces / a.measure_interval
    coll_opt = coll_per_step - 1  # the displacement max and the fault flag in one MPI_Allreduce
    # rebuild traffic per rebuild over one update, measured (migration + histories + full records)
    reb_ratio = ref["rebuild_bytes_rank"] / ref["upd_bytes_rank"] if ref["upd_bytes_rank"] else 2.0
    out = []
    out.append("Inputs (measured unless marked *model*):\n")
    out.append(f"- per-core speed r = {a.rate:.3g} particle-steps/s/core ({a.rate_source}); "
               f"compute per step per rank = owned / r.")
    out.append(f"- ghosts per rank: c x owned^(2/3) with c = ghosts_mean / owned_mean^(2/3) of the METIS run on "
               f"N = {ref_np} (c = {c_mean:.2f}; the trend over N: {trend}); the slowest rank has "
               f"ghosts_max/ghosts_mean = {max_over_mean:.2f} times that (measured at N = {ref_np}). "
               f"*Model* upper bound: an interior cube of owned bodies with all six faces shared and a ghost "
               f"shell one reach ({a.reach * 1e3:.2f} mm) thick at solid fraction {a.solid_fraction}.")
    out.append(f"- neighbours per rank: {ref['neigh_max']:.0f} (max at N = {ref_np}, METIS); 26 for the interior cube.")
    out.append(f"- messages per ghost update per rank: neighbours (the data, MPI_Neighbor_alltoallv; the "
               f"counts are known from the last rebuild's exchange and not sent, parallel/mpi_halo.cpp). "
               f"Bytes per update: {GHOST_STATE_BYTES} B x ghosts of the slowest rank.")
    out.append(f"- *model* collectives per step: {a.coll_per_step:g} MPI_Allreduce of one value (the exact global "
               f"max of the displacement, the fault flag) + {a.measure_allreduces:g} reductions of the measures "
               f"(exact sums + scalars) every {a.measure_interval:g} steps (a stop_ratio check) = "
               f"{coll_per_step:.2f} a step, each ceil(log2 P) x latency. Wall reactions are not reduced "
               f"every step (no servo wall yet); with a servo add one more.")
    out.append(f"- *model* rebuild: every {a.rebuild_interval:g} steps (assumed for a loaded footing; the settled "
               f"bed of the sweep rebuilt every ~{a.measured_interval:.0f} steps counting the two forced at the "
               f"stage starts), {reb_ratio:.2f} x the update bytes (measured at N = {ref_np}: full records, "
               f"migration, histories) + "
               f"4 exchanges (8 x neighbours messages) + an MPI_Allreduce of 8 B x blocks (the rebalance "
               f"check, 100 blocks per rank: it grows with P).")
    out.append("- efficiency E = T_comp / (T_comp x imbalance + T_comm); the imbalance is the measured max/mean "
               f"owned pebbles at N = {ref_np} (METIS {ref['imbalance']:.3f}"
               + (f", bricks {bricks[max(bricks)]['imbalance']:.3f}" if bricks else "") +
               "), *assumed* the same at 256 ranks. E_g also counts the duplicated pair work on ghosts "
               f"(*model*: T_comp x (1 + {a.ghost_work:g} x ghosts/owned); the pairs across a rank boundary are "
               "computed on both sides). Latencies are added as if serial (conservative: the neighbour "
               "messages of one exchange overlap in practice). E_opt: E with the two per-step MPI_Allreduce "
               "fused into one (*model*, not in dem).\n")

    def comm_time(p, owned, ghosts_max, neigh, lat, bw, opt=False):
        t_halo = neigh * lat + GHOST_STATE_BYTES * ghosts_max / bw
        t_coll = (coll_opt if opt else coll_per_step) * log2ceil(p) * lat
        blocks = 100 * p
        t_reb = (reb_ratio * GHOST_STATE_BYTES * ghosts_max / bw + 8 * neigh * lat
                 + 2 * log2ceil(p) * lat + 2 * 8 * blocks / bw) / a.rebuild_interval
        return t_halo, t_coll, t_reb

    hdr = ("| case | P | owned/rank | ghosts max (model) | neighbours | network | T_comp µs | T_halo µs "
           "| T_coll µs | T_rebuild µs | comm/compute | E (METIS imb.) | E_g | E_opt | E (bricks imb.) |")
    out.append(hdr)
    out.append("|" + "---|" * 15)
    cases = []
    for p in (64, 256):
        cases.append(("strong, 1M footing box", p, 1e6 / p))
    for p in (64, 256):
        cases.append(("weak, 50k/rank", p, 50000.0))
    cases.append((f"measured sweep geometry ({ref['bodies'] / 1e3:.0f}k)", ref_np, ref["owned_mean"]))
    imb_m = ref["imbalance"]
    imb_b = bricks[max(bricks)]["imbalance"] if bricks else None
    for name, p, owned in cases:
        for variant in ("measured c", "interior cube"):
            if variant == "measured c":
                g_mean = c_mean * owned ** (2 / 3)
                g_max = g_mean * max_over_mean
                neigh = ref["neigh_max"]
            else:
                if name.startswith("measured"):
                    continue
                g_max = g_mean = cube_ghosts(owned)
                neigh = 26
            for net, lat, bw in nets:
                t_comp = owned / a.rate
                t_halo, t_coll, t_reb = comm_time(p, owned, g_max, neigh, lat, bw)
                t_comm = t_halo + t_coll + t_reb
                e = t_comp / (t_comp * imb_m + t_comm)
                e_g = t_comp / (t_comp * (1 + a.ghost_work * g_mean / owned) * imb_m + t_comm)
                e_b = t_comp / (t_comp * imb_b + t_comm) if imb_b and name.startswith("strong") else None
                e_o = t_comp / (t_comp * imb_m + sum(comm_time(p, owned, g_max, neigh, lat, bw, opt=True)))
                out.append(
                    f"| {name} ({variant}) | {p} | {owned:,.0f} | {g_max:,.0f} | {neigh:.0f} | {net} "
                    f"| {t_comp * 1e6:,.0f} | {t_halo * 1e6:,.1f} | {t_coll * 1e6:,.1f} | {t_reb * 1e6:,.1f} "
                    f"| {t_comm / t_comp:.3f} | {e:.2f} | {e_g:.2f} | {e_o:.2f} | {f(e_b, '.2f')} |")
    out.append("")
    out.append(f"Networks (*assumed*): InfiniBand-class {a.ib_latency * 1e6:g} µs, {a.ib_bandwidth / 1e9:g} GB/s; "
               f"10 GbE {a.eth_latency * 1e6:g} µs, {a.eth_bandwidth / 1e9:g} GB/s. The bricks column applies the "
               f"bricks imbalance measured on the footing-like geometry (empty upper ranks); for the weak case of "
               f"a uniform dense bed bricks would balance and are left out.")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root", help="the sweep folder (bench/work/comm)")
    ap.add_argument("--results-md", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                         "..", "RESULTS.md"))
    ap.add_argument("--rate", type=float, default=None, help="particle-steps/s/core (default: bench/RESULTS.md)")
    ap.add_argument("--ib-latency", type=float, default=2e-6)
    ap.add_argument("--ib-bandwidth", type=float, default=10e9)
    ap.add_argument("--eth-latency", type=float, default=20e-6)
    ap.add_argument("--eth-bandwidth", type=float, default=1e9)
    ap.add_argument("--coll-per-step", type=float, default=2.0)
    ap.add_argument("--measure-allreduces", type=float, default=8.0)
    ap.add_argument("--measure-interval", type=float, default=10.0)
    ap.add_argument("--rebuild-interval", type=float, default=100.0)
    ap.add_argument("--ghost-work", type=float, default=0.3,
                    help="fraction of a body's cost that a ghost adds (duplicated pairs)")
    ap.add_argument("--radius", type=float, default=0.0085)
    ap.add_argument("--reach", type=float, default=2 * 0.0085 + 0.00425)
    ap.add_argument("--solid-fraction", type=float, default=0.63)
    a = ap.parse_args()

    runs = load_runs(a.root)
    if not runs:
        sys.exit(f"summarize_comm.py: no runs under {a.root}/runs")
    cols = list(runs[0].keys())
    write_csv(os.path.join(a.root, "comm_runs.csv"), sorted(runs, key=lambda r: (r["method"], r["np"], r["seg"])), cols)
    rows = table_rows(runs)
    tcols = ["method", "np", "blocks", "edge_cut", "imbalance", "rebalances", "imb_before", "imb_after",
             "owned_max", "owned_mean", "ghosts_max", "ghosts_mean", "ghost_ratio", "ghost_ratio_max",
             "neigh_max", "neigh_mean", "upd_bytes_rank", "upd_bytes_model", "upd_bytes_rank_max_recv",
             "upd_msgs_rank", "upd_source", "rebuild_bytes_rank", "rebuild_msgs_rank", "bytes_step_rank_all",
             "msgs_step_rank_all", "rebuilds", "steps", "pf_min_over_avg", "peak_rss_kb", "bodies", "state_hash"]
    write_csv(os.path.join(a.root, "comm_table.csv"), rows, tcols)

    if a.rate is None:
        a.rate = rate_from_results(a.results_md)
        a.rate_source = "bench/RESULTS.md, W1 100k, dem, 1 rank, median"
        if a.rate is None:
            a.rate, a.rate_source = 2.95e6, "default; bench/RESULTS.md not parsed"
    else:
        a.rate_source = "--rate"
    multi = [r for r in rows if r["np"] > 1 and r["method"] == "metis"]
    a.measured_interval = (sum(r["steps"] for r in multi) / sum(r["rebuilds"] for r in multi)) if multi else float("nan")

    hashes = {r["state_hash"] for r in runs if r["seg"] == max(x["seg"] for x in runs)}
    sweep_s = ""
    sp = os.path.join(a.root, "sweep_seconds.txt")
    if os.path.exists(sp):
        with open(sp) as fh:
            sweep_s = fh.read().strip()
    md = ["# Communication sweep: table (bench/comm/run_comm.sh)", "",
          f"{len(runs)} launches; bodies {runs[0]['bodies']}; state_hash of the long runs: "
          f"{', '.join(sorted(hashes))} ("
          f"{'one hash for every rank count and method' if len(hashes) == 1 else 'DIFFERENT hashes: the results depend on the decomposition'}). "
          f"{sweep_s}", "",
          "Per-rank traffic: 'update' = one ghost update (every step without a rebuild), from the difference of "
          "the two segment lengths (or 104 B x ghosts); max recv = 104 B x ghosts_max (bytes the busiest rank "
          "receives per update); 'all' = whole run (incl. rebuilds) / steps / ranks. Messages: non-empty data "
          "messages only (the count messages, one per neighbour per exchange, are not counted by dem). "
          "pair_forces min/avg: timer of the least loaded rank over the mean (near 0: a rank with almost nothing).",
          "", table_md(rows), ""]
    with open(os.path.join(a.root, "comm_table.md"), "w") as fh:
        fh.write("\n".join(md))
    proj = "# Projection of parallel efficiency (bench/comm/summarize_comm.py)\n\n" + project(rows, a)
    with open(os.path.join(a.root, "comm_projection.md"), "w") as fh:
        fh.write(proj)
    print("\n".join(md))
    print(proj)


if __name__ == "__main__":
    main()
