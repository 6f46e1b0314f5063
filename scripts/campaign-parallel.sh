#!/usr/bin/env bash
# Runs a sweep, or with --suite a suite file, as N shards under GNU parallel (Debian
# `parallel`) and merges them: the merged OUT/sweep.csv, sweep_poses.csv and sweep.md (a
# suite's OUT/NAME.csv and NAME.md) are byte-identical to one process's
# `stereodock sweep SWEEP --out OUT --no-timing` (`stereodock report --suite FILE --out OUT`)
# (docs/campaigns.md).
#
# Usage: scripts/campaign-parallel.sh [--suite] [--timing] [--no-plots] [--set KEY=VALUE ...] FILE OUT N [PARALLEL_OPTION...]
#   FILE        the sweep file (a suite file with --suite: its runs, a cell's seeds, are the
#               shards' unit; docs/suites.md "Shards"); the path is passed as given (the
#               Markdown names it), so give the one-process run the same path to compare bytes
#   OUT         OUT/shards/K holds shard K/N, OUT/logs/K.log its log; the merge writes OUT
#   N           shard count (cells, or a suite's runs, i with i mod N = K-1 go to shard K)
#   --suite     FILE is a suite file (`report --suite`), not a sweep
#   --timing    sweeps: keep the measured times (time_ms, wall time): then only
#               sweep_poses.csv is byte-identical to another run
#   --no-plots  no matplotlib plots at the merge
#   --set KEY=VALUE  override a key of the sweep file (a suite's: of its scenarios) in every
#               shard (`--set` of sweep / report, docs/scenarios.md); repeatable. The manifests
#               record it, so the merge checks it
#   PARALLEL_OPTION...  passed to parallel, e.g. `-j 4`, or across hosts
#               `--sshlogin 8/alice@host1,8/host2 --sshdelay 0.1` (see docs/campaigns.md: the
#               binary and the sweep file at the same path on every host, OUT on a shared
#               file system, or add `--basefile SWEEP --return OUT/shards/{} --cleanup`)
# Environment: STEREODOCK, the stereodock binary (default build/release/bin/stereodock of this
#   checkout, else `stereodock` on PATH); STEREODOCK_SHARD_THREADS, --threads of each shard (1).
set -euo pipefail

. "$(dirname "$0")/campaign-common.sh"
campaign_parse 0 "$@"
set -- "${rest[@]}"
command -v parallel >/dev/null || { echo "campaign-parallel.sh: GNU parallel not found (apt-get install parallel)" >&2; exit 2; }

mkdir -p "$out/shards" "$out/logs"
# One job per shard; --halt stops the campaign at the first failed shard (its log says why).
seq 1 "$n" | parallel --will-cite --halt now,fail=1 "$@" \
  "$(campaign_shard_cmd {}) > $(q "$out")/logs/{}.log 2>&1"
dirs=()
for k in $(seq 1 "$n"); do dirs+=("$out/shards/$k"); done
"$bin" report --merge "${dirs[@]}" --out "$out" "${plots[@]}"
