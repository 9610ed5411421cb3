# Sourced by the campaign drivers (bench/scaling, bench/w2), which launch bench/w1/run_w1.sh once
# per round and rank count into DIR/part_np<NP>_r<ROUND>.csv (each with rep = 1).
# merge_rounds DIR REPS OUT.csv [PARTS]: one table of all of them, the rep column set to the round;
# PARTS names the launches of a round (default "np1 np2": DIR/part_<PART>_r<ROUND>.csv).
merge_rounds() {
  local dir=$1 reps=$2 out=$3 parts=${4:-"np1 np2"} r part first
  first=${parts%% *}
  {
    head -1 "$dir/part_${first}_r1.csv"
    for r in $(seq 1 "$reps"); do
      for part in $parts; do
        tail -n +2 "$dir/part_${part}_r$r.csv" | awk -F, -v OFS=, -v r="$r" '{$3 = r; print}'
      done
    done
  } > "$out"
}
