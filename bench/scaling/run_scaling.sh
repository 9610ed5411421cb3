#!/bin/bash
# Strong and weak scaling, 1 -> 2 ranks, of dem, LAMMPS and LIGGGHTS on the W1 dense bed, in one run:
#   strong: the 100k bed on 1 and on 2 ranks;
#   weak:   49,304 spheres per rank: the half bed (bed_w50k, 0.6 x 1.2 m) on 1 rank, the half and
#           its mirror image (bed_w100k, 1.2 x 1.2 m) on 2 ranks (bench/scaling/make_weak_beds.py).
#   pair:   two independent 1-rank runs of the half bed at the same time (PAIR=1 of run_w1.sh): what
#           the machine gives two busy processes that never wait for each other, the ceiling of
#           any 2-rank run (this VM's host takes ~100 ms slices from a vCPU when both are busy;
#           bench/scaling/stall_probe.sh measures that without any DEM code).
# Each round runs all of them (bench/w1/run_w1.sh, the same protocol and timed segments as W1),
# rounds interleaved so a slow spell of the machine hits every code; then
# bench/scaling/summarize_scaling.py prints per-core rates and parallel efficiencies.
#
#   DEM_BIN=build/dem REPS=2 bash bench/scaling/run_scaling.sh
# Environment: REPS (2), DEM_BIN (required for dem), WORK (bench/work), SCALING (both; weak or
# strong runs only that half, e.g. to repeat the weak rounds in a quiet spell), CODES (run_w1.sh's),
# and the W1_* step counts of run_w1.sh (defaults here: 1000 timed steps for dem and LAMMPS, 600 for
# LIGGGHTS).
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
source "$ROOT/bench/common/merge_rounds.sh"
WORK="${WORK:-$ROOT/bench/work}"
OUT="$WORK/scaling"
mkdir -p "$OUT"
REPS=${REPS:-2}
export W1_LMP_100K=${W1_LMP_100K:-1000} W1_LIG_100K=${W1_LIG_100K:-600} W1_DEM_100K=${W1_DEM_100K:-1000}
export DEM_BIN=${DEM_BIN:-} WORK
case ${SCALING:=both} in
  both) one="100k w50k" two="100k w100k" ;;
  weak) one="w50k" two="w100k" ;;
  strong) one="100k" two="100k" ;;
  *) echo "run_scaling.sh: SCALING=$SCALING: expected both, weak or strong" >&2; exit 2 ;;
esac
rm -f "$OUT"/part_*.csv
for r in $(seq 1 "$REPS"); do
  NP=1 SIZES="$one" REPS=1 RESULTS="$OUT/part_np1_r$r.csv" bash "$ROOT/bench/w1/run_w1.sh" || exit $?
  NP=2 SIZES="$two" REPS=1 RESULTS="$OUT/part_np2_r$r.csv" bash "$ROOT/bench/w1/run_w1.sh" || exit $?
  [ "$SCALING" = strong ] || NP=1 PAIR=1 SIZES="w50k" REPS=1 RESULTS="$OUT/part_pair_r$r.csv" bash "$ROOT/bench/w1/run_w1.sh" || exit $?
done
merge_rounds "$OUT" "$REPS" "$OUT/scaling_results.csv"
pairs=()
if [ "$SCALING" != strong ]; then
  merge_rounds "$OUT" "$REPS" "$OUT/scaling_pairs.csv" pair
  pairs=("$OUT/scaling_pairs.csv")
fi
python3 "$ROOT/bench/scaling/summarize_scaling.py" "$OUT/scaling_results.csv" "${pairs[@]}" |
    tee "$OUT/scaling_summary.md"
