#!/usr/bin/env bash
# Run a dem case as a chain of Slurm jobs that continue each other through checkpoints.
#
#   cluster/submit_chain.sh CASE.toml --out DIR [options] [--] [extra dem run args]
#
# Options (defaults in brackets):
#   --out DIR               output folder of the case (required); the chain lives in DIR/chain
#   --ranks N               MPI ranks per job, = sbatch --ntasks [1]
#   --nodes M               sbatch --nodes [let Slurm choose]
#   --time T                time limit per job, Slurm format (HH:MM:SS, D-HH:MM:SS) [01:00:00]
#   --max-jobs K            the chain stops after K jobs [20]
#   --walltime-margin S     seconds before the time limit at which dem must checkpoint: Slurm
#                           sends SIGUSR1 then (--signal=B:USR1@S) and dem's own --walltime is
#                           set to (time left at job start - S) [300]
#   --dem-walltime W        dem's --walltime per job: auto (as above), none, or seconds [auto]
#   --launcher L            srun (srun --mpi=pmix), mpirun, or auto: srun if Slurm has the
#                           pmix plugin, else mpirun [auto]
#   --dem PATH              the dem binary [build/dem]; copied to DIR/chain/dem so that a
#                           rebuild cannot change the binary in the middle of a chain
#   --no-copy               use the binary in place instead
#   --partition P, --account A, --qos Q
#                           passed to sbatch (SBATCH_PARTITION etc. in the environment work too)
#   --sbatch ARG            one more sbatch option, e.g. --sbatch --mem=0 (repeatable)
#   --dry-run               write DIR/chain, print the sbatch command, submit nothing
#   Anything else (or everything after --) goes to `dem run`, e.g. --set key=value, --quiet.
#
# Resubmitting the same DIR resumes the chain from DIR/checkpoints/latest.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")
die() {
    printf 'submit_chain: error: %s\n' "$*" >&2
    exit 2
}
usage() {
    sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2
    exit "${1:-2}"
}
abspath() { # path, made absolute (need not exist)
    case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac
}
slurm_seconds() { # [D-]HH:MM:SS, MM:SS, M, D-HH, D-HH:MM -> seconds; empty if not a time
    local t=$1 d=0 a b c
    [[ $t =~ ^[0-9]+(-[0-9]+)?(:[0-9]+){0,2}$ ]] || return 0
    if [[ $t == *-* ]]; then
        d=${t%%-*}
        IFS=: read -r a b c <<<"${t#*-}"
        echo $((10#$d * 86400 + 10#${a:-0} * 3600 + 10#${b:-0} * 60 + 10#${c:-0}))
    else
        IFS=: read -r a b c <<<"$t"
        if [[ -n $c ]]; then echo $((10#$a * 3600 + 10#$b * 60 + 10#$c))
        elif [[ -n $b ]]; then echo $((10#$a * 60 + 10#$b))
        else echo $((10#$a * 60)); fi
    fi
}

case_file="" out="" ranks=1 nodes="" time_limit=01:00:00 max_jobs=20 margin=300
dem_walltime=auto launcher=auto dem=${DEM:-$ROOT/build/dem} copy=1 dry=0
sbatch_extra=() dem_extra=()
need_val() { if (($# < 2)) || [[ -z $2 ]]; then die "$1 needs a value"; fi; }
while (($#)); do
    case $1 in
    -h | --help) usage 0 ;;
    --out) need_val "$@"; out=$2; shift 2 ;;
    --ranks) need_val "$@"; ranks=$2; shift 2 ;;
    --nodes) need_val "$@"; nodes=$2; shift 2 ;;
    --time) need_val "$@"; time_limit=$2; shift 2 ;;
    --max-jobs) need_val "$@"; max_jobs=$2; shift 2 ;;
    --walltime-margin) need_val "$@"; margin=$2; shift 2 ;;
    --dem-walltime) need_val "$@"; dem_walltime=$2; shift 2 ;;
    --launcher) need_val "$@"; launcher=$2; shift 2 ;;
    --dem) need_val "$@"; dem=$2; shift 2 ;;
    --no-copy) copy=0; shift ;;
    --partition | --account | --qos) need_val "$@"; sbatch_extra+=("$1=$2"); shift 2 ;;
    --sbatch) need_val "$@"; sbatch_extra+=("$2"); shift 2 ;;
    --dry-run) dry=1; shift ;;
    --) shift; dem_extra+=("$@"); break ;;
    *)
        if [[ -z $case_file && $1 != -* ]]; then case_file=$1
        else dem_extra+=("$1"); fi
        shift ;;
    esac
done

# --- checks ----------------------------------------------------------------------------------
[[ -n $case_file ]] || { echo "submit_chain: error: no case file" >&2; usage 2; }
[[ -n $out ]] || die "--out DIR is required (the chain's checkpoints and log live there)"
[[ -f $case_file ]] || die "case file '$case_file' not found"
[[ $ranks =~ ^[1-9][0-9]*$ ]] || die "--ranks '$ranks': a positive integer"
[[ -z $nodes || $nodes =~ ^[1-9][0-9]*(-[1-9][0-9]*)?$ ]] || die "--nodes '$nodes': N or MIN-MAX"
[[ $max_jobs =~ ^[1-9][0-9]*$ ]] || die "--max-jobs '$max_jobs': a positive integer"
if ! [[ $margin =~ ^[0-9]+$ ]] || ((margin > 65535)); then die "--walltime-margin '$margin': seconds, 0..65535"; fi
[[ $dem_walltime =~ ^(auto|none|[0-9]+(\.[0-9]+)?)$ ]] || die "--dem-walltime '$dem_walltime': auto, none or seconds"
limit_s=$(slurm_seconds "$time_limit")
[[ -n $limit_s ]] || die "--time '$time_limit': a Slurm time such as 01:00:00, 30:00 or 1-12:00:00"
((margin < limit_s)) || die "--walltime-margin $margin s must be below the job time limit ($limit_s s)"
if ((margin * 10 > limit_s * 5)); then
    echo "submit_chain: note: the margin ($margin s) is over half the time limit ($limit_s s): jobs do little work each" >&2
