#!/bin/bash
# Checkpoint write and read benchmark (issue 6): write and read time and MB/s of dem's parallel
# HDF5 checkpoint for 100k and 1M spheres on 1 and 2 ranks, against the disk's sequential write
# speed (dd with fsync) measured in the same run and folder. Target: dem write >= 0.5 of dd.
#
#   DEM_BIN=/tmp/dem_ckbench REPS=2 bash bench/checkpoint/run_checkpoint_bench.sh
#
# Per repetition: dd (write 4 MiB blocks with conv=fsync, then read back after dropping the page
# cache, buffered and O_DIRECT), then for each size and rank count: `dem run --stop-at-step 1`
# (builds the case, one step, writes checkpoint 1: the write), drop the page cache, `dem run
# --restart latest --stop-at-step 2` (reads checkpoint 1: the read; one step; writes checkpoint
# 2: the write after a restart). One more dd round after the last repetition. Then the h5py
# checks (bench/checkpoint/verify_checkpoints.py: the 1M file reads back, gids sorted, 1-rank and
# 2-rank checkpoints identical) and, with DIAG=1, where the write time goes (1M, 1 rank): the
# phases from strace time stamps, minor page faults against a run without checkpoint, the glibc
# huge-page malloc tunable, the first-touch speed of fresh memory, the HDF5 reads of a restart.
#
# Environment: DEM_BIN (default build/dem; the brief: a copy, e.g. /tmp/dem_ckbench), REPS (2),
# SIZES ("100k 1m"), NPS ("1 2"), WORK (scratch folder for the runs and checkpoints, default
# /tmp/dem_ckbench_work: outside the source tree; same disk as the tree on the project VM),
# DD_COUNT (4 MiB blocks for dd, 110 = 461 MB, about the 1M checkpoint), LOAD_MAX (1.5) and
# LOAD_WAIT (1200 s): wait, checking every minute, until the 1-minute load is <= LOAD_MAX, at most
# LOAD_WAIT seconds, then run anyway; DIAG (1), DIAG_SIZE (1m), KEEP (0: remove the .h5 files at the end).
# Writes bench/checkpoint/results_<date>.csv (one row per measurement), diagnostics_<date>.txt,
# verify_<date>.txt and summary_<date>.md (bench/checkpoint/summarize_checkpoint.py).
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HERE="$ROOT/bench/checkpoint"
WORK=${WORK:-/tmp/dem_ckbench_work}
DEM_BIN=${DEM_BIN:-$ROOT/build/dem}
REPS=${REPS:-2}
SIZES=${SIZES:-"100k 1m"}
NPS=${NPS:-"1 2"}
DD_COUNT=${DD_COUNT:-110}
LOAD_MAX=${LOAD_MAX:-1.5}
LOAD_WAIT=${LOAD_WAIT:-1200}
DIAG=${DIAG:-1}
DIAG_SIZE=${DIAG_SIZE:-1m}
KEEP=${KEEP:-0}
DATE=$(date +%F)
PY=/usr/bin/python3  # Debian python3-h5py
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
CSV="$HERE/results_$DATE.csv"
DIAGF="$HERE/diagnostics_$DATE.txt"
VERIFY="$HERE/verify_$DATE.txt"
SUMMARY="$HERE/summary_$DATE.md"
RUNS="$WORK/runs"
mkdir -p "$WORK/cases" "$RUNS"
$PY "$HERE/make_cases.py" "$WORK/cases" || { echo "make_cases.py failed"; exit 1; }
declare -A BODIES=([100k]=100000 [1m]=1000000)

load1() { cut -d' ' -f1 /proc/loadavg; }

# Drops the page cache; prints "dropped", or "cache" where that is not permitted.
drop_caches() {
  sync
  if { echo 3 > /proc/sys/vm/drop_caches; } 2> /dev/null; then echo dropped; else echo cache; fi
}

# Waits for a quiet machine (the VM is shared with other engineers' tests).
waited=0
while :; do
  load=$(load1)
  awk -v l="$load" -v m="$LOAD_MAX" 'BEGIN { exit !(l <= m) }' && break
  if [ "$waited" -ge "$LOAD_WAIT" ]; then
    echo "load $load still > $LOAD_MAX after ${waited} s of waiting: running anyway"
    break
  fi
  echo "load $load > $LOAD_MAX: waiting ($waited s so far, at most $LOAD_WAIT s)"
  sleep 60
  waited=$((waited + 60))
