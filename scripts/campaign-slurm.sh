#!/usr/bin/env bash
# Submits a sweep, or with --suite a suite file, to Slurm (Debian `slurm-wlm`) as a job array
# of N shards, one shard per array task, and a merge job that starts when every task has ended
# well (afterok). The merged OUT/sweep.csv, sweep_poses.csv and sweep.md (a suite's
# OUT/NAME.csv and NAME.md) are byte-identical to one process's
# `stereodock sweep SWEEP --out OUT --no-timing` (`stereodock report --suite FILE --out OUT`)
# (docs/campaigns.md).
#
# Usage: scripts/campaign-slurm.sh [--wait] [--suite] [--timing] [--no-plots] [--set KEY=VALUE ...] FILE OUT N [SBATCH_OPTION...]
#   FILE        the sweep file (a suite file with --suite; docs/suites.md "Shards"); the path
#               is passed as given (the Markdown names it) and read by the tasks in the submit
#               directory: give an absolute path or one under a file system every node shares
#   OUT         on a shared file system: OUT/shards/K holds shard K/N, OUT/logs/ the tasks'
#               and the merge's output; the merge writes OUT
#   N           shard count = array size (cells, or a suite's runs, i with i mod N = K-1 go
#               to shard K)
#   --wait      return when the merge job has ended, with its exit code (sbatch --wait)
#   --suite     FILE is a suite file (`report --suite`), not a sweep
#   --timing    sweeps: keep the measured times (time_ms, wall time): then only
#               sweep_poses.csv is byte-identical to another run
#   --no-plots  no matplotlib plots at the merge
#   --set KEY=VALUE  override a key of the sweep file in every shard (`stereodock sweep --set`,
#               docs/scenarios.md); repeatable. The manifests record it, so the merge checks it
#   SBATCH_OPTION...  passed to both sbatch calls, e.g. `--partition=batch --time=02:00:00`;
#               `--array=1-N%8` style limits: set STEREODOCK_ARRAY_LIMIT=8
# Environment: STEREODOCK, the stereodock binary, at the same path on every node (default
#   build/release/bin/stereodock of this checkout, else `stereodock` on PATH);
#   STEREODOCK_SHARD_THREADS, --threads of each shard and its --cpus-per-task (1).
# Prints the array's and the merge's job ids.
set -euo pipefail

. "$(dirname "$0")/campaign-common.sh"
campaign_parse 1 "$@"
set -- "${rest[@]}"
command -v sbatch >/dev/null || { echo "campaign-slurm.sh: sbatch not found (apt-get install slurm-wlm)" >&2; exit 2; }
limit=${STEREODOCK_ARRAY_LIMIT:+%$STEREODOCK_ARRAY_LIMIT}

mkdir -p "$out/shards" "$out/logs"
shard_cmd="exec $(campaign_shard_cmd \$SLURM_ARRAY_TASK_ID)"
array=$(sbatch --parsable --job-name=stereodock-shards --array="1-$n$limit" --cpus-per-task="$threads" \
  --output="$out/logs/shard-%a.log" "$@" --wrap "$shard_cmd")
array=${array%%;*}  # "id;cluster" on federated set-ups
merge_cmd="exec $(q "$bin") report --merge"
for k in $(seq 1 "$n"); do merge_cmd+=" $(q "$out/shards/$k")"; done
merge_cmd+=" --out $(q "$out") ${plots[*]:-}"
echo "campaign-slurm.sh: shards: job array $array (1-$n), logs in $out/logs/"
if [ ${#wait[@]} -gt 0 ]; then
  echo "campaign-slurm.sh: merge job submitted after the array; waiting for it"
fi
merge=$(sbatch --parsable --job-name=stereodock-merge --dependency="afterok:$array" \
  --output="$out/logs/merge.log" "${wait[@]}" "$@" --wrap "$merge_cmd") || true
merge=${merge%%;*}
[ -n "$merge" ] || { echo "campaign-slurm.sh: the merge job was not submitted" >&2; exit 1; }
if [ ${#wait[@]} -eq 0 ]; then
  echo "campaign-slurm.sh: merge: job $merge (after every shard ended with exit 0), writes into $out"
  exit 0
fi
# sbatch --wait returns 0 for a merge that never ran (a shard failed, the dependency could not
# be met): the job's state says what happened.
state() { scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c | tr -s ' ' | tr '\n' ' '; }
merge_state=$(state "$merge")
if [ "$merge_state" != " 1 COMPLETED " ]; then
  echo "campaign-slurm.sh: merge job $merge: ${merge_state:-state unknown}; shard tasks: $(state "$array")(logs in $out/logs/)" >&2
  exit 1
fi
echo "campaign-slurm.sh: merge: job $merge completed, wrote into $out"
