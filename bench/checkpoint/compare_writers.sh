#!/bin/bash
# Checkpoint write of two (or more) dem binaries, interleaved launch by launch so that both see
# the same machine load (the VM is shared): for each round, rank count and binary, one
# `dem run --stop-at-step 1` of the benchmark case; prints the write time, MB/s, the launch's
# peak RSS and minor page faults (/usr/bin/time: these do not depend on the load).
#   SIZE=1m NPS="1 2" ROUNDS=2 bash bench/checkpoint/compare_writers.sh OLD_DEM NEW_DEM
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
WORK=${WORK:-/tmp/dem_ckcompare_work}
SIZE=${SIZE:-1m}; NPS=${NPS:-"1 2"}; ROUNDS=${ROUNDS:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
mkdir -p "$WORK/cases"
/usr/bin/python3 "$HERE/make_cases.py" "$WORK/cases" || exit 1
cfg="$WORK/cases/ckpt_$SIZE.toml"
for round in $(seq 1 "$ROUNDS"); do
  for np in $NPS; do
    for k in $(seq 1 $#); do
      bin=${!k}
      d="$WORK/runs/bin${k}_${SIZE}_np${np}"
      rm -rf "$d"; mkdir -p "$d"; sync
      /usr/bin/time -f "%e %M %R" -o "$d/time" mpirun --oversubscribe -np "$np" "$bin" run "$cfg" \
          --out "$d/out" --stop-at-step 1 > "$d/log" 2>&1 || { echo "dem failed: $d/log"; exit 1; }
      s=$(sed -n 's/.*checkpoint written at step 1 .* MB in \([0-9.]*\) s).*/\1/p' "$d/log")
      b=$(stat -c %s "$d/out/checkpoints/checkpoint_000000000001.h5")
      read -r wall rss flt < "$d/time"
      echo "round $round, $np rank(s), $bin: write $s s, $(awk -v b="$b" -v s="$s" 'BEGIN { printf "%.0f", b / 1e6 / s }') MB/s, peak RSS ${rss} kB, minflt $flt, load $(cut -d' ' -f1 /proc/loadavg)"
      rm -f "$d"/out/checkpoints/*.h5
    done
  done
done