done
START_LOAD=$(load1)
CACHE_MODE=$(drop_caches)
echo "start: $(date -Is), load $(cat /proc/loadavg), waited $waited s, page cache drop: $CACHE_MODE"

echo "kind,rep,case,bodies,ranks,bytes,seconds,MBps,cache,load1,run_wall_s,peak_rss_kb,minflt" > "$CSV"
row() { echo "$*" >> "$CSV"; }

# dd in the folder the checkpoints go to: sequential write with fsync, then reads after a drop.
dd_round() {  # rep
  local dir="$RUNS/dd_r$1/checkpoints" f bytes s
  mkdir -p "$dir"
  f="$dir/dd_test.bin"
  bytes=$((DD_COUNT * 4194304))
  sync
  s=$(dd if=/dev/zero of="$f" bs=4M count="$DD_COUNT" conv=fsync 2>&1 | awk '/copied/ { print $(NF-3) }')
  row "dd_write,$1,dd,,,$bytes,$s,$(awk -v b=$bytes -v s=$s 'BEGIN { printf "%.1f", b / 1e6 / s }'),,$(load1),,,"
  local mode
  mode=$(drop_caches)
  s=$(dd if="$f" of=/dev/null bs=4M 2>&1 | awk '/copied/ { print $(NF-3) }')
  row "dd_read,$1,dd,,,$bytes,$s,$(awk -v b=$bytes -v s=$s 'BEGIN { printf "%.1f", b / 1e6 / s }'),$mode,$(load1),,,"
  mode=$(drop_caches)
  s=$(dd if="$f" of=/dev/null bs=4M iflag=direct 2>&1 | awk '/copied/ { print $(NF-3) }')
  row "dd_read_direct,$1,dd,,,$bytes,$s,$(awk -v b=$bytes -v s=$s 'BEGIN { printf "%.1f", b / 1e6 / s }'),$mode,$(load1),,,"
  rm -f "$f"
}

# One dem launch under /usr/bin/time: log, then "wall_s peak_rss_kb minflt" in $dir.time.
launch() {  # np log timefile args...
  local np=$1 log=$2 tf=$3
  shift 3
  /usr/bin/time -f "%e %M %R" -o "$tf" mpirun --oversubscribe -np "$np" "$DEM_BIN" run "$@" > "$log" 2>&1
}

# Write (to step 1), drop the page cache, restart (read, one step, write again).
dem_round() {  # rep size np
  local rep=$1 size=$2 np=$3 n=${BODIES[$2]}
  local dir="$RUNS/${size}_np${np}_r${rep}" cfg="$WORK/cases/ckpt_$size.toml"
  rm -rf "$dir"
  mkdir -p "$dir"
  sync
  local l1
  l1=$(load1)
  launch "$np" "$dir/write.log" "$dir/write.time" "$cfg" --out "$dir/out" --stop-at-step 1 ||
      { echo "dem failed: $dir/write.log"; exit 1; }
  local f1="$dir/out/checkpoints/checkpoint_000000000001.h5"
  local b1 s1 t
  b1=$(stat -c %s "$f1")
  s1=$(sed -n 's/.*checkpoint written at step 1 .* MB in \([0-9.]*\) s).*/\1/p' "$dir/write.log")
  read -r -a t < "$dir/write.time"
  row "write,$rep,$size,$n,$np,$b1,$s1,$(awk -v b=$b1 -v s=$s1 'BEGIN { printf "%.1f", b / 1e6 / s }'),,$l1,${t[0]},${t[1]},${t[2]}"
  local mode l2
  mode=$(drop_caches)
  l2=$(load1)
  launch "$np" "$dir/restart.log" "$dir/restart.time" "$cfg" --out "$dir/out" --restart latest \
      --stop-at-step 2 || { echo "dem restart failed: $dir/restart.log"; exit 1; }
  local sr f2 b2 s2
  sr=$(sed -n 's/.*restarted from .* MB read in \([0-9.]*\) s).*/\1/p' "$dir/restart.log")
  f2="$dir/out/checkpoints/checkpoint_000000000002.h5"
  b2=$(stat -c %s "$f2")
  s2=$(sed -n 's/.*checkpoint written at step 2 .* MB in \([0-9.]*\) s).*/\1/p' "$dir/restart.log")
  read -r -a t < "$dir/restart.time"
  row "read,$rep,$size,$n,$np,$b1,$sr,$(awk -v b=$b1 -v s=$sr 'BEGIN { printf "%.1f", b / 1e6 / s }'),$mode,$l2,${t[0]},${t[1]},${t[2]}"
  row "write_after_restart,$rep,$size,$n,$np,$b2,$s2,$(awk -v b=$b2 -v s=$s2 'BEGIN { printf "%.1f", b / 1e6 / s }'),,$l2,${t[0]},${t[1]},${t[2]}"
  echo "r$rep $size np$np: write $s1 s, read $sr s ($mode), write after restart $s2 s, $b1 B; load $l1 / $l2"
}