fi
for c in sbatch squeue scontrol; do command -v "$c" >/dev/null || die "'$c' not found: is this a Slurm login node?"; done
[[ -x $dem ]] || die "dem binary '$dem' not found or not executable (build it, or give --dem PATH)"
help=$("$dem" run --help 2>&1 || true)
for o in --restart --walltime; do
    grep -q -- "$o" <<<"$help" || die "'$dem run --help' does not list $o: this dem cannot checkpoint/restart"
done
case $launcher in
auto) if srun --mpi=list 2>&1 | grep -qw pmix; then launcher=srun; else launcher=mpirun; fi ;;
srun | mpirun) ;;
*) die "--launcher '$launcher': srun, mpirun or auto" ;;
esac
[[ $launcher == mpirun ]] && { command -v mpirun >/dev/null || die "mpirun not found"; }

case_file=$(abspath "$case_file")
out=$(abspath "$out")
dem=$(abspath "$dem")
chain_dir=$out/chain
mkdir -p "$chain_dir" || die "cannot create $chain_dir"

if [[ -f $out/done ]]; then
    echo "submit_chain: $out/done exists: the case is complete, nothing to submit (remove $out to rerun it)"
    exit 0
fi
if [[ -f $chain_dir/current_job ]]; then
    prev=$(cat "$chain_dir/current_job")
    if [[ -n $(squeue -h -j "$prev" -o %i 2>/dev/null || true) ]]; then
        die "job $prev of this chain is still queued or running (squeue -j $prev); cancel it first (scancel $prev)"
    fi
fi

# Validate the config (and --set overrides) here, before anything waits in the queue.
check_args=(check "$case_file")
for ((i = 0; i < ${#dem_extra[@]}; i++)); do
    a=${dem_extra[i]}
    if [[ $a == --set && $((i + 1)) -lt ${#dem_extra[@]} ]]; then check_args+=(--set "${dem_extra[i + 1]}"); i=$((i + 1))
    elif [[ $a == --set=* ]]; then check_args+=("$a"); fi
done
if ! "$dem" "${check_args[@]}" >"$chain_dir/check.txt" 2>&1; then
    cat "$chain_dir/check.txt" >&2
    die "'dem ${check_args[*]}' failed: fix the case (full output in $chain_dir/check.txt)"
fi

if ((copy)); then
    cp "$dem" "$chain_dir/dem.new" && mv -f "$chain_dir/dem.new" "$chain_dir/dem"
    dem_run=$chain_dir/dem
else
    dem_run=$dem
fi
cp "$HERE/dem_chain.sbatch" "$chain_dir/dem_chain.sbatch"
rm -f "$chain_dir/stop"

name=dem-$(basename "$out")
sbatch_args=(--job-name="$name" --ntasks="$ranks" --time="$time_limit"
    --signal="B:USR1@$margin" --output="$chain_dir/slurm-%j.out" --open-mode=append
    --chdir="$out")
[[ -n $nodes ]] && sbatch_args+=(--nodes="$nodes")
sbatch_args+=("${sbatch_extra[@]}")

OUT=$out CASE=$case_file DEM=$dem_run MAX_JOBS=$max_jobs MARGIN=$margin LAUNCHER=$launcher
DEM_WALLTIME=$dem_walltime SIGNAL_GRACE=${SIGNAL_GRACE:-10}
DEM_ARGS=("${dem_extra[@]}") SBATCH_ARGS=("${sbatch_args[@]}")
{
    echo "# written by cluster/submit_chain.sh on $(date '+%Y-%m-%dT%H:%M:%S%z'); read by dem_chain.sbatch"
    declare -p OUT CASE DEM MAX_JOBS MARGIN LAUNCHER DEM_WALLTIME SIGNAL_GRACE DEM_ARGS SBATCH_ARGS
} >"$chain_dir/chain.env"

cmd=(sbatch --parsable "${sbatch_args[@]}" "$chain_dir/dem_chain.sbatch" "$chain_dir" 1)
if ((dry)); then
    printf 'submit_chain: dry run; would submit:\n '
    printf ' %q' "${cmd[@]}"
    printf '\n'
    exit 0
fi
from=fresh
[[ -f $out/checkpoints/latest ]] && from=$(cat "$out/checkpoints/latest")
jobid=$("${cmd[@]}") || die "sbatch failed (command: ${cmd[*]})"
jobid=${jobid%%;*}
printf '%s\n' "$jobid" >"$chain_dir/current_job"
printf 'pending job=%s n=1\n' "$jobid" >"$chain_dir/status"
printf '%s chain=%s submit case=%s ranks=%s time=%s margin=%ss max_jobs=%s launcher=%s from=%s dem_args=%s\n' \
    "$(date '+%Y-%m-%dT%H:%M:%S%z')" "$jobid" "$case_file" "$ranks" "$time_limit" "$margin" "$max_jobs" \
    "$launcher" "$from" "${dem_extra[*]:-none}" >>"$out/chain.log"
cat <<EOF
submit_chain: submitted job $jobid (chain $name, $ranks ranks, $time_limit per job, up to $max_jobs jobs, from $from)
  follow:  tail -f $out/chain.log      squeue -n $name      cat $chain_dir/status
  stop:    touch $chain_dir/stop (after the current job)  or  scancel -n $name (dem checkpoints on SIGTERM)
  resume:  rerun this command
EOF
