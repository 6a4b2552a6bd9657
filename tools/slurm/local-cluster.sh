#!/bin/sh
# A real single-node Slurm on this machine, for tests and for trying
# tools/slurm/sweep.sbatch before using a real cluster.
#
#   tools/slurm/local-cluster.sh start  [STATE_DIR]   # munged + slurmctld + slurmd, waits for the node idle
#   tools/slurm/local-cluster.sh status [STATE_DIR]   # exit 0 when the node is up (idle, mixed, allocated)
#   tools/slurm/local-cluster.sh stop   [STATE_DIR]   # stops what start started
#
# Then:  export SLURM_CONF=STATE_DIR/slurm.conf   (start prints it), and use
# sbatch, squeue, sinfo as usual.
#
# STATE_DIR defaults to ${TMPDIR:-/tmp}/levitator-slurm; it holds slurm.conf, the
# state, spool, logs and pid files.  Root only (the daemons run as root, with
# SlurmUser=root).  It installs nothing: the Debian packages slurmctld, slurmd,
# slurm-client and munge come from the Makefile's APT_PKGS (make deps).
#
# Built for sandboxes without systemd or usable cgroups: proctrack/linuxproc,
# task/none, no accounting, every daemon started by hand in the background.
# Environment: LEV_SLURM_WAIT (seconds to wait for the node, default 30),
# LEV_SLURM_PORT (slurmctld port, default 6817; slurmd uses the next one).
# start and stop are idempotent: start on a running cluster only reports it,
# stop on a stopped one does nothing.
set -u

cmd=${1:-}
state=${2:-${TMPDIR:-/tmp}/levitator-slurm}
wait_s=${LEV_SLURM_WAIT:-30}
port=${LEV_SLURM_PORT:-6817}
conf=$state/slurm.conf
# status and stop speak to the cluster as configured, whatever LEV_SLURM_PORT says now.
if [ "$cmd" != start ] && [ -f "$conf" ]; then
    port=$(sed -n 's/^SlurmctldPort=//p' "$conf")
fi
export SLURM_CONF="$conf"

say() { echo "local-cluster: $*"; }
die() { echo "local-cluster: $*" >&2; exit 1; }

usage() {
    echo "usage: $0 start|stop|status [STATE_DIR]" >&2
    exit 2
}

# pid_alive FILE: the pid in FILE names a running process.  A zombie is not
# one: in sandboxes whose init reaps late, a killed daemon stays a zombie for a while.
pid_alive() {
    [ -s "$1" ] || return 1
    p=$(cat "$1" 2>/dev/null) || return 1
    [ -n "$p" ] && kill -0 "$p" 2>/dev/null || return 1
    st=$(sed 's/.*) //' "/proc/$p/stat" 2>/dev/null | cut -d ' ' -f 1)
    [ "$st" != Z ] && [ "$st" != X ]
}

# answering_state: the StateSaveLocation of the slurmctld that answers on our
# port ("" when none does): ours when it is $state/ctld.
answering_state() {
    # scontrol ping answers at once; the other commands retry for ~10 s when no
    # slurmctld listens.
    scontrol ping >/dev/null 2>&1 || return 0
    scontrol show config 2>/dev/null | sed -n 's/^StateSaveLocation *= *//p'
}

# node_state: the state of our node as our slurmctld tells it ("" when it does not answer).
node_state() {
    [ "$(answering_state)" = "$state/ctld" ] || return 0
    sinfo -h -N -n "$node" -o '%T' 2>/dev/null | head -n 1
}

munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }

start_munge() {
    if munge_ok; then return 0; fi
    key=/etc/munge/munge.key
    if [ ! -s "$key" ]; then
        say "creating $key"
        mkdir -p /etc/munge
        if command -v mungekey >/dev/null 2>&1; then
            mungekey --create --keyfile="$key" || die "mungekey failed"
        else
            dd if=/dev/urandom of="$key" bs=1 count=1024 2>/dev/null || die "cannot write $key"
        fi
        chown munge:munge /etc/munge "$key" && chmod 700 /etc/munge && chmod 400 "$key"
    fi
    mkdir -p /run/munge /var/lib/munge /var/log/munge
    chown munge:munge /run/munge /var/lib/munge /var/log/munge
    chmod 755 /run/munge
    # A stale socket or pid file from a killed munged stops a new one.
    if ! pid_alive /run/munge/munged.pid; then rm -f /run/munge/munge.socket.2 /run/munge/munged.pid; fi
    if command -v runuser >/dev/null 2>&1; then
        runuser -u munge -- /usr/sbin/munged || die "munged did not start (see /var/log/munge/munged.log)"
    else
        su -s /bin/sh munge -c /usr/sbin/munged || die "munged did not start (see /var/log/munge/munged.log)"
    fi
    touch "$state/munged.ours"   # stop ends only a munged that start started
    i=0
    while ! munge_ok; do
        i=$((i + 1)); [ "$i" -gt 50 ] && die "munged does not answer (see /var/log/munge/munged.log)"
        sleep 0.1
    done
}

