#!/bin/bash
# The rebalance's weights side by side: CONFIG (default: the shipped footing) on RANKS ranks
# (default 2) with [decomposition] balance = "pebbles" and = "work", interleaved, REPS rounds
# (default 2). One row per run in bench/work/balance/compare.csv: weights, round, wall seconds,
# rebalances, last imbalance after, the state hash (must be the same for every run).
#   bash bench/balance/compare.sh [CONFIG]
# Run nothing else on the machine meanwhile. Env: DEM_BIN (default build/dem), RANKS, REPS.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
config=${1:-cases/footing/default.toml}
dem=${DEM_BIN:-build/dem} ranks=${RANKS:-2} reps=${REPS:-2}
work=bench/work/balance
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
csv="$work/compare.csv"
echo "weights,round,ranks,wall_seconds,rebalances,imbalance_after,state_hash,load1" > "$csv"
for round in $(seq 1 "$reps"); do
  for weights in pebbles work; do
    out="$work/compare_${weights}_$round"
    rm -rf "$out"
    load=$(cut -d' ' -f1 /proc/loadavg)
    mpirun -np "$ranks" "$dem" run "$config" --out "$out" --set "decomposition.balance=\"$weights\"" \
      > "$out.log" 2>&1 || { tail -n 20 "$out.log" >&2; exit 1; }
    /usr/bin/python3 - "$out/summary.json" "$weights" "$round" "$ranks" "$load" >> "$csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); h = s["halo"]
print(",".join([sys.argv[2], sys.argv[3], sys.argv[4], f'{s["wall_seconds"]:.1f}', str(h["rebalances"]),
                f'{h["last_imbalance_after"]:.3f}', str(s["state_hash"]), sys.argv[5]]))
PY
    tail -n 1 "$csv"
  done
done
