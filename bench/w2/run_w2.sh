#!/bin/bash
# W2 "clump bed": 4,000 rigid 5-pebble clumps (bench/peers/data/clumpbed_4k.data.gz) on 1 and 2
# ranks, LAMMPS (fix rigid/small, bench/peers/lammps/in.w2) and dem (bench/w2/w2_4k.toml) on the
# same bed, rounds interleaved; bench/w1/run_w1.sh does each launch (same protocol as W1: untimed
# re-settle of 1000 steps, then W2_STEPS timed steps). LIGGGHTS-PUBLIC cannot read pre-built
# clumps (it pours its own bed), so it is not in this same-bed comparison.
#
#   DEM_BIN=build/dem REPS=3 bash bench/w2/run_w2.sh
# Writes bench/work/w2/w2_results.csv and prints the table (bench/w2/summarize_w2.py).
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
source "$ROOT/bench/common/merge_rounds.sh"
WORK="${WORK:-$ROOT/bench/work}"
OUT="$WORK/w2"
mkdir -p "$OUT"
REPS=${REPS:-3}
export DEM_BIN=${DEM_BIN:-} WORK W2_STEPS=${W2_STEPS:-10000}
rm -f "$OUT"/part_*.csv
for r in $(seq 1 "$REPS"); do
  for np in 1 2; do
    NP=$np SIZES=c4k CODES="lammps dem" REPS=1 RESULTS="$OUT/part_np${np}_r$r.csv" \
        bash "$ROOT/bench/w1/run_w1.sh" || exit $?
  done
done
merge_rounds "$OUT" "$REPS" "$OUT/w2_results.csv"
python3 "$ROOT/bench/w2/summarize_w2.py" "$OUT/w2_results.csv" | tee "$OUT/w2_summary.md"
