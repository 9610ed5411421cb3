#!/usr/bin/env bash
# Set up a single-node Slurm on this machine (Debian 12, as root), for testing the chain scripts:
# installs slurm-wlm and munge from Debian (skips what is installed), creates a munge key if
# missing, starts munged, writes /etc/slurm/slurm.conf for this host, (re)starts slurmctld and
# slurmd as plain daemons (no systemd needed), waits for the node to be idle and checks that
# `srun` and `sbatch` work. Running it again is harmless: it rewrites the same config and
# restarts the two Slurm daemons (queued and running jobs survive a restart).
#
#   bash cluster/setup_local_slurm.sh            # do it
#   SLURM_PARTITION=debug bash cluster/...        # partition name (default: debug)
#
# Not for a real cluster: it runs everything as root, without accounting or cgroups.
set -euo pipefail

PARTITION=${SLURM_PARTITION:-debug}
CONF_DIR=/etc/slurm
CONF=$CONF_DIR/slurm.conf
SPOOL=/var/spool/slurm
LOGDIR=/var/log/slurm
RUNDIR=/run/slurm
WAIT_S=${SLURM_SETUP_WAIT_S:-60}

step() { printf '[setup_local_slurm] %s\n' "$*"; }
fail() {
    printf '[setup_local_slurm] FAILED: %s\n' "$*" >&2
    exit 1
}
show_log() { # file: the last lines of a daemon log, to explain a failure
    if [[ -f $1 ]]; then
        printf -- '--- last lines of %s ---\n' "$1" >&2
        tail -n 20 "$1" >&2 || true
    fi
}

[[ $(id -u) -eq 0 ]] || fail "run as root (it installs packages and starts daemons)"

# --- 1. packages -------------------------------------------------------------------------------
need=()
for p in slurm-wlm munge; do
    if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        step "package $p: installed"
    else
        need+=("$p")
    fi
