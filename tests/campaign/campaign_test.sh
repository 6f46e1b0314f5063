#!/usr/bin/env bash
# ctest `campaign.slurm`: two small campaigns, a sweep (tests/data/sweeps/shard.yaml, 4 cells,
# 3 shards) and a suite (tests/data/suites/shard-suite.yaml, 4 runs, 3 shards), through a
# single-node Slurm that this test starts on this machine with scripts/slurm-local.sh
# (munged, slurmctld, slurmd; loopback only; key, sockets, state in a temporary directory; a
# trap stops them on every exit), submitted by scripts/campaign-slurm.sh; the merged files
# must be byte-identical to one `stereodock sweep` / `stereodock report --suite` process. When Slurm cannot start here the test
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
sweep=shard.yaml suite=shard-suite.yaml
cp "$src/tests/data/sweeps/shard.yaml" "$work/$sweep"
cp "$src/tests/data/suites/shard-suite.yaml" "$work/$suite"
cd "$work"

cluster=$work/cluster
stop_daemons() { bash "$src/scripts/slurm-local.sh" stop "$cluster" || true; }
cleanup() {
  local rc=$?
  # Whatever happens to our output now (a closed pipe), the daemons stop and $work goes.
  set +e
  trap '' INT TERM HUP PIPE
  stop_daemons
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    echo "campaign test: failed (exit $rc); logs:" >&2
    for f in "$cluster"/slurm/log/*.log "$cluster"/munge/munged.log "$work"/campaign/logs/*.log; do
      [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
    done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP PIPE

# Starts this test's single-node Slurm (scripts/slurm-local.sh); on failure sets why_not.
why_not=""
start_slurm() {
  if why_not=$(bash "$src/scripts/slurm-local.sh" start "$cluster" 2>&1 >/dev/null); then
    export SLURM_CONF=$cluster/slurm/slurm.conf
    return 0
  fi
  why_not=${why_not#slurm-local.sh: cannot start: }
  return 1
}

# One key overridden in both runs (--set passes through the campaign scripts to every shard).
"$bin" sweep "$sweep" --set poses=3 --out one --no-timing --no-plots > one.log 2>&1 || { cat one.log >&2; exit 1; }
"$bin" report --suite "$suite" --set duration_s=1.5 --out one-suite --no-plots > one-suite.log 2>&1 || { cat one-suite.log >&2; exit 1; }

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
  timeout 50 "$src/scripts/campaign-slurm.sh" --wait --no-plots --set poses=3 "$sweep" campaign 3 --time=2
  timeout 50 "$src/scripts/campaign-slurm.sh" --wait --suite --no-plots --set duration_s=1.5 "$suite" suite-campaign 3 --time=2
  echo "campaign test: ran through single-node Slurm $(sinfo -V 2>/dev/null | cut -d' ' -f2) (two job arrays of 3 shards + merge jobs)"
else
  timeout 50 "$src/scripts/campaign-parallel.sh" --no-plots --set poses=3 "$sweep" campaign 3 -j 2
  timeout 50 "$src/scripts/campaign-parallel.sh" --suite --no-plots --set duration_s=1.5 "$suite" suite-campaign 3 -j 2
  echo "campaign test: ran through GNU parallel (two campaigns of 3 shards + merge)"
fi
same() {  # same ONE_DIR CAMPAIGN_DIR FILE...
  local one=$1 campaign=$2 f
  shift 2
  for f in "$@"; do
    cmp "$one/$f" "$campaign/$f" || { echo "campaign test: $campaign/$f differs from one process's" >&2; diff "$one/$f" "$campaign/$f" >&2 || true; exit 1; }
  done
  local shards
  shards=$(ls -d "$campaign"/shards/* | wc -l)
  [ "$shards" -eq 3 ] || { echo "campaign test: $shards shard directories in $campaign, expected 3" >&2; exit 1; }
}
same one campaign sweep.csv sweep_poses.csv sweep.md
same one-suite suite-campaign shard-suite.csv shard-suite.md
echo "campaign test: the sweep's sweep.csv, sweep_poses.csv, sweep.md and the suite's shard-suite.csv, .md byte-identical to one process ($(( $(date +%s) - t0 )) s)"
if [ "$fallback" = 1 ]; then
  echo "campaign test: skipped as a Slurm test (the campaign ran through GNU parallel): $why_not"
  exit 77
fi