write_conf() {
    # CPUs, sockets, cores and memory as slurmd sees them (slurmd -C), with a
    # conservative memory figure (90 %) so that the node never drains for
    # "Low RealMemory".
    hw=$(/usr/sbin/slurmd -C 2>/dev/null | head -n 1)
    field() { echo "$hw" | tr ' ' '\n' | sed -n "s/^$1=\([0-9]*\)\$/\1/p"; }
    cpus=$(field CPUs); mem=$(field RealMemory)
    sockets=$(field SocketsPerBoard); cores=$(field CoresPerSocket); threads=$(field ThreadsPerCore)
    [ -n "$cpus" ] || cpus=$(nproc)
    [ -n "$mem" ] || mem=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)
    mem=$((mem * 9 / 10))
    topo=""
    if [ -n "$sockets" ] && [ -n "$cores" ] && [ -n "$threads" ]; then
        topo=" Sockets=$sockets CoresPerSocket=$cores ThreadsPerCore=$threads"
    fi
    mkdir -p "$state/ctld" "$state/spool" "$state/log"
    cat >"$conf.tmp" <<EOF
# Written by tools/slurm/local-cluster.sh: a single-node test cluster.
ClusterName=levitator
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
# The next array task starts about 1 s after one ends, not 3 s.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=300
SlurmdTimeout=300
SlurmctldTimeout=120
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
PlugStackConfig=$state/plugstack.conf
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus$topo RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
    : >"$state/plugstack.conf"
    mv "$conf.tmp" "$conf"
}

# The node name slurmd answers to: the short host name (slurmd looks itself up
# by it; "localhost" would need -N on every call).
node=$(hostname -s 2>/dev/null || hostname)
[ -n "$node" ] || node=localhost

do_status() {
    if [ ! -f "$conf" ]; then say "not configured ($conf missing)"; return 1; fi
    s=$(node_state)
    if [ -z "$s" ]; then say "slurmctld of $state does not answer on port $port"; return 1; fi
    say "node $node: $s"
    case $s in idle | mixed | allocated | completing) return 0 ;; *) return 1 ;; esac
}

do_start() {
    [ "$(id -u)" = 0 ] || die "must run as root"
    for b in slurmctld slurmd sinfo munge munged; do
        command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] ||
            die "$b not installed (apt-get install slurmctld slurmd slurm-client munge, or make deps)"
    done
    mkdir -p "$state"
    if [ -f "$conf" ] && pid_alive "$state/slurmctld.pid" && pid_alive "$state/slurmd.pid"; then
        case $(node_state) in idle | mixed | allocated | completing)
            say "already running"; echo "export SLURM_CONF=$conf"; return 0 ;;
        esac
    fi
    do_stop_daemons
    start_munge
    write_conf
    other=$(answering_state)
    if [ -n "$other" ]; then
        die "port $port answered by another slurmctld (state in $other): stop it, or set LEV_SLURM_PORT"
    fi
    t0=$(date +%s)
    # -c: a clean start (slurmctld recovers no jobs of an earlier run, slurmd
    # clears its shared memory).
    /usr/sbin/slurmctld -c -f "$conf" || die "slurmctld did not start (see $state/log/slurmctld.log)"
    /usr/sbin/slurmd -c -f "$conf" -N "$node" || die "slurmd did not start (see $state/log/slurmd.log)"
    while :; do
        s=$(node_state)
        # Exactly "idle": "idle*" is a node that stopped answering.
        case $s in idle) break ;; esac
        # A daemon that exited (a port in use, a bad config) will not come back.
        if [ $(($(date +%s) - t0)) -ge 2 ]; then
            for d in slurmctld slurmd; do
                if ! pid_alive "$state/$d.pid"; then
                    echo "local-cluster: $d exited: $(grep -i 'error\|fatal' "$state/log/$d.log" 2>/dev/null | tail -n 1)" >&2
                    do_stop_daemons
                    return 1
                fi
            done
        fi
        if [ $(($(date +%s) - t0)) -ge "$wait_s" ]; then
            echo "local-cluster: node not idle after ${wait_s} s (state: ${s:-no answer})" >&2
            tail -n 5 "$state/log/slurmctld.log" "$state/log/slurmd.log" >&2 2>/dev/null
            return 1
        fi
        sleep 0.5
    done
    say "up in $(($(date +%s) - t0)) s: node $node idle, $(sinfo -h -o '%c' 2>/dev/null) CPUs"
    echo "export SLURM_CONF=$conf"
}

# stop_pid NAME FILE: TERM, then KILL after 10 s.
stop_pid() {
    pid_alive "$2" || { rm -f "$2"; return 0; }
    p=$(cat "$2")
    kill "$p" 2>/dev/null
    i=0
    while pid_alive "$2"; do
        i=$((i + 1))
        if [ "$i" -eq 100 ]; then say "$1 ($p) still running: KILL"; kill -9 "$p" 2>/dev/null; fi
        [ "$i" -gt 120 ] && break
        sleep 0.1
    done
    rm -f "$2"
}

do_stop_daemons() {
    # Jobs still running belong to slurmstepd children of slurmd: cancel them first.
    if pid_alive "$state/slurmctld.pid" && [ "$(answering_state)" = "$state/ctld" ]; then
        scancel --full -u root >/dev/null 2>&1
    fi
    stop_pid slurmd "$state/slurmd.pid"
    stop_pid slurmctld "$state/slurmctld.pid"
}

do_stop() {
    do_stop_daemons
    if [ -f "$state/munged.ours" ]; then
        stop_pid munged /run/munge/munged.pid
        rm -f "$state/munged.ours"
    fi
    say "stopped"
}

case $cmd in
start) do_start ;;
stop) do_stop ;;
status) do_status ;;
*) usage ;;
esac
