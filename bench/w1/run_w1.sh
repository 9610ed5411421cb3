#!/bin/bash
# W1 "dense bed": LAMMPS, LIGGGHTS and our `dem` on the same settled beds, one rank, interleaved.
#
#   bash bench/w1/run_w1.sh                      # REPS=3 rounds of {20k, 100k} x {lammps, liggghts, dem}
#   DEM_BIN=build/cases/dem bash bench/w1/run_w1.sh
#   python3 bench/w1/summarize.py bench/work/w1_results.csv > bench/work/w1_summary.md
#
# Protocol (bench/peers/README.md): each launch reads the settled bed, re-settles untimed (NSET steps:
# 1000 for 20k, 400 for 100k; rebuilds the tangential history), then times NRUN steps with no output
# inside the loop. Timed quantity: the "Loop time" of the timed run (LAMMPS/LIGGGHTS) or
# summary.json timed_seconds (dem). Peak RSS: GNU time %M of the process (bench/peers/common/memwrap.sh),
# the same measure for every code. Repetitions are interleaved round-robin (rep loop outermost) so a
# slow spell of the shared machine hits every code instead of all repetitions of one.
#
# Environment (all optional):
#   REPS=3              repetitions per (code, N)
#   SIZES="20k 100k"    bed sizes
#   CODES="lammps liggghts dem"   dem runs only when DEM_BIN is executable and bench/w1/w1_<N>.toml exists
#   DEM_BIN=            path to our `dem` executable
#   NP=1                MPI ranks per launch (the W1 comparison is on 1 rank)
#   PAIR=0              1: every launch runs twice at once, copies a and b, unbound (both rows are
#                       recorded): what the machine gives two busy processes (bench/scaling)
#   MPIRUN="mpirun -np $NP --allow-run-as-root --oversubscribe"   set MPIRUN= (empty) for bare launches
#   W1_LMP_20K=6000 W1_LMP_100K=1500 W1_LIG_20K=4000 W1_LIG_100K=800 W1_DEM_20K=6000 W1_DEM_100K=1500
#                       timed steps (the peer figures used these; ~10-90 s per segment on the 2-core VM)
#   NSET_20K=1000 NSET_100K=400   untimed re-settle steps
#   WORK=bench/work     scratch root (gitignored); logs go to $WORK/w1/logs, beds to $WORK/data
#   RESULTS=$WORK/w1_results.csv  overwritten by each invocation
set -u
case ${DEM_BIN:-} in ""|/*) ;; *) [ -e "$DEM_BIN" ] && DEM_BIN="$(cd "$(dirname "$DEM_BIN")" && pwd)/$(basename "$DEM_BIN")";; esac
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
PEERS="$ROOT/bench/peers"
WORK="$(mkdir -p "${WORK:-$ROOT/bench/work}" && cd "${WORK:-$ROOT/bench/work}" && pwd)"
abspath() { mkdir -p "$1" && (cd "$1" && pwd); }    # the peers run from their own folder
LOGDIR="$(abspath "${LOGDIR:-$WORK/w1/logs}")" || exit 2
RESULTS="${RESULTS:-$WORK/w1_results.csv}"
RESULTS="$(abspath "$(dirname "$RESULTS")")/$(basename "$RESULTS")" || exit 2
REPS=${REPS:-3}
SIZES=${SIZES:-"20k 100k"}
CODES=${CODES:-"lammps liggghts dem"}
DEM_BIN=${DEM_BIN:-}
NP=${NP:-1}
PAIR=${PAIR:-0}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
MPIRUN=${MPIRUN-"mpirun -np $NP --allow-run-as-root --oversubscribe"}
# Open MPI binds a job's ranks from core 0 on: two concurrent 1-rank jobs would share it
[ "$PAIR" = 1 ] && [ -n "$MPIRUN" ] && MPIRUN="$MPIRUN --bind-to none"
MW="$PEERS/common/memwrap.sh"

W1_LMP_20K=${W1_LMP_20K:-6000}; W1_LMP_100K=${W1_LMP_100K:-1500}
W1_LIG_20K=${W1_LIG_20K:-4000}; W1_LIG_100K=${W1_LIG_100K:-800}
W1_DEM_20K=${W1_DEM_20K:-6000}; W1_DEM_100K=${W1_DEM_100K:-1500}
W2_STEPS=${W2_STEPS:-10000}   # W2 timed steps, LAMMPS and dem
NSET_20K=${NSET_20K:-1000}; NSET_100K=${NSET_100K:-400}

# per-size settings: box sides LX x LY (walls at x = 0, LX, y = 0, LY, floor z = 0, open top).
# w50k / w100k: the weak-scaling beds cut from the 100k bed (bench/scaling/make_weak_beds.py):
# one half (0.6 x 1.2 m) and that half with its mirror image (1.2 x 1.2 m, twice the spheres).
# c4k: the W2 clump bed (4,000 rigid 5-pebble clumps, N counts pebbles; LAMMPS in.w2 with fix
# rigid/small, dem bench/w2/w2_4k.toml; LIGGGHTS cannot read pre-built clumps and is skipped).
size_n()    { case $1 in 20k|c4k) echo 20000;; 100k) echo 100000;; w50k) echo 49304;; w100k) echo 98608;;
                         *) echo "unknown size $1" >&2; exit 2;; esac; }
size_lx()   { case $1 in 20k|c4k) echo 0.535;; 100k|w100k) echo 1.2;; w50k) echo 0.6;; esac; }
size_ly()   { case $1 in 20k|c4k) echo 0.535;; *) echo 1.2;; esac; }
size_nset() { case $1 in 20k|c4k) echo $NSET_20K;; *) echo $NSET_100K;; esac; }
peer_input() { case $1 in c4k) echo in.w2;; *) echo in.w1;; esac; }
size_nrun() {   # size_nrun CODE SIZE (the weak beds take the 100k counts)
  case $1_$2 in
    lammps_20k) echo $W1_LMP_20K;; lammps_c4k|dem_c4k) echo $W2_STEPS;; lammps_*) echo $W1_LMP_100K;;
    liggghts_20k) echo $W1_LIG_20K;; liggghts_*) echo $W1_LIG_100K;;
    dem_20k) echo $W1_DEM_20K;; dem_*) echo $W1_DEM_100K;;
  esac
}
bed_gz() { case $1 in w*) echo "$WORK/data/bed_$1.data.gz";; c4k) echo "$PEERS/data/clumpbed_4k.data.gz";;
                      *) echo "$PEERS/data/bed_$1.data.gz";; esac; }

need() { command -v "$1" >/dev/null || { echo "run_w1.sh: '$1' not found ($2)" >&2; exit 2; }; }
[ -x /usr/bin/time ] || { echo "run_w1.sh: GNU time missing: apt-get install -y time" >&2; exit 2; }
case " $CODES " in *" lammps "*) need lmp "apt-get install -y lammps";; esac
case " $CODES " in *" liggghts "*) need liggghts "apt-get install -y liggghts";; esac
[ -z "$MPIRUN" ] || need mpirun "apt-get install -y openmpi-bin"

mkdir -p "$WORK/data"
for s in $SIZES; do      # the peers read plain data files; unpack once (the weak beds: cut once)
  bed="$WORK/data/bed_$s.data"
  case $s in w*) [ -s "$WORK/data/bed_$s.data.gz" ] || {
      python3 "$ROOT/bench/scaling/make_weak_beds.py" "$PEERS/data/bed_100k.data.gz" "$WORK/data" &&
      gzip -kf "$WORK/data/bed_w50k.data" "$WORK/data/bed_w100k.data"; } || exit 2;; esac
  [ -s "$bed" ] || gzip -dc "$(bed_gz $s)" > "$bed" || exit 2
done

CSV_HEADER="code,N,rep,steps,loop_seconds,particle_steps_per_s,peak_rss_kb,contacts_per_particle,ranks,nset,neigh_builds,neigh_pairs_per_particle,reported_rss_kb,load1,status,log"
echo "$CSV_HEADER" > "$RESULTS"

# peak RSS in kB summed over the ranks' memwrap files (PREFIX.rank*)
sum_rss() { cat "$1".rank* 2>/dev/null | awk '{s += $1; n++} END {if (n) print s}'; }

# csv_row CODE N REP STEPS LOOP RSS CONTACTS NSET BUILDS NEIGH REPORTED_RSS STATUS LOG
# (load1: the 1-minute load average when the launch started; > 1 on 1 rank means something else ran)
csv_row() {
  local rate=""
  if [ -n "$5" ] && [ -n "$4" ]; then rate=$(awk -v n="$2" -v s="$4" -v t="$5" 'BEGIN {if (t > 0) printf "%.6g", n * s / t}'); fi
  echo "$1,$2,$3,$4,$5,$rate,$6,$7,$NP,$8,$9,${10},${11},$LOAD1,${12},${13#"$ROOT"/}" >> "$RESULTS"
  printf '   %-8s N=%-6s rep=%s steps=%-5s loop=%-8s s  p-steps/s=%-10s rss=%s kB contacts=%s [%s]\n' \
    "$1" "$2" "$3" "$4" "$5" "$rate" "$6" "$7" "${12}"
}

# run_peer CODE SIZE REP: one LAMMPS or LIGGGHTS launch of the peer input bench/peers/CODE/in.w1
run_peer() {
  local code=$1 s=$2 r=$3 exe
  local n=$(size_n $s) nset=$(size_nset $s) nrun=$(size_nrun $code $s)
  local tag="${code}_${s}_np${NP}_r${r}${COPY:-}" log="$LOGDIR/${code}_${s}_np${NP}_r${r}${COPY:-}.log"
  case $code in lammps) exe=lmp;; liggghts) exe=liggghts;; esac
  rm -f "$LOGDIR/$tag.mem".rank* "$log"
  LOAD1=$(cut -d' ' -f1 /proc/loadavg)
  echo "== $tag $(date +%T) load $LOAD1"
  (cd "$PEERS/$code" && $MPIRUN bash "$MW" "$LOGDIR/$tag.mem" $exe -in "$(peer_input $s)" -var data "$WORK/data/bed_$s.data" \
      -var L "$(size_lx $s)" -var LX "$(size_lx $s)" -var LY "$(size_ly $s)" -var nset $nset -var nrun $nrun -log "$log" -screen /dev/null) \
      > "$LOGDIR/$tag.out" 2>&1
  local rc=$?
  # the timed segment is the last "Loop time" line (the first one is the re-settle)
  local loop steps atoms contacts builds neigh status=ok
  read -r loop steps atoms < <(grep -E '^Loop time of' "$log" 2>/dev/null | tail -1 |
      sed -E 's/^Loop time of ([0-9.eE+-]+) on [0-9]+ procs for ([0-9]+) steps with ([0-9]+) atoms.*/\1 \2 \3/')
  contacts=$(grep -E '^CONTACTS_PER_(PARTICLE|PEBBLE)' "$log" 2>/dev/null | tail -1 | awk '{printf "%.4f", $2}')
  builds=$(grep -E '^Neighbor list builds' "$log" 2>/dev/null | tail -1 | awk '{print $NF}')
  neigh=$(grep -E '^Ave neighs/atom' "$log" 2>/dev/null | tail -1 | awk '{printf "%.4f", $NF}')
  if [ $rc -ne 0 ] || [ "$(grep -cE '^Loop time of' "$log" 2>/dev/null)" -lt 2 ] || [ "${steps:-}" != "$nrun" ]; then
    status="fail_rc$rc"; loop=""; steps=$nrun
  elif [ "${atoms:-}" != "$n" ]; then
    status="lost_atoms_$atoms"
  fi
  csv_row $code $n $r "$steps" "$loop" "$(sum_rss "$LOGDIR/$tag.mem")" "$contacts" $nset "$builds" "$neigh" "" $status "$log"
}

