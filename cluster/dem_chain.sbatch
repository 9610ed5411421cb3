#!/usr/bin/env bash
# One job of a dem job chain. Submitted by cluster/submit_chain.sh (use that), which writes
# OUT/chain/chain.env and copies this script to OUT/chain/dem_chain.sbatch; each job then
# resubmits that copy until the case is done:
#
#   sbatch [options] OUT/chain/dem_chain.sbatch OUT/chain INDEX CHAIN_ID
#
# A job: runs `dem run CASE --out OUT [--restart latest] [--walltime S] [extra args]` with srun
# (or mpirun), forwards Slurm's early warning signal (--signal=B:USR1@margin) to dem, which
# checkpoints and exits 0; then, unless OUT/done exists, resubmits itself with
# --dependency=afterany:<this job>. It stops the chain when dem fails (exit != 0), when dem
# exits 0 without writing a new checkpoint, when the job was cancelled (SIGTERM), when
# OUT/chain/stop exists, or after the chain's maximum number of jobs. Every event goes to
# OUT/chain.log; OUT/chain/status holds the chain's current state in one line.
#
# The defaults below are overridden by the options submit_chain.sh passes to sbatch.
#SBATCH --job-name=dem-chain
#SBATCH --signal=B:USR1@300
#SBATCH --open-mode=append
set -euo pipefail
early_sig="" # a signal before the real traps below are set (they take it over)
trap 'early_sig=${early_sig:-USR1}' USR1
trap 'early_sig=TERM' TERM

CHAIN_DIR=${1:?usage: dem_chain.sbatch CHAIN_DIR INDEX [CHAIN_ID] (use cluster/submit_chain.sh)}
IDX=${2:?usage: dem_chain.sbatch CHAIN_DIR INDEX [CHAIN_ID]}
JOB=${SLURM_JOB_ID:?dem_chain.sbatch runs inside a Slurm job (submit it with sbatch)}
CHAIN_ID=${3:-$JOB}
T0=$SECONDS

# chain.env (written by submit_chain.sh) defines: OUT CASE DEM MAX_JOBS MARGIN LAUNCHER
# DEM_WALLTIME (auto|none|seconds) SIGNAL_GRACE, and the arrays DEM_ARGS SBATCH_ARGS.
if [[ ! -f $CHAIN_DIR/chain.env ]]; then
    echo "dem_chain: error: $CHAIN_DIR/chain.env not found (submit with cluster/submit_chain.sh)" >&2
    exit 2
fi
# shellcheck source=/dev/null
source "$CHAIN_DIR/chain.env"
DEM_ARGS=("${DEM_ARGS[@]}") SBATCH_ARGS=("${SBATCH_ARGS[@]}")
: "${OUT:?} ${CASE:?} ${DEM:?} ${MAX_JOBS:?} ${MARGIN:?} ${LAUNCHER:?} ${DEM_WALLTIME:?}"
SIGNAL_GRACE=${SIGNAL_GRACE:-10}
LOG=$OUT/chain.log

log() { # one line to the chain log and the job's output
    local line
    line="$(date '+%Y-%m-%dT%H:%M:%S%z') chain=$CHAIN_ID job=$JOB n=$IDX/$MAX_JOBS $*"
    printf '%s\n' "$line" >>"$LOG"
    printf '[dem_chain] %s\n' "$line"
}
set_status() { printf '%s\n' "$*" >"$CHAIN_DIR/status"; }
finish() { # status-line exit-code: end the chain
    set_status "$1"
    exit "$2"
}

# --- signals: from here on, USR1 and TERM are trapped (never the default action: a USR1 that
# arrives between dem's exit and the end of this script must not kill the job) ----------------
signalled=$early_sig # USR1 (Slurm's early warning) or TERM (scancel / time limit)
pid=""
nsig=0
dem_t0=$SECONDS
# shellcheck disable=SC2317  # invoked by the traps
forward() { # signal name
    local sig=$1 since
    nsig=$((nsig + 1))
    [[ -n $signalled ]] || signalled=$sig
    [[ $sig == TERM ]] && signalled=TERM
    log "signal $sig at +$((SECONDS - T0))s"
    if [[ -z $pid ]]; then
        # Before dem starts (a USR1 is passed on once it runs, a TERM stops the chain) or
        # after it ended (a TERM then keeps the chain from resubmitting).
        log "dem not running: $sig noted"
        return 0
    fi
    # A signal right at the start could reach dem before it handles signals: hold it back.
    since=$((SECONDS - dem_t0))
    if ((since < SIGNAL_GRACE)); then
        log "holding $sig for $((SIGNAL_GRACE - since))s (dem started ${since}s ago)"
        sleep $((SIGNAL_GRACE - since))
    fi
    # srun and mpirun pass USR1 on to the ranks (SIGTERM would make mpirun kill them).
    if kill -USR1 "$pid" 2>/dev/null; then log "forwarded USR1 to dem (launcher pid $pid)"
    else log "dem already gone"; fi
}
trap 'forward USR1' USR1
trap 'forward TERM' TERM

