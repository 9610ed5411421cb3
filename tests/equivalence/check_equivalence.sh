#!/usr/bin/env bash
# DESIGN.md invariants 2 and 3: the same case on different rank counts and partitions, or stopped
# at a checkpoint and restarted (on the same or another rank count), gives the same state_hash,
# the same results in summary.json and the same series.csv (but for the rank-dependent imbalance
# column). Usage:
#   check_equivalence.sh DEM CASE.toml CONFIG CONFIG ... -- [--set ...]
# CONFIG: "NP" or "NP:slabs:AXIS" (a forced slab partition), "NP:time" (METIS re-partitioning on
# measured time at nearly every rebuild; fails if it never did), or "NP1>NP2@K": run on NP1 ranks to
# global step K (--stop-at-step: checkpoint and exit), then continue with --restart latest on
# NP2 ranks. The first configuration is the reference.
set -euo pipefail
dem=$1; config=$2; shift 2
configs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do configs+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # run TAG LABEL NP ARGS...: one dem run into $work/TAG, its log appended to TAG.log
  local tag=$1 label=$2 np=$3; shift 3
  mpirun --oversubscribe -np "$np" "$dem" run "$config" --out "$work/$tag" --quiet "$@" \
      >> "$work/$tag.log" 2>&1 || { echo "FAIL: run $label"; cat "$work/$tag.log"; exit 1; }
}
for c in "${configs[@]}"; do
  tag=$(echo "$c" | tr ':>@' '___')
  case "$c" in
    *">"*"@"*)
      np1=${c%%>*}; rest=${c#*>}; np2=${rest%%@*}; at=${rest#*@}
      run "$tag" "$c (to step $at)" "$np1" --stop-at-step "$at" "$@"
      grep -q "^dem: checkpoint written at step $at " "$work/$tag.log" && [ ! -e "$work/$tag/done" ] ||
        { echo "FAIL: $c did not stop at a checkpoint at step $at"; cat "$work/$tag.log"; exit 1; }
      run "$tag" "$c (restart)" "$np2" --restart latest "$@" ;;
    *:time)  # re-partition on measured time at nearly every rebuild (timing noise fires it)
      run "$tag" "$c" "${c%%:*}" "$@" --set decomposition.time_rebalance_threshold=1.0001 \
          --set decomposition.time_rebalance_window=0.001
      python3 -c "import json, sys; h = json.load(open(sys.argv[1]))['halo']; \
sys.exit(0 if h['time_rebalances'] > 0 else 'FAIL: $c made no rebalance on time')" \
          "$work/$tag/summary.json" ;;
    *:slabs:*)
      run "$tag" "$c" "${c%%:*}" "$@" --set decomposition.method='"slabs"' \
          --set "decomposition.slab_axis=\"${c##*:}\"" ;;
    *) run "$tag" "$c" "$c" "$@" ;;
  esac
done
python3 - "$work" "${configs[@]}" <<'PY'
import json, sys
work, configs = sys.argv[1], sys.argv[2:]
def tag(c):
    return c.replace(':', '_').replace('>', '_').replace('@', '_')
def load(c):
    return json.load(open(f"{work}/{tag(c)}/summary.json"))
def series(c):  # series.csv without the imbalance column (max/mean work per rank)
    rows = [line.rstrip("\n").split(",") for line in open(f"{work}/{tag(c)}/series.csv")]
    drop = rows[0].index("imbalance")
    return [r[:drop] + r[drop + 1:] for r in rows]
def results(s):
    # What may differ: timings, memory, the rank count itself, halo traffic and work imbalance,
    # and the items the ranks held (pairs and bonds across two ranks count on both; a restart
    # counts from its own start).
    drop = {"wall_seconds", "timers", "peak_rss_kb", "timed_seconds", "bodies_steps_per_second",
            "ranks", "halo", "jobs", "work_items"}
    # Measures: the imbalance, and the neighbour-list size (a restart builds its first lists
    # with twice the skin, core::rebuild_for_restart, until the next rebuild) may differ.
    def measures(m):
        return {k: v for k, v in m.items() if k not in ("imbalance", "candidate_pairs")} if m else m
    r = {k: v for k, v in s.items() if k not in drop}
    r["final"] = measures(r.get("final"))
    r["stages"] = [{k: (measures(v) if k == "final" else v) for k, v in st.items() if k != "wall_seconds"}
                   for st in s["stages"]]
    return r
ref = load(configs[0])
ok = True
for c in configs:
    s = load(c)
    same = (s["state_hash"] == ref["state_hash"] and results(s) == results(ref) and
            series(c) == series(configs[0]))
    print(f"{c:>12}: ranks {s['ranks']} state_hash {s['state_hash']} steps {s['steps']} "
          f"contacts {s['final']['contacts']} {'same' if same else 'DIFFERENT'}")
    if not same:  # say where
        a, b = results(s), results(ref)
        keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        print(f"{'':>14}summary keys that differ: {keys}")
        if series(c) != series(configs[0]):
            print(f"{'':>14}series.csv differs")
    ok &= same
if "bonds" in ref:  # a bonded case must break bonds, or the check says nothing about breakage
    b = ref["bonds"]
    print(f"bonds: {b['intact']} intact, {b['broken_tension']} broken in tension, {b['broken_shear']} in shear")
    if b["broken_tension"] + b["broken_shear"] == 0:
        sys.exit("FAIL: no bond broke in the reference run")
if ref["steps"] < 100 or ref["final"]["contacts"] == 0:
    sys.exit("FAIL: the reference run is too short or has no contacts; the check would be empty")
sys.exit(0 if ok else "FAIL: results differ between rank counts or partitions")
PY
