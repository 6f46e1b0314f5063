# Sourced by scripts/campaign-parallel.sh and scripts/campaign-slurm.sh (not run on its own):
# their shared options and checks. `campaign_parse ALLOW_WAIT "$@"` reads the leading options
# (--suite, --timing, --no-plots, --set KEY=VALUE / --set=KEY=VALUE, and --wait when
# ALLOW_WAIT is 1) and then FILE OUT N; on a usage error it prints the calling script's header
# comment (or the message) and exits 2. It sets: what (sweep, or suite with --suite), timing,
# plots, wait (arrays of options), sweep (FILE), out, n, rest (the remaining arguments, for
# parallel or sbatch), bin (the stereodock binary: $STEREODOCK, else this checkout's
# build/release/bin/stereodock, else `stereodock` on PATH), threads ($STEREODOCK_SHARD_THREADS,
# default 1) and set_args (the --set options, shell-quoted for a command line). q quotes one
# word for a command line; `campaign_shard_cmd K` is the command line of shard K (K may be a
# shell expression such as \$SLURM_ARRAY_TASK_ID), a sweep's or a suite's.

q() { printf '%q' "$1"; }

campaign_parse() {
  local allow_wait=$1 script
  script=$(basename "$0")
  shift
  what=sweep timing=(--no-timing) plots=() wait=() sets=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --suite) what=suite; shift ;;
      --timing) timing=(); shift ;;
      --no-plots) plots=(--no-plots); shift ;;
      --wait) [ "$allow_wait" = 1 ] || break; wait=(--wait); shift ;;
      --set) [ $# -ge 2 ] || { echo "$script: --set needs KEY=VALUE" >&2; exit 2; }
             sets+=(--set "$2"); shift 2 ;;
      --set=*) sets+=(--set "${1#--set=}"); shift ;;
      *) break ;;
    esac
  done
  if [ $# -lt 3 ]; then
    sed -n '2,/^set -euo/p' "$0" | sed '$d' >&2
    exit 2
  fi
  sweep=$1 out=$2 n=$3
  shift 3
  rest=("$@")
  case "$n" in '' | *[!0-9]* | 0) echo "$script: N must be a whole number >= 1, got '$n'" >&2; exit 2 ;; esac
  local here
  here=$(cd "$(dirname "$0")/.." && pwd)
  bin=${STEREODOCK:-}
  if [ -z "$bin" ]; then
    if [ -x "$here/build/release/bin/stereodock" ]; then bin=$here/build/release/bin/stereodock; else bin=stereodock; fi
  fi
  threads=${STEREODOCK_SHARD_THREADS:-1}
  set_args=""
  local a
  for a in "${sets[@]}"; do set_args+=" $(q "$a")"; done
  if [ "$what" = suite ] && [ ${#timing[@]} -eq 0 ]; then
    echo "$script: --timing is for sweeps: a suite's files have no measured times" >&2
    exit 2
  fi
}

# The command line of shard $1 of N: `stereodock sweep FILE --shard K/N ...`, or with --suite
# `stereodock report --suite FILE --shard K/N ...` (docs/suites.md "Shards"); its files go to
# OUT/shards/K, which `report --merge` reads for either.
campaign_shard_cmd() {
  local k=$1
  if [ "$what" = suite ]; then
    printf '%s' "$(q "$bin") report --suite $(q "$sweep") --shard $k/$n --threads $threads --out $(q "$out")/shards/$k --no-plots$set_args"
  else
    printf '%s' "$(q "$bin") sweep $(q "$sweep") --shard $k/$n --threads $threads --out $(q "$out")/shards/$k ${timing[*]:-}$set_args"
  fi
}
