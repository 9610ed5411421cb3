#!/bin/bash
# Carries production runs across sessions whose machines start empty (runs/README.md).
#   runs/carry.sh save NAME RUN_DIR     RUN_DIR's newest complete checkpoint -> runs/carried/NAME.h5.xz
#                                       (and its series.csv -> NAME.series.csv.xz)
#   runs/carry.sh resume NAME RUN_DIR [DEM]   unpacks them into RUN_DIR and continues the run in the
#                                       background (log RUN_DIR.log), as runs/runs.tsv says
#   runs/carry.sh save-all ROOT | resume-all ROOT [DEM]   the same for every run of runs.tsv,
#                                       in ROOT/NAME (one without a folder, or without a carried
#                                       checkpoint, is skipped with a message)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
usage() { sed -n 2,9p "${BASH_SOURCE[0]}" >&2; exit 2; }
if [ "${1:-}" = save-all ] || [ "${1:-}" = resume-all ]; then
  [ $# -ge 2 ] || usage
  for n in $(awk -F'\t' '!/^#/ && NF {print $1}' "$here/runs.tsv"); do
    if [ "$1" = save-all ] && [ ! -d "$2/$n" ]; then echo "carry.sh: $2/$n is missing: $n skipped" >&2; continue; fi
    if [ "$1" = resume-all ] && [ ! -s "$here/carried/$n.h5.xz" ]; then echo "carry.sh: nothing carried for $n: skipped" >&2; continue; fi
    bash "${BASH_SOURCE[0]}" "${1%-all}" "$n" "$2/$n" ${3:+"$3"}
  done
  exit 0
fi
[ $# -ge 3 ] || usage
action=$1 name=$2 run_dir=$3 dem=${4:-$root/build/dem}
line=$(awk -F'\t' -v n="$name" '$1 == n' "$here/runs.tsv")
[ -n "$line" ] || { echo "carry.sh: no run '$name' in $here/runs.tsv" >&2; exit 2; }
IFS=$'\t' read -r _ ranks config extra <<< "$line"
packed="$here/carried/$name.h5.xz"
series="$here/carried/$name.series.csv.xz"  # the run's series to the checkpoint (the restart trims it)
case "$action" in
  save)
    latest="$run_dir/checkpoints/latest"
    [ -s "$latest" ] || { echo "carry.sh: $latest is missing: no complete checkpoint in $run_dir" >&2; exit 1; }
    file="$run_dir/checkpoints/$(cat "$latest")"
    [ -s "$file" ] || { echo "carry.sh: $file (named by $latest) is missing" >&2; exit 1; }
    mkdir -p "$here/carried"
    xz -T2 -6 -c "$file" > "$packed.part" && mv "$packed.part" "$packed"
    [ -s "$run_dir/series.csv" ] && xz -T2 -6 -c "$run_dir/series.csv" > "$series.part" && mv "$series.part" "$series"
    echo "carry.sh: $file -> $packed ($(du -h "$packed" | cut -f1)); $("$dem" info "$file" | sed -n 4p | sed 's/^ *//')" ;;
  resume)
    [ -s "$packed" ] || { echo "carry.sh: $packed is missing" >&2; exit 1; }
    [ -x "$dem" ] || { echo "carry.sh: $dem is not an executable (build it: bash scripts/build.sh)" >&2; exit 1; }
    mkdir -p "$run_dir/checkpoints"
    file="$run_dir/checkpoints/$(basename "$packed" .xz)"
    xz -dc "$packed" > "$file.part" && mv "$file.part" "$file"
    step=$("$dem" info "$file" | sed -n 4p | awk '{print $2}' | tr -d ,)
    target="$run_dir/checkpoints/checkpoint_$(printf %012d "$step").h5"
    mv "$file" "$target"
    [ -s "$series" ] && xz -dc "$series" > "$run_dir/series.csv"
    export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=true
    eval "extra_args=($extra)"
    cd "$root"
    # --bind-to none: Open MPI binds each job's ranks from core 0 on, so two 1-rank runs would share it
    nohup mpirun -np "$ranks" --bind-to none "$dem" run "$config" --out "$run_dir" --restart "$target" "${extra_args[@]}" \
        >> "$run_dir.log" 2>&1 &
    echo "carry.sh: $name continues from step $step on $ranks rank(s), pid $!, log $run_dir.log" ;;
  *) usage ;;
esac
