#!/usr/bin/env bash
# The ways a run stops to be continued (DESIGN.md "Checkpoints and cluster jobs"): SIGUSR1 to
# mpirun (which forwards it to the ranks), SIGTERM to a rank, and the --walltime budget. Each
# must write a checkpoint, say so and how to continue, exit 0 without the done marker; the
# restart (on another rank count) must end with the uninterrupted run's state_hash. Checkpoints
# taken every second of wall time (at steps that depend on the machine) must not change it.
# Usage: check_signals.sh DEM
set -euo pipefail
dem=$1
here=$(cd "$(dirname "$0")" && pwd)
config="$here/../../cases/settling_bed/mini.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(--quiet --set stages.pour.max_time=1.0 --set stages.settle.max_time=0.5)
start=$(date +%s.%N)
mpirun -np 1 "$dem" run "$config" --out "$work/reference" "${args[@]}" > "$work/reference.log" 2>&1 ||
  { cat "$work/reference.log"; echo "FAIL: the uninterrupted run"; exit 1; }
# The signals, the budget and the checkpoint interval scale with the uninterrupted run's time, so
# that each lands inside the run on a fast machine as on a slow one.
read -r signal_after budget every < <(/usr/bin/python3 -c "
t = $(date +%s.%N) - $start
print(f'{max(1.0, 0.3 * t):.2f} {max(2.0, 0.4 * t):.2f} {max(0.2, t / 8):.2f}')")
reference=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['state_hash'])" \
            "$work/reference/summary.json")
failures=0

# stopped NAME REASON RESTART_NP: the run in $work/NAME stopped as it should; restart and compare.
stopped() {
  local name=$1 reason=$2 np=$3 rc=$4 log="$work/$1.log"
  if [ "$rc" -ne 0 ] || ! grep -q "because of $reason" "$log" || ! grep -q "restart latest" "$log" ||
     [ -e "$work/$name/done" ]; then
    echo "FAIL $name: exit $rc, expected 0 with a checkpoint 'because of $reason':"; cat "$log"
    failures=$((failures + 1)); return
  fi
  mpirun -np "$np" "$dem" run "$config" --out "$work/$name" "${args[@]}" --restart latest \
      >> "$log" 2>&1 || { echo "FAIL $name: restart"; cat "$log"; failures=$((failures + 1)); return; }
  local hash
  hash=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['state_hash'])" \
         "$work/$name/summary.json")
  if [ "$hash" = "$reference" ]; then
    echo "ok   $name: $(grep -m1 '^dem: checkpoint' "$log" | cut -c1-110)...; restarted on $np rank(s): same state_hash $hash"
  else
    echo "FAIL $name: state_hash $hash after the restart, $reference uninterrupted"; failures=$((failures + 1))
  fi
}

# SIGUSR1 to mpirun with 2 ranks; continue on 1.
mpirun -np 2 "$dem" run "$config" --out "$work/usr1" "${args[@]}" > "$work/usr1.log" 2>&1 &
pid=$!
sleep "$signal_after"
kill -USR1 "$pid"
rc=0; wait "$pid" || rc=$?
stopped usr1 SIGUSR1 1 "$rc"

# SIGTERM to a rank (an MPI singleton); continue on 2.
"$dem" run "$config" --out "$work/term" "${args[@]}" > "$work/term.log" 2>&1 &
pid=$!
sleep "$signal_after"
kill -TERM "$pid"
rc=0; wait "$pid" || rc=$?
stopped term SIGTERM 2 "$rc"

# A wall-time budget (0.4 x the uninterrupted run); continue on 1.
rc=0
mpirun -np 2 "$dem" run "$config" --out "$work/walltime" "${args[@]}" --walltime "$budget" \
    > "$work/walltime.log" 2>&1 || rc=$?
stopped walltime "the --walltime budget" 1 "$rc"
# Checkpoints every 1/8 of the uninterrupted run's time (and none at stage ends) leave the result
# as it is.
mpirun -np 2 "$dem" run "$config" --out "$work/timed" "${args[@]}" --set output.checkpoint_seconds="$every" \
    --set output.checkpoint_keep=1000 --set output.checkpoint_at_stage_end=false > "$work/timed.log" 2>&1 ||
  { echo "FAIL timed: run"; cat "$work/timed.log"; failures=$((failures + 1)); }
written=$(find "$work/timed/checkpoints" -name 'checkpoint_*.h5' | wc -l)
hash=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['state_hash'])" \
       "$work/timed/summary.json")
if [ "$written" -ge 3 ] && [ "$hash" = "$reference" ]; then
  echo "ok   timed: $written checkpoints by output.checkpoint_seconds = $every; same state_hash $hash"
else
  echo "FAIL timed: $written checkpoints, state_hash $hash vs $reference"; failures=$((failures + 1))
fi
[ "$failures" -eq 0 ] || { echo "FAIL: $failures check(s)"; exit 1; }
echo "SIGUSR1, SIGTERM and --walltime each checkpoint, exit 0 and continue bit for bit; timed checkpoints change nothing"
