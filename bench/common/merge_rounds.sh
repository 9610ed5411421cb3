# Sourced by the campaign drivers (bench/scaling, bench/w2), which launch bench/w1/run_w1.sh once
# per round and rank count into DIR/part_np<NP>_r<ROUND>.csv (each with rep = 1).
# merge_rounds DIR REPS OUT.csv: one table of all of them, the rep column set to the round.
merge_rounds() {
  local dir=$1 reps=$2 out=$3 r np
  {
    head -1 "$dir/part_np1_r1.csv"
    for r in $(seq 1 "$reps"); do
      for np in 1 2; do
        tail -n +2 "$dir/part_np${np}_r$r.csv" | awk -F, -v OFS=, -v r="$r" '{$3 = r; print}'
      done
    done
  } > "$out"
}
