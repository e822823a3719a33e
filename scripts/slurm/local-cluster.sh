#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A one-node Slurm cluster on this machine, for the tests of the campaign scripts (and for
# trying them out): munged, slurmctld and slurmd started directly (no systemd), controller and
# node on 127.0.0.1, every file under one folder.
#
#   scripts/slurm/local-cluster.sh start DIR   # prints the line to eval: export SLURM_CONF=DIR/slurm.conf
#   scripts/slurm/local-cluster.sh stop DIR    # stops the daemons it started
#
# Needs Debian's slurm-wlm and munge, and root (the daemons run as root here: a test cluster on
# a throwaway machine, not a production set-up). Ports: SLR_SLURM_PORT (default 16817) and the
# next one.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
action=$1
dir=$(realpath -m "$2")
port=${SLR_SLURM_PORT:-16817}
node=slrnode

die() { echo "local-cluster: $*" >&2; exit 1; }

stop_daemons() {
    local name pid
    # Jobs first (their step daemons outlive slurmd otherwise), for up to 10 s.
    if [[ -f "$dir/slurm.conf" && -f "$dir/slurmctld.pid" ]]; then
        export SLURM_CONF="$dir/slurm.conf"
        scancel --quiet --partition test 2> /dev/null || true
        for _ in $(seq 100); do
            squeue -h -o %i 2> /dev/null | grep -q . || break
            sleep 0.1
        done
    fi
    for name in slurmd slurmctld munged; do
        [[ -f "$dir/$name.pid" ]] || continue
        pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
        [[ -n "$pid" ]] && kill "$pid" 2>/dev/null || true
    done
    # Wait for them to go (slurmctld saves its state first), then make sure.
    for _ in $(seq 50); do
        local alive=0
        for name in slurmd slurmctld munged; do
            pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
            [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null && alive=1
        done
        [[ $alive -eq 0 ]] && break
        sleep 0.1
    done
    for name in slurmd slurmctld munged; do
        pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
        [[ -n "$pid" ]] && kill -9 "$pid" 2>/dev/null || true
        rm -f "$dir/$name.pid"
    done
    # Step daemons of this cluster that are left (they run in its folder).
    for pid in $(pgrep -x slurmstepd || true); do
        [[ "$(readlink "/proc/$pid/cwd" 2> /dev/null)" == "$dir"* ]] && kill -9 "$pid" 2> /dev/null || true
    done
}

start() {
    for tool in munged slurmctld slurmd sinfo; do
        command -v "$tool" > /dev/null || die "$tool is not installed (apt-get install slurm-wlm munge)"
    done
    [[ $(id -u) -eq 0 ]] || die "run as root (the daemons run as root in this test cluster)"
    mkdir -p "$dir"/{munge,state,spool,log}
    chmod 0700 "$dir/munge"
    # munged insists on a key only its user can read.
    if [[ ! -f "$dir/munge/munge.key" ]]; then
        dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    fi
    chmod 0400 "$dir/munge/munge.key"
    munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
        --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
        || die "munged did not start (see $dir/log/munged.log)"

    local cpus memory
    cpus=$(nproc)
    memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))  # MB; below the real size
    cat > "$dir/slurm.conf" <<CONF
# A one-node test cluster (scripts/slurm/local-cluster.sh).
ClusterName=slr
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$node CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -i -f "$SLURM_CONF" || die "slurmctld did not start (see $dir/log/slurmctld.log)"
    slurmd -N "$node" -f "$SLURM_CONF" || die "slurmd did not start (see $dir/log/slurmd.log)"
    # Ready when the node is idle.
    for _ in $(seq 150); do
        state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
        [[ "$state" == idle ]] && { echo "export SLURM_CONF=$SLURM_CONF"; return 0; }
        sleep 0.2
    done
    echo "local-cluster: the node did not become idle (state '${state:-}'); logs:" >&2
    tail -n 5 "$dir"/log/*.log >&2 || true
    stop_daemons
    exit 1
}

case "$action" in
    start) start ;;
    stop) stop_daemons ;;
    *) usage ;;
esac