# Seconds from a Slurm time: [D-]HH:MM:SS, MM:SS, M, D-HH, D-HH:MM. Empty if not a time.
slurm_seconds() {
    local t=$1 d=0 a b c
    [[ $t =~ ^[0-9:-]+$ ]] || return 0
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

latest_ckpt() { if [[ -f $OUT/checkpoints/latest ]]; then cat "$OUT/checkpoints/latest"; fi; }

# --- start ---------------------------------------------------------------------------------
set_status "running job=$JOB n=$IDX"
before=$(latest_ckpt)
log "start node=$(hostname -s) nodes=${SLURM_JOB_NUM_NODES:-1} ranks=${SLURM_NTASKS:-1} from=${before:-fresh}"
if [[ -f $OUT/done ]]; then
    log "done already (OUT/done exists): nothing to run"
    finish "done" 0
fi
if [[ -f $CHAIN_DIR/stop ]]; then
    log "stop reason=stop-file ($CHAIN_DIR/stop exists; remove it and rerun submit_chain.sh to resume)"
    finish "stopped stop-file" 0
fi

dem_args=(run "$CASE" --out "$OUT")
[[ -n $before ]] && dem_args+=(--restart latest)
has_walltime=0
for a in "${DEM_ARGS[@]}"; do [[ $a == --walltime || $a == --walltime=* ]] && has_walltime=1; done
if ((!has_walltime)) && [[ $DEM_WALLTIME != none ]]; then
    if [[ $DEM_WALLTIME == auto ]]; then
        # dem's own budget: stop MARGIN s before the job's limit, a backstop for the signal.
        left=$(slurm_seconds "$(squeue -h -j "$JOB" -o %L 2>/dev/null || true)")
        if [[ -n $left ]] && ((left > MARGIN)); then dem_args+=(--walltime $((left - MARGIN))); fi
    else
        dem_args+=(--walltime "$DEM_WALLTIME")
    fi
fi
dem_args+=("${DEM_ARGS[@]}")

ntasks=${SLURM_NTASKS:-1}
if [[ $LAUNCHER == srun ]]; then
    launch=(srun --mpi=pmix --kill-on-bad-exit=1 --ntasks="$ntasks" "$DEM" "${dem_args[@]}")
else
    # Allocated CPUs, from SLURM_JOB_CPUS_PER_NODE ("2(x3),1"): oversubscribe beyond them.
    cpus=0
    IFS=, read -ra parts <<<"${SLURM_JOB_CPUS_PER_NODE:-$ntasks}"
    for p in "${parts[@]}"; do
        if [[ $p =~ ^([0-9]+)\(x([0-9]+)\)$ ]]; then
            cpus=$((cpus + BASH_REMATCH[1] * BASH_REMATCH[2]))
        else cpus=$((cpus + p)); fi
    done
    launch=(mpirun -np "$ntasks")
    ((ntasks > cpus)) && launch+=(--oversubscribe)
    launch+=("$DEM" "${dem_args[@]}")
    if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
fi
log "launch ${launch[*]}"

# --- run dem in the background ------------------------------------------------------------
if [[ $signalled == TERM ]]; then
    log "stop reason=terminated before dem started; rerun submit_chain.sh to resume"
    finish "stopped terminated job=$JOB" 0
fi
dem_t0=$SECONDS
"${launch[@]}" &
pid=$!
[[ $signalled == USR1 ]] && forward USR1 # it came before dem started
rc=0
while :; do
    n0=$nsig
    rc=0
    wait "$pid" || rc=$?
    if ((nsig != n0)); then
        # A trapped signal ends `wait` early: wait again while dem runs; if it ended meanwhile,
        # collect its real exit status (127: the first wait already had it).
        kill -0 "$pid" 2>/dev/null && continue
        rc2=0
        wait "$pid" || rc2=$?
        ((rc2 == 127)) || rc=$rc2
    fi
    break
done
pid="" # late signals are only noted from now on
elapsed=$((SECONDS - dem_t0))

# --- what happened -------------------------------------------------------------------------
after=$(latest_ckpt)
outfile=$(scontrol show job "$JOB" 2>/dev/null | sed -n 's/^ *StdOut=//p' | head -n1 || true)
ckline=""
[[ -n $outfile && -f $outfile ]] && ckline=$(grep -a '^dem: checkpoint' "$outfile" | tail -n1 || true)
step="" stage=""
if [[ -f $OUT/done ]]; then
    # The done marker (JSON) names the final step; else the last top-level "steps" of summary.json.
    step=$(sed -n 's/.*"step"[[:space:]]*:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$OUT/done" 2>/dev/null | tail -n1 || true)
    [[ -n $step ]] || step=$(sed -n 's/^  "steps"[[:space:]]*:[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$OUT/summary.json" 2>/dev/null | tail -n1 || true)
elif [[ $ckline =~ step[^0-9]{0,3}([0-9]+) ]]; then
    step=${BASH_REMATCH[1]}
elif [[ $after =~ ([0-9]+) ]]; then
    step=$((10#${BASH_REMATCH[1]}))
fi
[[ $ckline =~ stage\ \'([^\']*)\' ]] && stage=${BASH_REMATCH[1]}
# How dem ended: its own words where it printed them ("because of SIGUSR1" / "the --walltime
# budget"), else what this shell saw.
if ((rc != 0)); then by=fault
elif [[ -f $OUT/done ]]; then by="done"
elif [[ $ckline == *"because of SIGUSR1"* ]]; then by=signal-USR1
elif [[ $ckline == *"because of SIGTERM"* ]]; then by=signal-TERM
elif [[ $ckline == *walltime* ]]; then by=walltime
elif [[ $ckline == *stop-at-step* ]]; then by=stop-at-step
elif [[ -n $signalled ]]; then by=signal-$signalled
else by=walltime; fi
log "end rc=$rc by=$by elapsed=${elapsed}s step=${step:-?}${stage:+ stage=$stage} checkpoint=${after:-none}"
[[ -n $ckline ]] && log "dem said: $ckline"

if ((rc != 0)); then
    log "stop reason=dem-failed rc=$rc (see ${outfile:-the job output}); fix the cause, then rerun submit_chain.sh to resume from ${after:-the start}"
    finish "failed rc=$rc job=$JOB" "$rc"
fi
if [[ -f $OUT/done ]]; then
    hash=$(sed -n 's/.*"state_hash"[[:space:]]*:[[:space:]]*"\([0-9a-fA-F]*\)".*/\1/p' "$OUT/done" "$OUT/summary.json" 2>/dev/null | head -n1 || true)
    log "done state_hash=${hash:-?} steps=${step:-?} jobs=$IDX"
    finish "done" 0
fi
if [[ $signalled == TERM ]]; then
    log "stop reason=terminated (SIGTERM: scancel or the time limit); rerun submit_chain.sh to resume from ${after:-the start}"
    finish "stopped terminated job=$JOB" 0
fi
if [[ -z $after || $after == "$before" ]]; then
    log "stop reason=no-new-checkpoint (dem exited 0 without done marker and without a new checkpoint)"
    finish "failed no-new-checkpoint job=$JOB" 1
fi
if [[ -f $CHAIN_DIR/stop ]]; then
    log "stop reason=stop-file ($CHAIN_DIR/stop exists; remove it and rerun submit_chain.sh to resume)"
    finish "stopped stop-file" 0
fi
if ((IDX >= MAX_JOBS)); then
    log "stop reason=max-jobs ($MAX_JOBS jobs ran; rerun submit_chain.sh to continue from $after)"
    finish "stopped max-jobs" 0
fi

# --- next job ------------------------------------------------------------------------------
# Drop this job's SLURM_* variables so they do not leak into the next job's options.
unset_env=()
while IFS= read -r v; do
    [[ $v == SLURM_* && $v != SLURM_CONF ]] && unset_env+=(-u "$v")
done < <(compgen -e)
errf=$(mktemp)
if next=$(env "${unset_env[@]}" sbatch --parsable --dependency="afterany:$JOB" "${SBATCH_ARGS[@]}" \
    "$CHAIN_DIR/dem_chain.sbatch" "$CHAIN_DIR" $((IDX + 1)) "$CHAIN_ID" 2>"$errf") &&
    next=$(tail -n1 <<<"$next") && next=${next%%;*} && [[ $next =~ ^[0-9]+$ ]]; then
    rm -f "$errf"
    printf '%s\n' "$next" >"$CHAIN_DIR/current_job"
    if [[ $signalled == TERM ]]; then # cancelled while submitting: take the next job back
        scancel "$next" 2>/dev/null || true
        log "stop reason=terminated (SIGTERM during resubmission; job $next cancelled); rerun submit_chain.sh to resume from $after"
        finish "stopped terminated job=$JOB" 0
    fi
    log "resubmit next_job=$next"
    finish "pending job=$next n=$((IDX + 1))" 0
else
    log "stop reason=resubmit-failed: sbatch said: $(tr '\n' ' ' <"$errf") ${next:-}"
    rm -f "$errf"
    finish "failed resubmit job=$JOB" 1
fi
