#!/bin/bash
# Communication model for cluster scale (issue 3): ghosts, halo bytes and messages per step and the
# partition quality of METIS against a regular brick grid, for 1..64 MPI ranks, on a footing-like
# geometry (bench/comm/footing_like.toml: the settled W1 100k bed, 0.30 m deep, plus a sparse cloud
# of spheres at rest up to z = 1.0 m, so the block grid spans a box much taller than the bed).
#
#   bash bench/comm/run_comm.sh                       # the sweep: NPS x METHODS x SEGS, then the tables
#   NPS="2 8" SEGS=200 bash bench/comm/run_comm.sh    # a quick look
#   python3 bench/comm/summarize_comm.py bench/work/comm     # tables again from the runs on disk
#
# The ranks are oversubscribed on a small machine, so nothing here is timed: the figures are the
# counts dem writes into summary.json "halo" (bytes_sent and messages_sent summed over ranks and
# over the whole run; ghosts, owned, neighbours at the last ghost exchange; blocks, edge cut,
# rebalances) and "final" (imbalance = max/mean owned pebbles). Each (method, N) runs twice, with
# a measured segment of SEGS[0] and SEGS[1] steps after the same untimed stage: the difference of
# the two runs is the traffic of the extra steps (ghost updates only when the rebuild counts agree),
# which separates the per-step update traffic from the rebuild traffic (summarize_comm.py).
# One rank has no halo; it runs once (method metis) and stands for both methods.
#
# Environment (all optional):
#   DEM_BIN=build/dem          the dem executable (not rebuilt here)
#   NPS="1 2 4 8 16 32 64"     rank counts
#   METHODS="metis bricks"     decomposition.method values
#   SEGS="200 400"             steps of the measured stage "segment" (two lengths; one is allowed)
#   NSET=100                   steps of the untimed stage "settle"
#   CASE=bench/comm/footing_like.toml
#   BED=                       another bed (LAMMPS data, .gz fine) for bodies.0.file, e.g. the 50k
#                              half bed bench/work/data/bed_w50k.data.gz with BOX_X=0.6
#   BOX_X=1.2                  x of the x_hi wall (walls.2) and of the cloud's region
#   CLOUD_N=1000 CLOUD_TOP=1.0 spheres of the upper cloud (bodies.1) and the top of its region (m)
#   MEM_LIMIT_GB=18            refuse a launch whose predicted peak memory (ranks x the largest
#                              per-rank peak RSS seen so far, every rank builds all bodies) exceeds it
#   RUN_TIMEOUT=1800           seconds per launch
#   FORCE=0                    1: rerun everything; 0: keep a run whose summary.json exists and whose
#                              recorded command line (cmd.txt) and binary are the same (idempotent)
#   WORK=bench/work            scratch root; everything goes to $WORK/comm
#   MPIRUN="mpirun --oversubscribe"   launcher (-np N is appended)
#
# Writes $WORK/comm/runs/<method>_np<N>_seg<S>/{summary.json,log.txt,cmd.txt,time.txt},
# $WORK/comm/sweep.csv (one row per launch: wall seconds, load, status), and through
# summarize_comm.py: comm_runs.csv (every summary figure per launch), comm_table.csv,
# comm_table.md and comm_projection.md. Exit codes: 0 done; 1 a launch failed (named, with the
# tail of its log); 2 bad setup (binary, case, memory guard).
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
DEM_BIN=${DEM_BIN:-build/dem}
NPS=${NPS:-"1 2 4 8 16 32 64"}
METHODS=${METHODS:-"metis bricks"}
SEGS=${SEGS:-"200 400"}
NSET=${NSET:-100}
CASE=${CASE:-bench/comm/footing_like.toml}
BED=${BED:-}
BOX_X=${BOX_X:-1.2}
CLOUD_N=${CLOUD_N:-1000}
CLOUD_TOP=${CLOUD_TOP:-1.0}
MEM_LIMIT_GB=${MEM_LIMIT_GB:-18}
RUN_TIMEOUT=${RUN_TIMEOUT:-1800}
FORCE=${FORCE:-0}
WORK=${WORK:-bench/work}
MPIRUN=${MPIRUN:-"mpirun --oversubscribe"}
OUT="$WORK/comm"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1

die() { echo "run_comm.sh: $*" >&2; exit 2; }
[ -x "$DEM_BIN" ] || die "DEM_BIN=$DEM_BIN is not an executable (build dem first, or set DEM_BIN)"
[ -f "$CASE" ] || die "case $CASE not found"
command -v mpirun >/dev/null || die "mpirun not found (apt-get install -y openmpi-bin)"
command -v python3 >/dev/null || die "python3 not found"
[ -z "$BED" ] || [ -f "$BED" ] || die "BED=$BED not found"
mkdir -p "$OUT/runs" || die "cannot create $OUT/runs"
BIN_ID="$(stat -c '%s %Y' "$DEM_BIN") $(md5sum < "$DEM_BIN" | cut -c1-12)"

# the --set arguments shared by every launch (the geometry knobs)
COMMON=(--quiet --set "stages.settle.max_steps=$NSET"
        --set "walls.2.point=[$BOX_X,0.0,0.0]"
        --set "bodies.1.count=$CLOUD_N"
        --set "bodies.1.region={lo=[0.0,0.0,0.32],hi=[$BOX_X,1.2,$CLOUD_TOP]}")
