#!/usr/bin/env bash
# End-to-end test of the job chain on a local single-node Slurm (as root, Debian 12):
#   1. sets up Slurm (cluster/setup_local_slurm.sh),
#   2. runs the case uninterrupted with mpirun (no Slurm) and takes state_hash from summary.json,
#   3. runs the same case as a chain of short Slurm jobs (1-minute limit, Slurm's USR1 45 s before
#      it, so dem's own --walltime is about 14 s), the first job timed so that Slurm's signal,
#      not dem's walltime, ends it,
#   4. checks: the chain completed, every job exited 0, at least 3 jobs, at least one ended by
#      the Slurm signal, and the chain's final state_hash equals the uninterrupted one.
# Exit 0 only if all hold. About 3-4 minutes on 2 cores.
#
#   bash cluster/test_chain.sh
#   DEM=path/to/dem RANKS=2 CASE=cases/x/y.toml KEEP=1 bash cluster/test_chain.sh
#
# DEM (default build/dem) is copied to a temporary folder first, so a rebuild meanwhile is
# harmless. WORK=DIR puts the run there (default: a new /tmp/dem-chain-test.*; removed on
# success unless KEEP=1). CHAIN_TIMEOUT (s, default 900) bounds the wait for the chain.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")
cd "$ROOT"
DEM=${DEM:-build/dem}
RANKS=${RANKS:-1}
CASE=${CASE:-cases/settling_bed/mini.toml}
CHAIN_TIMEOUT=${CHAIN_TIMEOUT:-900}
TIME_LIMIT=00:01:00 # per job
MARGIN=45           # --signal=B:USR1@45; dem --walltime = time left - 45 s
MAX_JOBS=15
T_ALL=$SECONDS

say() { printf '[test_chain] %s\n' "$*"; }
fail() {
    printf '[test_chain] FAIL: %s\n' "$*" >&2
    [[ -n ${WORK:-} ]] && printf '[test_chain] files kept in %s\n' "$WORK" >&2
    exit 1
}
hash_of() { # summary.json -> state_hash
    sed -n 's/.*"state_hash"[[:space:]]*:[[:space:]]*"\([0-9a-fA-F]*\)".*/\1/p' "$1" 2>/dev/null | head -n1
}

[[ $(id -u) -eq 0 ]] || fail "run as root (it sets up Slurm)"
[[ -f $CASE ]] || fail "case $CASE not found"
[[ -x $DEM ]] || fail "dem binary $DEM not found (build it first, or set DEM=...)"

# --- 1. Slurm ----------------------------------------------------------------------------------
say "1/4 local Slurm: cluster/setup_local_slurm.sh"
bash "$HERE/setup_local_slurm.sh" || fail "setup_local_slurm.sh failed (its message is above)"

# --- 2. uninterrupted run ----------------------------------------------------------------------
if [[ -z ${WORK:-} ]]; then WORK=$(mktemp -d /tmp/dem-chain-test.XXXXXX); fi
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
cp "$DEM" "$WORK/dem"
help=$("$WORK/dem" run --help 2>&1 || true)
for o in --restart --walltime; do
    grep -q -- "$o" <<<"$help" || fail "'$DEM run --help' does not list $o: this dem has no checkpoint/restart yet"
