#!/usr/bin/env bash
# ctest `campaign.slurm`: a small campaign (tests/data/sweeps/shard.yaml, 4 cells, 3 shards)
# through a single-node Slurm that this test starts on this machine (munged, slurmctld,
# slurmd; loopback only, ports, key, sockets and state in a temporary directory, stopped on
# every exit), submitted by scripts/campaign-slurm.sh; the merged files must be
# byte-identical to one `stereodock sweep` process. When Slurm cannot start here the test
# says why and runs the same campaign through scripts/campaign-parallel.sh instead, then
# exits 77 (ctest: skipped, with that reason in its output); with neither Slurm nor GNU
# parallel installed it is skipped the same way. ctest `campaign.parallel` always runs the
# campaign through GNU parallel.
#
# Usage: tests/campaign/campaign_test.sh STEREODOCK_BINARY SOURCE_DIR [slurm|parallel]
#   the third argument forces one way (default: Slurm, else parallel)
set -euo pipefail

bin=$(realpath "$1") src=$(realpath "$2") force=${3:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/stereodock-campaign.XXXXXX")
# Relative to $work, as the campaign scripts get it: sweep.md names the path as given.
sweep=shard.yaml
cp "$src/tests/data/sweeps/shard.yaml" "$work/$sweep"
cd "$work"

pids=()
stop_daemons() {
  # This test's jobs (SLURM_CONF names its own controller), then slurmd and slurmctld (they
  # talk through munged), then munged, each by the pid it wrote.
  if [ -n "${SLURM_CONF:-}" ] && [ -s "$work/slurm/slurmctld.pid" ]; then
    timeout 5 scancel --quiet --user=root 2>/dev/null || true
  fi
  for f in slurm/slurmd.pid slurm/slurmctld.pid munge/munged.pid; do
    [ -s "$work/$f" ] || continue
    local pid
    pid=$(cat "$work/$f")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
cleanup() {
  local rc=$?
  stop_daemons
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    echo "campaign test: failed (exit $rc); logs:" >&2
    for f in "$work"/slurm/log/*.log "$work"/campaign/logs/*.log "$work"/munge/munged.log; do
      [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
    done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A free TCP port on 127.0.0.1 (bound and released: the daemons bind it right after).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# Starts munged, slurmctld and slurmd for this test; on failure prints why and returns 1.
why_not=""
start_slurm() {
  for tool in munged slurmctld slurmd sbatch sinfo python3; do
    command -v "$tool" >/dev/null || { why_not="$tool is not installed (apt-get install slurm-wlm munge)"; return 1; }
  done
  [ "$(id -u)" -eq 0 ] || { why_not="not root (slurmd must run as root to start jobs as their user)"; return 1; }
  mkdir -p munge slurm/state slurm/spool slurm/log
  chmod 700 munge
  head -c 1024 /dev/urandom > munge/munge.key
  chmod 400 munge/munge.key
  if ! munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
       --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
       --seed-file="$work/munge/seed" 2>"$work/munge/start.err"; then
    why_not="munged did not start: $(cat munge/start.err munge/munged.log 2>/dev/null | tail -n 3 | tr '\n' ' ')"; return 1
  fi
  local ctld_port slurmd_port cpus
  ctld_port=$(free_port) slurmd_port=$(free_port)
  cpus=$(nproc)
  cat > slurm/slurm.conf <<EOF
# Single-node Slurm of tests/campaign/campaign_test.sh: loopback only, state under $work.
ClusterName=stereodock-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/log/slurmctld.log
SlurmdLogFile=$work/slurm/log/slurmd.log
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
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=campaign Nodes=localhost Default=YES MaxTime=10 State=UP
EOF
  export SLURM_CONF=$work/slurm/slurm.conf
  slurmctld -f "$SLURM_CONF" -i 2>slurm/log/slurmctld.err || { why_not="slurmctld did not start: $(tr '\n' ' ' < slurm/log/slurmctld.err)"; return 1; }
  slurmd -f "$SLURM_CONF" -N localhost 2>slurm/log/slurmd.err || { why_not="slurmd did not start: $(tr '\n' ' ' < slurm/log/slurmd.err)"; return 1; }
  for _ in $(seq 1 100); do
    [ "$(sinfo -h -n localhost -o %T 2>/dev/null)" = idle ] && return 0
    sleep 0.2
  done
  why_not="the node did not come up idle in 20 s (sinfo: $(sinfo -h -o '%T %E' 2>&1 | tr '\n' ' ')); $(tail -n 3 slurm/log/slurmd.log 2>/dev/null | tr '\n' ' ')"
  return 1
}

"$bin" sweep "$sweep" --out one --no-timing --no-plots > one.log 2>&1 || { cat one.log >&2; exit 1; }

way=$force fallback=0
if [ -z "$way" ] || [ "$way" = slurm ]; then
  if start_slurm; then
    way=slurm
  elif [ "$way" = slurm ]; then
    echo "campaign test: Slurm cannot start here: $why_not" >&2; exit 1
  else
    echo "campaign test: SLURM CANNOT START HERE: $why_not"
    echo "campaign test: running the same campaign through GNU parallel instead (reported as skipped)"
    stop_daemons
    way=parallel fallback=1
  fi
fi
if [ "$way" = parallel ] && ! command -v parallel >/dev/null; then
  echo "campaign test: skipped: neither Slurm ($why_not) nor GNU parallel is installed (scripts/install-deps.sh --test-data)"
  exit 77
fi

t0=$(date +%s)
export STEREODOCK=$bin
if [ "$way" = slurm ]; then
  timeout 50 "$src/scripts/campaign-slurm.sh" --wait --no-plots "$sweep" campaign 3 --time=2
  echo "campaign test: ran through single-node Slurm $(sinfo -V 2>/dev/null | cut -d' ' -f2) (job array of 3 shards + merge job)"
else
  timeout 50 "$src/scripts/campaign-parallel.sh" --no-plots "$sweep" campaign 3 -j 2
  echo "campaign test: ran through GNU parallel (3 shards + merge)"
fi
for f in sweep.csv sweep_poses.csv sweep.md; do
  cmp "one/$f" "campaign/$f" || { echo "campaign test: $f of the campaign differs from one process's" >&2; diff "one/$f" "campaign/$f" >&2 || true; exit 1; }
done
shards=$(ls -d campaign/shards/* | wc -l)
[ "$shards" -eq 3 ] || { echo "campaign test: $shards shard directories, expected 3" >&2; exit 1; }
echo "campaign test: sweep.csv, sweep_poses.csv and sweep.md byte-identical to one process ($(( $(date +%s) - t0 )) s)"
if [ "$fallback" = 1 ]; then
  echo "campaign test: skipped as a Slurm test (the campaign ran through GNU parallel): $why_not"
  exit 77
fi
