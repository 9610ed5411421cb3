#!/usr/bin/env bash
# Crash safety of checkpoints (DESIGN.md invariants 3 and 5): a run is killed with SIGKILL at
# random moments KILLS times (every fourth time just while a checkpoint is being written, caught
# by its .partial file), each time continued from the newest complete checkpoint (`--restart
# latest`, alternating 1 and 2 ranks), and must end with the uninterrupted run's state_hash and
# series.csv. A restart that fails, a `latest` that names an incomplete file or a final hash that
# differs fails the check. Usage: check_crash_safety.sh DEM [KILLS=20] [SEED=1]
set -euo pipefail
dem_src=$1; kills=${2:-20}; seed=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
config="$here/../../cases/settling_bed/mini.toml"
work=$(mktemp -d)
trap 'pkill -9 -f "$work/dem run" 2>/dev/null || true; rm -rf "$work"' EXIT
dem="$work/dem"  # a private copy: pkill -f matches only this test's processes
cp "$dem_src" "$dem"
args=(--quiet --set stages.pour.max_time=1.0 --set stages.settle.max_time=0.5
      --set output.checkpoint_interval=500 --set output.snapshot_interval=5000)
RANDOM=$seed

start=$(date +%s.%N)
mpirun -np 1 "$dem" run "$config" --out "$work/reference" "${args[@]}" > "$work/reference.log" 2>&1 ||
  { cat "$work/reference.log"; echo "FAIL: the uninterrupted run"; exit 1; }
reference_seconds=$(/usr/bin/python3 -c "print(f'{$(date +%s.%N) - $start:.2f}')")
# A random kill lands 0.1-1.0 x (reference time / KILLS) after start-up, so the killed runs
# together compute at most ~3/4 of the case on any machine, fast or slow, and it cannot end
# before the last kill (a fixed window did, on a faster CI machine).
window_ms=$(/usr/bin/python3 -c "print(max(100, round(1000 * $reference_seconds / $kills)))")
# The random kills count from the end of dem's start-up (MPI init can take seconds on a VM):
# measured once, as the time `dem --help` takes.
t0=$(date +%s.%N); "$dem" --help > /dev/null 2>&1 || true
startup=$(/usr/bin/python3 -c "print(f'{max(0.0, $(date +%s.%N) - $t0):.3f}')")
out="$work/crashed"
during_write=0; killed=0
for i in $(seq 1 "$kills"); do
  np=$(( i % 2 + 1 ))
  restart=()
  [ -f "$out/checkpoints/latest" ] && restart=(--restart latest)
  # One rank runs as an MPI singleton (no mpirun), so $! is the rank itself and the kill lands
  # at once; two ranks run under mpirun, killed with pkill.
  launcher=()
  [ "$np" -eq 2 ] && launcher=(mpirun -np 2)
  touch "$work/launched"
  setsid "${launcher[@]}" "$dem" run "$config" --out "$out" "${args[@]}" "${restart[@]}" \
      >> "$work/crashed.log" 2>&1 &
  pid=$!
  how="at random"
  if [ $(( i % 4 )) -eq 0 ]; then  # wait for a checkpoint write to begin, then kill at once
    how="during a checkpoint write"
    give_up=$(( SECONDS + 20 ))
    while [ "$SECONDS" -lt "$give_up" ]; do
      compgen -G "$out/checkpoints/*.partial" > /dev/null && break
      kill -0 "$pid" 2>/dev/null || break
    done
  else
    sleep "$startup"
    delay_ms=$(( window_ms / 10 + RANDOM % (window_ms * 9 / 10) ))
    sleep "$(( delay_ms / 1000 )).$(printf '%03d' $(( delay_ms % 1000 )))"
  fi
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid" || { tail -20 "$work/crashed.log"; echo "FAIL: run $i exited on its own with an error"; exit 1; }
    [ -f "$out/done" ] && { echo "FAIL: the case finished after $killed kills: make it longer"; exit 1; }
    continue
  fi
  kill -9 "$pid" 2>/dev/null || true
  pkill -9 -f "$dem run" || true  # the ranks under mpirun
  wait "$pid" 2>/dev/null || true
  killed=$((killed + 1))
  # A kill inside a write leaves its .partial behind (the next write removes it).
  partial=""
  [ -n "$(find "$out/checkpoints" -name '*.partial' -newer "$work/launched" 2>/dev/null)" ] &&
    partial=", in a write: its .partial is left"
  [ -n "$partial" ] && during_write=$((during_write + 1))
  latest=none
  if [ -f "$out/checkpoints/latest" ]; then
    latest=$(cat "$out/checkpoints/latest")
    "$dem" info "$out/checkpoints/$latest" > "$work/info.log" 2>&1 &&
      grep -q ", complete, " "$work/info.log" ||
      { cat "$work/info.log"; echo "FAIL: latest names a checkpoint that is not complete"; exit 1; }
  fi
  echo "kill $killed (np $np, $how$partial): latest = $latest"
done
mpirun -np 2 "$dem" run "$config" --out "$out" "${args[@]}" --restart latest >> "$work/crashed.log" 2>&1 ||
  { tail -20 "$work/crashed.log"; echo "FAIL: the final restart"; exit 1; }
# output.checkpoint_keep (default 2): only the newest two stay; no .partial survives a publish.
kept=$(find "$out/checkpoints" -name 'checkpoint_*.h5' | wc -l)
stale=$(find "$out/checkpoints" -name '*.partial' | wc -l)
[ "$kept" -eq 2 ] && [ "$stale" -eq 0 ] ||
  { ls -l "$out/checkpoints"; echo "FAIL: $kept checkpoints kept (expected 2), $stale .partial left"; exit 1; }
/usr/bin/python3 - "$work" "$killed" "$during_write" "$kills" "$reference_seconds" <<'PY'
import json, sys
work, killed, during, wanted, seconds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
ref = json.load(open(f"{work}/reference/summary.json"))
got = json.load(open(f"{work}/crashed/summary.json"))
def series(name):
    rows = [l.rstrip("\n").split(",") for l in open(f"{work}/{name}/series.csv")]
    k = rows[0].index("imbalance")
    return [r[:k] + r[k + 1:] for r in rows]
same = ref["state_hash"] == got["state_hash"] and series("reference") == series("crashed")
print(f"{killed} kills ({during} while a checkpoint was being written), {got['jobs']} jobs; "
      f"state_hash {got['state_hash']} vs uninterrupted {ref['state_hash']} ({seconds} s): "
      f"{'same' if same else 'DIFFERENT'}; series.csv {'same' if series('reference') == series('crashed') else 'DIFFERENT'}")
if killed < wanted or during == 0:
    sys.exit(f"FAIL: {killed} of {wanted} kills, {during} during a write")
sys.exit(0 if same else "FAIL: the crashed and restarted run differs from the uninterrupted one")
PY