[ -z "$BED" ] || COMMON+=(--set "bodies.0.file=\"$(cd "$(dirname "$BED")" && pwd)/$(basename "$BED")\"")

SWEEP="$OUT/sweep.csv"
echo "method,np,seg,status,wall_seconds,load1_at_start,peak_rss_kb_total,reused" > "$SWEEP"
rss_per_rank_kb=0     # the largest per-rank peak RSS seen so far (the memory guard's basis)
t_sweep=$(date +%s)

# launch METHOD NP SEG: one run, or reuse an identical finished one
launch() {
  local method=$1 np=$2 seg=$3
  local dir="$OUT/runs/${method}_np${np}_seg${seg}"
  local cmd=($MPIRUN -np "$np" "$DEM_BIN" run "$CASE" --out "$dir" "${COMMON[@]}"
             --set "decomposition.method=\"$method\"" --set "stages.segment.max_steps=$seg")
  local stamp="${cmd[*]} | bin $BIN_ID"
  if [ "$FORCE" != 1 ] && [ -s "$dir/summary.json" ] && [ "$(cat "$dir/cmd.txt" 2>/dev/null)" = "$stamp" ]; then
    echo "== ${method} np=$np seg=$seg: kept (same command and binary; FORCE=1 reruns)"
    note_rss "$dir" "$np"
    echo "$method,$np,$seg,ok,$(cat "$dir/time.txt" 2>/dev/null),,$(rss_of "$dir"),yes" >> "$SWEEP"
    return 0
  fi
  # memory guard: every rank builds the whole body set before the first migration
  if [ "$rss_per_rank_kb" -gt 0 ]; then
    local need_gb
    need_gb=$(awk -v r="$rss_per_rank_kb" -v n="$np" 'BEGIN {printf "%.1f", r * n / 1048576}')
    if awk -v a="$need_gb" -v b="$MEM_LIMIT_GB" 'BEGIN {exit !(a > b)}'; then
      echo "run_comm.sh: ${method} np=$np would need about $need_gb GB (np x $rss_per_rank_kb kB per rank)," \
           "over MEM_LIMIT_GB=$MEM_LIMIT_GB: use fewer ranks or a smaller bed (BED=..., BOX_X=...)" >&2
      exit 2
    fi
  fi
  rm -rf "$dir"; mkdir -p "$dir"
  local load1; load1=$(cut -d' ' -f1 /proc/loadavg)
  echo "== ${method} np=$np seg=$seg  $(date +%T)  load $load1"
  local t0 t1 rc
  t0=$(date +%s.%N)
  timeout "$RUN_TIMEOUT" "${cmd[@]}" > "$dir/log.txt" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  local wall; wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
  echo "$wall" > "$dir/time.txt"
  if [ $rc -ne 0 ] || [ ! -s "$dir/summary.json" ]; then
    echo "$method,$np,$seg,fail_rc$rc,$wall,$load1,,no" >> "$SWEEP"
    echo "run_comm.sh: FAILED: ${method} np=$np seg=$seg (exit $rc$([ $rc = 124 ] && echo ", timeout ${RUN_TIMEOUT} s")," \
         "no summary.json: $([ -s "$dir/summary.json" ] && echo present || echo missing)); command:" >&2
    echo "  ${cmd[*]}" >&2
    echo "--- last lines of $dir/log.txt:" >&2
    tail -n 15 "$dir/log.txt" >&2
    exit 1
  fi
  echo "$stamp" > "$dir/cmd.txt"
  note_rss "$dir" "$np"
  echo "$method,$np,$seg,ok,$wall,$load1,$(rss_of "$dir"),no" >> "$SWEEP"
  echo "   ${wall} s, peak RSS $(( $(rss_of "$dir") / 1024 )) MB over $np ranks"
}
rss_of() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["peak_rss_kb"])' "$1/summary.json"; }
note_rss() {
  local per=$(( $(rss_of "$1") / $2 ))
  [ "$per" -gt "$rss_per_rank_kb" ] && rss_per_rank_kb=$per
  return 0
}

echo "comm sweep: NPS='$NPS' METHODS='$METHODS' SEGS='$SEGS' NSET=$NSET CASE=$CASE BED='${BED:-<case default>}'" \
     "BOX_X=$BOX_X CLOUD_N=$CLOUD_N CLOUD_TOP=$CLOUD_TOP -> $OUT"
for np in $NPS; do
  for method in $METHODS; do
    [ "$np" = 1 ] && [ "$method" != "$(set -- $METHODS; echo $1)" ] && continue   # one rank: no halo, run once
    for seg in $SEGS; do launch "$method" "$np" "$seg"; done
  done
done
echo "sweep: $(( $(date +%s) - t_sweep )) s of wall time this invocation ($(grep -c ',no$' "$SWEEP") launches run," \
     "$(grep -c ',yes$' "$SWEEP") kept); the launches themselves took $(awk -F, 'NR > 1 {s += $5} END {printf "%.0f", s}' "$SWEEP") s" |
  tee "$OUT/sweep_seconds.txt"
python3 "$ROOT/bench/comm/summarize_comm.py" "$OUT" || { echo "run_comm.sh: summarize_comm.py failed" >&2; exit 1; }
