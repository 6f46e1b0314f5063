#!/usr/bin/env bash
# A single-node Slurm on this machine, for trying scripts/campaign-slurm.sh without a cluster
# and for the test campaign.slurm (tests/campaign/campaign_test.sh; docs/campaigns.md).
# Everything lives in DIR: a munge key made here, munged on a socket in DIR, a slurm.conf
# whose controller and node are localhost (127.0.0.1) on two free ports, bound to loopback
# only (CommunicationParameters=NoCtldInAddrAny,NoInAddrAny), state, spool, logs and pid
# files. Nothing system-wide is read or changed (no /etc/munge, /etc/slurm, /run).
#
# Usage: scripts/slurm-local.sh start DIR   # then: export SLURM_CONF=DIR/slurm/slurm.conf
#        scripts/slurm-local.sh stop DIR    # cancels DIR's jobs, stops its three daemons
# start exits 0 once the node is idle; else it stops what it started, prints
# "slurm-local.sh: cannot start: REASON" on stderr and exits 1. Run as root (slurmd starts
# jobs as their user); Debian 12: apt-get install slurm-wlm munge.
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
conf=$dir/slurm/slurm.conf

stop() {
  # DIR's jobs (SLURM_CONF names its own controller), then slurmd and slurmctld (they talk
  # through munged), then munged, each by the pid it wrote.
  if [ -s "$dir/slurm/slurmctld.pid" ] && command -v scancel >/dev/null; then
    SLURM_CONF=$conf timeout 5 scancel --quiet --user="$(id -un)" 2>/dev/null || true
  fi
  local f pid
  for f in slurm/slurmd.pid slurm/slurmctld.pid munge/munged.pid; do
    [ -s "$dir/$f" ] || continue
    pid=$(cat "$dir/$f")
    rm -f "$dir/$f"
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}

cannot() {
  echo "slurm-local.sh: cannot start: $*" >&2
  stop
  exit 1
}

# A free TCP port on 127.0.0.1 (bound and released: the daemons bind it right after).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

write_conf() {
  cat > "$conf" <<EOF
# Single-node Slurm of scripts/slurm-local.sh: loopback only, everything under $dir.
ClusterName=stereodock-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$1
SlurmdPort=$2
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/slurm/state
SlurmdSpoolDir=$dir/slurm/spool
SlurmctldPidFile=$dir/slurm/slurmctld.pid
SlurmdPidFile=$dir/slurm/slurmd.pid
SlurmctldLogFile=$dir/slurm/log/slurmctld.log
SlurmdLogFile=$dir/slurm/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
DependencyParameters=kill_invalid_depend
ReturnToService=2
MailProg=/bin/true
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  local tool
  for tool in munged slurmctld slurmd sbatch sinfo scontrol python3; do
    command -v "$tool" >/dev/null || cannot "$tool is not installed (apt-get install slurm-wlm munge)"
  done
  [ "$(id -u)" -eq 0 ] || cannot "not root (slurmd must run as root to start jobs as their user)"
  [ ! -s "$dir/munge/munged.pid" ] || cannot "$dir already has a running cluster (stop it first)"
  mkdir -p "$dir/munge" "$dir/slurm/state" "$dir/slurm/spool" "$dir/slurm/log"
  chmod 700 "$dir/munge"
  rm -f "$dir/munge/munge.key"
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed" \
    2> "$dir/munge/start.err" ||
    cannot "munged did not start: $(cat "$dir/munge/start.err" "$dir/munge/munged.log" 2>/dev/null | tail -n 3 | tr '\n' ' ')"
  write_conf "$(free_port)" "$(free_port)"
  slurmctld -f "$conf" -i 2> "$dir/slurm/log/slurmctld.err" ||
    cannot "slurmctld did not start: $(tr '\n' ' ' < "$dir/slurm/log/slurmctld.err")"
  slurmd -f "$conf" -N localhost 2> "$dir/slurm/log/slurmd.err" ||
    cannot "slurmd did not start: $(tr '\n' ' ' < "$dir/slurm/log/slurmd.err")"
  for _ in $(seq 1 100); do
    [ "$(SLURM_CONF=$conf sinfo -h -n localhost -o %T 2>/dev/null)" = idle ] && return 0
    sleep 0.2
  done
  cannot "the node did not come up idle in 20 s (sinfo: $(SLURM_CONF=$conf sinfo -h -o '%T %E' 2>&1 | tr '\n' ' ');" \
    "slurmd.log: $(tail -n 3 "$dir/slurm/log/slurmd.log" 2>/dev/null | tr '\n' ' '))"
}

case "$cmd" in
  start) start; echo "slurm-local.sh: single-node Slurm up in $dir; export SLURM_CONF=$conf" ;;
  stop) stop ;;
  *) usage ;;
esac