done
if ((${#need[@]})); then
    step "installing ${need[*]} from Debian"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq || fail "apt-get update"
    # Package scripts may try to start the services (no systemd here): harmless if that fails,
    # the daemons are started below.
    apt-get install -y -qq --no-install-recommends "${need[@]}" >/tmp/setup_local_slurm.apt.log 2>&1 ||
        { tail -n 30 /tmp/setup_local_slurm.apt.log >&2; fail "apt-get install ${need[*]}"; }
fi
for b in munged munge unmunge slurmctld slurmd sinfo srun sbatch scontrol; do
    command -v "$b" >/dev/null || fail "$b not found after installing slurm-wlm and munge"
done

# --- 2. munge ----------------------------------------------------------------------------------
KEY=/etc/munge/munge.key
if [[ ! -s $KEY ]]; then
    step "creating munge key $KEY"
    mkdir -p /etc/munge
    if command -v mungekey >/dev/null; then
        mungekey --create --keyfile="$KEY" --force || fail "mungekey --create"
    else
        dd if=/dev/urandom of="$KEY" bs=1024 count=1 status=none || fail "writing $KEY"
    fi
fi
id munge >/dev/null 2>&1 || fail "user munge missing (the munge package creates it)"
chown munge:munge "$KEY" && chmod 0400 "$KEY"
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge
chmod 0755 /run/munge
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    step "munged: running"
else
    step "starting munged"
    # A stale pid/socket from a dead munged makes the new one refuse to start.
    pidf=/run/munge/munged.pid
    if [[ -f $pidf ]] && ! kill -0 "$(cat "$pidf")" 2>/dev/null; then rm -f "$pidf"; fi
    runuser -u munge -- /usr/sbin/munged || { show_log /var/log/munge/munged.log; fail "munged did not start"; }
    for _ in $(seq 20); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.5
    done
    munge -n | unmunge >/dev/null || { show_log /var/log/munge/munged.log; fail "munge -n | unmunge"; }
    step "munged: running"
fi

# --- 3. slurm.conf -----------------------------------------------------------------------------
host=$(hostname -s)
cpus=$(nproc)
mem_kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo)
# slurmd drains a node whose configured memory exceeds what it measures: stay a little below.
mem_mb=$((mem_kb * 98 / 100 / 1024))
mkdir -p "$CONF_DIR" "$SPOOL/ctld" "$SPOOL/d" "$LOGDIR" "$RUNDIR"
new=$(mktemp)
cat >"$new" <<EOF
# Written by cluster/setup_local_slurm.sh: a single-node Slurm for local tests.
ClusterName=local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
StateSaveLocation=$SPOOL/ctld
SlurmdSpoolDir=$SPOOL/d
SlurmctldPidFile=$RUNDIR/slurmctld.pid
SlurmdPidFile=$RUNDIR/slurmd.pid
SlurmctldLogFile=$LOGDIR/slurmctld.log
SlurmdLogFile=$LOGDIR/slurmd.log
SlurmctldTimeout=60
SlurmdTimeout=60
InactiveLimit=0
MinJobAge=300
KillWait=30
Waittime=0
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
if [[ -f $CONF ]] && cmp -s "$new" "$CONF"; then
    step "$CONF: unchanged (node $host, $cpus CPUs, ${mem_mb} MB)"
    rm -f "$new"
else
    [[ -f $CONF ]] && cp "$CONF" "$CONF.bak"
    mv "$new" "$CONF"
    chmod 0644 "$CONF"
    step "wrote $CONF (node $host, $cpus CPUs, ${mem_mb} MB, partition $PARTITION)"
fi
# Debian's slurmd also reads cgroup.conf if present; none of the plugins above need it.

# --- 4. daemons --------------------------------------------------------------------------------
stop_daemon() { # name pidfile
    local name=$1 pidf=$2 pid
    [[ -f $pidf ]] || return 0
    pid=$(cat "$pidf")
    if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then
        step "stopping $name (pid $pid)"
        kill "$pid"
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.2
        done
        kill -0 "$pid" 2>/dev/null && { kill -9 "$pid" 2>/dev/null || true; }
    fi
    rm -f "$pidf"
}
stop_daemon slurmd "$RUNDIR/slurmd.pid"
stop_daemon slurmctld "$RUNDIR/slurmctld.pid"
# A daemon started some other way (e.g. by the package's init script) with another pid file.
for name in slurmd slurmctld; do
    if pgrep -x "$name" >/dev/null; then
        fail "$name is still running (pid $(pgrep -x "$name" | tr '\n' ' ')) but not from $RUNDIR: stop it and rerun"
    fi
done

step "starting slurmctld"
slurmctld || { show_log "$LOGDIR/slurmctld.log"; fail "slurmctld did not start"; }
for _ in $(seq 40); do
    scontrol ping 2>/dev/null | grep -q 'is UP' && break
    sleep 0.5
done
scontrol ping 2>/dev/null | grep -q 'is UP' || { show_log "$LOGDIR/slurmctld.log"; fail "slurmctld does not answer (scontrol ping)"; }
step "starting slurmd"
slurmd || { show_log "$LOGDIR/slurmd.log"; fail "slurmd did not start"; }

# --- 5. node idle? -----------------------------------------------------------------------------
state=""
resumed=0
for ((i = 0; i < WAIT_S * 2; i++)); do
    state=$(sinfo -h -n "$host" -o '%T' 2>/dev/null | head -n1 || true)
    case $state in
    idle | mixed | allocated) break ;;
    drain* | down*)
        if ((!resumed)); then
            step "node $host is $state ($(sinfo -h -n "$host" -o '%E' | head -n1)): resuming it"
            scontrol update NodeName="$host" State=RESUME || true
            resumed=1
        fi
        ;;
    esac
    sleep 0.5
done
case $state in
idle | mixed | allocated) step "node $host: $state" ;;
*)
    sinfo -N -l >&2 || true
    show_log "$LOGDIR/slurmd.log"
    fail "node $host is not idle after ${WAIT_S}s (state '$state', reason '$(sinfo -h -n "$host" -o '%E' 2>/dev/null | head -n1)')"
    ;;
esac

# --- 6. smoke tests ----------------------------------------------------------------------------
out=$(timeout 60 srun -n1 hostname 2>&1) || fail "srun -n1 hostname: $out"
step "srun -n1 hostname: $out"
tmpd=$(mktemp -d)
# shellcheck disable=SC2016  # expanded by the job, not here
out=$(timeout 90 sbatch --wait --parsable -o "$tmpd/%j.out" --wrap 'echo "sbatch-ok on $(hostname -s)"' 2>&1) ||
    fail "sbatch --wait --wrap: $out"
jobid=${out%%;*}
res=$(cat "$tmpd/$jobid.out" 2>/dev/null || true)
[[ $res == "sbatch-ok on $host" ]] || fail "sbatch --wrap job $jobid printed '$res'"
rm -rf "$tmpd"
step "sbatch --wrap: job $jobid ran: $res"
step "OK: single-node Slurm on $host ($cpus CPUs, partition $PARTITION)"
