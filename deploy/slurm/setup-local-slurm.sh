#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, from Debian's packages (slurm-wlm, munge), for
# trying deploy/slurm/ without a real cluster. Run as root:
#
#   deploy/slurm/setup-local-slurm.sh          # install, configure, start munged, slurmctld, slurmd
#   deploy/slurm/setup-local-slurm.sh status   # sinfo and the daemons' pids
#   deploy/slurm/setup-local-slurm.sh stop     # stop the three daemons (by their pid files)
#
# Everything listens on 127.0.0.1 only: the controller and the one node are this host, under
# its own short name (slurmctld insists that SlurmctldHost is the host it runs on). The daemons are started directly (no systemd needed), so it works in a
# container too. The node gets all of this machine's cores and memory, as `slurmd -C` reports.
# Re-running it is safe: an installed package is not installed again, a running daemon is left
# running, and a slurm.conf that this script did not write is kept as slurm.conf.before-snell.
set -euo pipefail

CONF_DIR=/etc/slurm
CONF=$CONF_DIR/slurm.conf
STATE=/var/spool/slurmctld
SPOOL=/var/spool/slurmd
LOGS=/var/log/slurm
RUN=/run/slurm-local
NODE=$(hostname -s)
MARK="# written by snell deploy/slurm/setup-local-slurm.sh"

# Is the process whose pid is in file $1 alive?
alive() { [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_daemons() {
    local pidfile pid
    for pidfile in "$RUN/slurmd.pid" "$RUN/slurmctld.pid" /run/munge/munged.pid; do
        if alive "$pidfile"; then
            pid=$(cat "$pidfile")
            kill "$pid"
            # slurmd may take a while to leave (or hang in a registration retry): 10 s, then KILL.
            for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
            kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
            echo "stopped $(basename "$pidfile" .pid) (pid $pid)"
        fi
    done
}

status() {
    local pidfile
    for pidfile in /run/munge/munged.pid "$RUN/slurmctld.pid" "$RUN/slurmd.pid"; do
        if alive "$pidfile"; then
            echo "$(basename "$pidfile" .pid): running, pid $(cat "$pidfile")"
        else
            echo "$(basename "$pidfile" .pid): not running"
        fi
    done
    sinfo || true
}

case "${1:-start}" in
    stop) stop_daemons; exit 0 ;;
    status) status; exit 0 ;;
    start) ;;
    *) echo "usage: $0 [start|status|stop]" >&2; exit 2 ;;
esac

if [[ $(id -u) -ne 0 ]]; then
    echo "setup-local-slurm.sh: run as root (it installs packages and starts daemons)" >&2
    exit 1
fi

# 1. Packages: slurm-wlm pulls slurmctld, slurmd, slurm-client and munge.
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq slurm-wlm munge >/dev/null
fi
echo "installed: $(slurmctld -V), $(munged --version | awk '{print $1}')"

# 2. munge: a key (the package may have made one), then the daemon as the munge user.
if [[ ! -s /etc/munge/munge.key ]]; then
    if command -v mungekey >/dev/null; then
        mungekey --create --force
    else
        dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
    fi
fi
chown munge:munge /etc/munge/munge.key
chmod 0400 /etc/munge/munge.key
install -d -o munge -g munge -m 0755 /run/munge
install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
if ! alive /run/munge/munged.pid; then
    runuser -u munge -- /usr/sbin/munged
fi
munge -n | unmunge >/dev/null
echo "munged: running, pid $(cat /run/munge/munged.pid); a credential round-trips"

# 3. slurm.conf for one node on loopback. The node's CPUs, sockets, cores and memory are what
# `slurmd -C` finds here; proctrack/linuxproc and task/none need no cgroup setup.
install -d -m 0755 "$CONF_DIR" "$STATE" "$SPOOL" "$LOGS" "$RUN"
if [[ -f $CONF ]] && ! grep -qF "$MARK" "$CONF"; then
    cp "$CONF" "$CONF.before-snell"
fi
hardware=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]* //' -e 's/ UpTime=.*//')
cat >"$CONF" <<EOF
$MARK
ClusterName=snell-local
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$STATE
SlurmdSpoolDir=$SPOOL
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$LOGS/slurmctld.log
SlurmdLogFile=$LOGS/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=3600
NodeName=$NODE NodeAddr=127.0.0.1 $hardware State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
echo "wrote $CONF:"
sed 's/^/  /' "$CONF"

# 4. The daemons.
if ! alive "$RUN/slurmctld.pid"; then
    slurmctld
fi
if ! alive "$RUN/slurmd.pid"; then
    slurmd
fi

# 5. Wait until the node is idle (at most 60 s), then show it.
for _ in $(seq 60); do
    state=$(sinfo -h -n "$NODE" -o %t 2>/dev/null || true)
    [[ $state == idle* ]] && break
    if [[ $state == down* || $state == drain* ]]; then
        scontrol update NodeName="$NODE" State=RESUME 2>/dev/null || true
    fi
    sleep 1
done
status
[[ $(sinfo -h -n "$NODE" -o %t) == idle* ]] || {
    echo "setup-local-slurm.sh: the node did not become idle; see $LOGS/" >&2
    exit 1
}
echo "single-node Slurm is up: try deploy/slurm/submit.sh"