# ============================================================================================
# HOOK: our code. run_dem SIZE REP runs
#   $DEM_BIN run bench/w1/w1_<SIZE>.toml --out <dir> --set ...
# and reads <dir>/summary.json: timed_steps, timed_seconds, peak_rss_kb (required by this script),
# contacts_per_particle, neigh_builds, neigh_pairs_per_particle (optional). The --set keys below
# are the contract with the config bench/w1/w1_<SIZE>.toml; rename them here (or through the
# DEM_KEY_* variables) if the config schema names them differently. The config itself must fix the
# physics of bench/peers/README.md, section "W1 workload (what dem must match)".
DEM_KEY_BED=${DEM_KEY_BED:-bodies.0.file}                  # path of the LAMMPS data file (.gz is fine)
DEM_KEY_SETTLE=${DEM_KEY_SETTLE:-stages.resettle.max_steps}    # untimed re-settle steps
DEM_KEY_TIMED=${DEM_KEY_TIMED:-stages.timed.max_steps}       # timed steps
DEM_EXTRA_SET=${DEM_EXTRA_SET:-}                      # e.g. "--set output.snapshots=false"
# The weak beds run the 100k config; the half bed moves the x_hi wall (walls.2) to x = 0.6.
dem_toml() { case $1 in w*) echo "$ROOT/bench/w1/w1_100k.toml";; c4k) echo "$ROOT/bench/w2/w2_4k.toml";;
                        *) echo "$ROOT/bench/w1/w1_$1.toml";; esac; }