done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=(mpirun -np "$RANKS")
((RANKS > $(nproc))) && mpi+=(--oversubscribe)
# reference [dem args]: the uninterrupted run into $WORK/ref, its time in ref_s.
reference() {
    say "2/4 uninterrupted: ${mpi[*]} dem run $CASE --out $WORK/ref --quiet $*"
    rm -rf "$WORK/ref"
    local t=$SECONDS rc=0
    "${mpi[@]}" "$WORK/dem" run "$CASE" --out "$WORK/ref" --quiet "$@" >"$WORK/ref.log" 2>&1 || rc=$?
    ref_s=$((SECONDS - t))
    ((rc == 0)) || { tail -n 20 "$WORK/ref.log" >&2; fail "uninterrupted run exited $rc (log $WORK/ref.log)"; }
}
CASE_SET=()
reference
# Three jobs of ~14 s need a run of about 45 s: on a faster machine the default case's settle stage
# is held longer (min_steps from the measured steps per second), and the reference run again.
if [[ $CASE == cases/settling_bed/mini.toml ]] && ((ref_s < 45)); then
    settle_steps=$(/usr/bin/python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
rate = s['steps'] / max(1, $ref_s)
settle = next(x['steps'] for x in s['stages'] if x['name'] == 'settle')
print(settle + int(rate * (45 - $ref_s)))" "$WORK/ref/summary.json")
    CASE_SET=(--set "stages.settle.min_steps=$settle_steps")
    say "    ${ref_s}s is short for three jobs: the settle stage held to $settle_steps steps"
    reference "${CASE_SET[@]}"
fi
[[ -f $WORK/ref/summary.json ]] || fail "uninterrupted run wrote no $WORK/ref/summary.json"
[[ -f $WORK/ref/done ]] || fail "uninterrupted run wrote no done marker $WORK/ref/done (the chain needs it)"
ref_hash=$(hash_of "$WORK/ref/summary.json")
[[ -n $ref_hash ]] || fail "no state_hash in $WORK/ref/summary.json"
say "    done in ${ref_s}s, state_hash $ref_hash"

# --- 3. the chain ------------------------------------------------------------------------------
# slurmctld checks time limits (and sends --signal warnings) every 30 s counted from its start.
# Submit so that the first job starts ~6 s before such a check: Slurm's USR1 then reaches it
# before dem's own ~14-s walltime does, and the signal path is exercised for sure.
boot=$(scontrol show config 2>/dev/null | sed -n 's/^BOOT_TIME *= *//p' | head -n1)
boot_s=$(date -d "$boot" +%s 2>/dev/null || true)
if [[ -n $boot_s ]]; then
    wait_s=$(((24 - ($(date +%s) - boot_s) % 30 + 30) % 30))
    say "3/4 chain: waiting ${wait_s}s to line up with slurmctld's 30-s signal check"
    sleep "$wait_s"
else
    say "3/4 chain: (slurmctld BOOT_TIME unknown: not lining up with its signal check)"
fi
t=$SECONDS
chain=$WORK/chain
SIGNAL_GRACE=${SIGNAL_GRACE:-5} bash "$HERE/submit_chain.sh" "$CASE" --out "$chain" --ranks "$RANKS" \
    --time "$TIME_LIMIT" --walltime-margin "$MARGIN" --max-jobs "$MAX_JOBS" --dem "$WORK/dem" --quiet \
    "${CASE_SET[@]}" ||
    fail "submit_chain.sh failed"
seen=0
status=""
while :; do
    # Echo the chain log's new lines as they come.
    if [[ -f $chain/chain.log ]]; then
        n=$(wc -l <"$chain/chain.log")
        if ((n > seen)); then
            sed -n "$((seen + 1)),${n}p" "$chain/chain.log" | grep -E ' (start|signal|end|resubmit|done|stop) ' |
                sed 's/^/    | /' || true
            seen=$n
        fi
    fi
    status=$(cat "$chain/chain/status" 2>/dev/null || true)
    case $status in done | failed* | stopped*) break ;; esac
    if ((SECONDS - t > CHAIN_TIMEOUT)); then
        scancel -n "dem-$(basename "$chain")" 2>/dev/null || true
        fail "the chain did not finish within ${CHAIN_TIMEOUT}s (status: $status; squeue: $(squeue -h -o '%i %T %r' | tr '\n' ';'))"
    fi
    sleep 2
done
chain_s=$((SECONDS - t))
sleep 1

# --- 4. checks and report ----------------------------------------------------------------------
say "4/4 checks"
log=$chain/chain.log
jobs=$(grep -c ' start ' "$log" || true)
chain_hash=""
[[ -f $chain/summary.json ]] && chain_hash=$(hash_of "$chain/summary.json")
printf '    %-6s %-4s %-12s %-8s %-10s %s\n' job rc ended-by elapsed step checkpoint
nsig=0 nbad=0
while IFS= read -r line; do
    job=$(sed -n 's/.* job=\([0-9]*\) .*/\1/p' <<<"$line")
    rc=$(sed -n 's/.* rc=\([0-9]*\) .*/\1/p' <<<"$line")
    by=$(sed -n 's/.* by=\([^ ]*\) .*/\1/p' <<<"$line")
    el=$(sed -n 's/.* elapsed=\([^ ]*\) .*/\1/p' <<<"$line")
    st=$(sed -n 's/.* step=\([^ ]*\) .*/\1/p' <<<"$line")
    ck=$(sed -n 's/.* checkpoint=\([^ ]*\).*/\1/p' <<<"$line")
    printf '    %-6s %-4s %-12s %-8s %-10s %s\n' "$job" "$rc" "$by" "$el" "$st" "$ck"
    [[ $by == signal-USR1 ]] && nsig=$((nsig + 1))
    [[ $rc == 0 ]] || nbad=$((nbad + 1))
done < <(grep ' end ' "$log")
ends=$(grep -c ' end ' "$log" || true)
ok=1
check() { # message test-args...: one check, with [ ] semantics
    local msg=$1
    shift
    if [ "$@" ]; then say "    ok:   $msg"; else say "    FAIL: $msg"; ok=0; fi
}
check "chain status is done (status: $status)" "$status" = "done"
check "every job exited 0 ($jobs started, $ends ended, $nbad non-zero)" "$((ends == jobs && nbad == 0))" = 1
check "at least 3 jobs ($jobs)" "$jobs" -ge 3
check "at least one job ended by the Slurm signal ($nsig by signal, $((ends - nsig)) otherwise)" "$nsig" -ge 1
check "done marker $chain/done" -f "$chain/done"
check "state_hash: chain ${chain_hash:-none} == uninterrupted $ref_hash" "${chain_hash:-none}" = "$ref_hash"
say "report: $jobs jobs, ${chain_s}s for the chain, ${ref_s}s uninterrupted, $((SECONDS - T_ALL))s in all; chain log $log"
if ((ok)); then
    say "PASS"
    if [[ ${KEEP:-0} != 1 ]]; then rm -rf "$WORK"; fi
    exit 0
fi
fail "see above; chain log $log, job outputs $chain/chain/slurm-*.out"