for rep in $(seq 1 "$REPS"); do
  dd_round "$rep"
  for size in $SIZES; do
    for np in $NPS; do
      dem_round "$rep" "$size" "$np"
    done
  done
done
dd_round $((REPS + 1))
END_LOAD=$(load1)

# h5py: the files read back; 1-rank and 2-rank checkpoints of the same case and step identical.
{
  for size in $SIZES; do
    for step in 000000000001 000000000002; do
      files=()
      for np in $NPS; do files+=("$RUNS/${size}_np${np}_r1/out/checkpoints/checkpoint_$step.h5"); done
      echo "== $size, step ${step##*0}: ${files[*]}"
      $PY "$HERE/verify_checkpoints.py" "${BODIES[$size]}" "${files[@]}"
      echo "exit $?"
    done
  done
} 2>&1 | sed "s|$RUNS/||g" | tee "$VERIFY"

# Where the write time goes (DIAG_SIZE, 1 rank).
if [ "$DIAG" = 1 ]; then
  D="$RUNS/diag"
  rm -rf "$D"
  mkdir -p "$D"
  cfg="$WORK/cases/ckpt_$DIAG_SIZE.toml"
  {
    echo "start_load=$START_LOAD"
    echo "end_load=$END_LOAD"
    echo "waited_s=$waited"
    echo "cache_mode=$CACHE_MODE"
    echo "machine=$(nproc) cores, $(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo), $(. /etc/os-release; echo "$PRETTY_NAME"), $(uname -r), $(awk -F': ' '/model name/ { print $2; exit }' /proc/cpuinfo)"
    echo "filesystem=$(df -hT "$RUNS" | awk 'NR == 2 { print $1 " " $2 ", " $3 " total, " $5 " free" }')"
    # Phases of one write (strace time stamps of a few system calls; nothing else is traced).
    sync
    strace -f -tt -T -e trace=mkdir,openat,pwrite64,fsync,rename -o "$D/write.strace" \
        "$DEM_BIN" run "$cfg" --out "$D/s" --stop-at-step 1 > "$D/strace_write.log" 2>&1
    echo "dem_code_version=$($PY -c 'import h5py, sys; print(h5py.File(sys.argv[1], "r").attrs["code_version"].decode())' "$D/s/checkpoints/checkpoint_000000000001.h5")"
    echo "strace_write_dem_s=$(sed -n 's/.*checkpoint written at step 1 .* MB in \([0-9.]*\) s).*/\1/p' "$D/strace_write.log")"
    $PY "$HERE/summarize_checkpoint.py" strace-write "$D/write.strace"
    # Phases of one read: the HDF5 preads against dem's read time.
    drop_caches > /dev/null
    strace -f -tt -T -e trace=openat,pread64,close -o "$D/read.strace" \
        "$DEM_BIN" run "$cfg" --out "$D/s" --restart latest --stop-at-step 2 > "$D/strace_read.log" 2>&1
    echo "strace_read_dem_s=$(sed -n 's/.*restarted from .* MB read in \([0-9.]*\) s).*/\1/p' "$D/strace_read.log")"
    $PY "$HERE/summarize_checkpoint.py" strace-read "$D/read.strace" checkpoint_000000000001.h5
    # Minor page faults and wall time: the same run without a checkpoint (stage ends at step 1).
    /usr/bin/time -f "%e %M %R" -o "$D/nock.time" "$DEM_BIN" run "$cfg" --out "$D/nock" \
        --set stages.hold.max_steps=1 > "$D/nock.log" 2>&1
    read -r -a t < "$D/nock.time"
    echo "nocheckpoint_wall_s=${t[0]} nocheckpoint_rss_kb=${t[1]} nocheckpoint_minflt=${t[2]}"
    /usr/bin/time -f "%e %M %R" -o "$D/ck.time" "$DEM_BIN" run "$cfg" --out "$D/ck" \
        --stop-at-step 1 > "$D/ck.log" 2>&1
    read -r -a t < "$D/ck.time"
    echo "checkpoint_wall_s=${t[0]} checkpoint_rss_kb=${t[1]} checkpoint_minflt=${t[2]} checkpoint_write_s=$(sed -n 's/.*checkpoint written at step 1 .* MB in \([0-9.]*\) s).*/\1/p' "$D/ck.log")"
    # The same write and read with glibc's transparent-huge-page malloc (2 MiB pages: 512x fewer
    # faults); an environment setting, no code change.
    GLIBC_TUNABLES=glibc.malloc.hugetlb=1 /usr/bin/time -f "%e %M %R" -o "$D/thp.time" \
        "$DEM_BIN" run "$cfg" --out "$D/thp" --stop-at-step 1 > "$D/thp.log" 2>&1
    read -r -a t < "$D/thp.time"
    echo "hugetlb_wall_s=${t[0]} hugetlb_minflt=${t[2]} hugetlb_write_s=$(sed -n 's/.*checkpoint written at step 1 .* MB in \([0-9.]*\) s).*/\1/p' "$D/thp.log")"
    drop_caches > /dev/null
    GLIBC_TUNABLES=glibc.malloc.hugetlb=1 "$DEM_BIN" run "$cfg" --out "$D/thp" --restart latest \
        --stop-at-step 2 > "$D/thp_restart.log" 2>&1
    echo "hugetlb_read_s=$(sed -n 's/.*restarted from .* MB read in \([0-9.]*\) s).*/\1/p' "$D/thp_restart.log") hugetlb_write_after_restart_s=$(sed -n 's/.*checkpoint written at step 2 .* MB in \([0-9.]*\) s).*/\1/p' "$D/thp_restart.log")"
    # Four checkpoints in one process (checkpoint_interval = 1): does every checkpoint pay the
    # page faults of its fresh buffers, and what is left when freed memory is kept and reused
    # (glibc: no mmap for large blocks, no trim) or comes in huge pages?
    for tun in "" glibc.malloc.hugetlb=1 glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=68719476736; do
      rm -rf "$D/rep"
      GLIBC_TUNABLES=$tun /usr/bin/time -f "%e %M %R" -o "$D/rep.time" "$DEM_BIN" run "$cfg" \
          --out "$D/rep" --set output.checkpoint_interval=1 --set output.checkpoint_keep=1 \
          --stop-at-step 4 > "$D/rep.log" 2>&1
      read -r -a t < "$D/rep.time"
      echo "repeated_checkpoints tunables='${tun:-default}' write_s=$(sed -n 's/^checkpoint .*: step [0-9]*, .* MB in \([0-9.]*\) s$/\1/p' "$D/rep.log" | paste -sd/) minflt=${t[2]} rss_kb=${t[1]}"
    done
    rm -rf "$D/rep"
    # First touch of fresh anonymous memory, 4 KiB pages and transparent huge pages.
    if gcc -O2 -o "$D/touch_memory" "$HERE/touch_memory.c" 2> /dev/null; then
      "$D/touch_memory" 512 0
      "$D/touch_memory" 512 1
    fi
    echo "thp=$(cat /sys/kernel/mm/transparent_hugepage/enabled)"
  } 2>&1 | tee "$DIAGF"
fi

$PY "$HERE/summarize_checkpoint.py" summary "$CSV" "$DIAGF" "$VERIFY" | tee "$SUMMARY"
if [ "$KEEP" != 1 ]; then
  find "$RUNS" -name '*.h5' -delete
fi
echo "end: $(date -Is), load $(cat /proc/loadavg)"