dem_box_set() { case $1 in w50k) echo "--set walls.2.point=[0.6,0.0,0.0]";; esac; }
dem_available() { [ -n "$DEM_BIN" ] && [ -x "$DEM_BIN" ] && [ -f "$(dem_toml $1)" ]; }
run_dem() {
  local s=$1 r=$2
  local n=$(size_n $s) nset=$(size_nset $s) nrun=$(size_nrun dem $s)
  local tag="dem_${s}_np${NP}_r${r}${COPY:-}" out="$LOGDIR/dem_${s}_np${NP}_r${r}${COPY:-}"
  local log="$out.log"
  rm -rf "$out" "$LOGDIR/$tag.mem".rank*; mkdir -p "$out"
  LOAD1=$(cut -d' ' -f1 /proc/loadavg)
  echo "== $tag $(date +%T) load $LOAD1"
  $MPIRUN bash "$MW" "$LOGDIR/$tag.mem" "$DEM_BIN" run "$(dem_toml $s)" --out "$out" $(dem_box_set $s) \
      --set "$DEM_KEY_BED=\"$(bed_gz $s)\"" --set "$DEM_KEY_SETTLE=$nset" \
      --set "$DEM_KEY_TIMED=$nrun" $DEM_EXTRA_SET > "$log" 2>&1
  local rc=$? status=ok steps loop rep_rss contacts builds neigh
  read -r steps loop rep_rss contacts builds neigh < <(python3 - "$out/summary.json" <<'EOF' 2>/dev/null
import json, sys
try:
    s = json.load(open(sys.argv[1]))
except Exception:
    s = {}
def g(k):
    v = s.get(k)
    return "-" if v is None else str(v)
print(g("timed_steps"), g("timed_seconds"), g("peak_rss_kb"),
      # clumps (more pebbles than bodies) are compared per pebble, as the peers count atoms
      g("contacts_per_pebble") if s.get("pebbles", 0) != s.get("parameters", {}).get("bodies", 0)
      else g("contacts_per_particle"), g("neigh_builds"),
      g("neigh_pairs_per_particle"))
EOF
  )
  for v in steps loop rep_rss contacts builds neigh; do [ "${!v:-}" = "-" ] && printf -v $v ''; done
  if [ $rc -ne 0 ] || [ -z "${loop:-}" ] || [ -z "${steps:-}" ]; then status="fail_rc$rc"; loop=""; fi
  [ -n "${steps:-}" ] || steps=$nrun
  local rss; rss=$(sum_rss "$LOGDIR/$tag.mem"); [ -n "$rss" ] || rss=${rep_rss:-}
  csv_row dem $n $r "$steps" "$loop" "$rss" "${contacts:-}" $nset "${builds:-}" "${neigh:-}" "${rep_rss:-}" $status "$log"
}
# ============================================================================================

# launch FUNCTION ARGS: once, or (PAIR=1) as copies a and b at the same time
launch() {
  if [ "$PAIR" = 1 ]; then COPY=a "$@" & COPY=b "$@"; wait; else COPY= "$@"; fi
}
echo "W1 dense bed: REPS=$REPS SIZES='$SIZES' CODES='$CODES' NP=$NP PAIR=$PAIR DEM_BIN='${DEM_BIN:-<none>}' -> $RESULTS"
for r in $(seq 1 $REPS); do
  for s in $SIZES; do
    for code in $CODES; do
      case $code in
        lammps|liggghts) [ "$code/$s" = liggghts/c4k ] || launch run_peer $code $s $r ;;
        dem) if dem_available $s; then launch run_dem $s $r
             elif [ $r -eq 1 ]; then echo "   (dem skipped for $s: DEM_BIN not executable or bench/w1/w1_$s.toml missing)"; fi ;;
        *) echo "unknown code $code" >&2; exit 2 ;;
      esac
    done
  done
done
echo "results: $RESULTS   (table: python3 bench/w1/summarize.py $RESULTS)"
