# Sourced by scripts/campaign-parallel.sh and scripts/campaign-slurm.sh (not run on its own):
# their shared options and checks. `campaign_parse ALLOW_WAIT "$@"` reads the leading options
# (--timing, --no-plots, --set KEY=VALUE / --set=KEY=VALUE, and --wait when ALLOW_WAIT is 1)
# and then SWEEP.yaml OUT N; on a usage error it prints the calling script's header comment
# (or the message) and exits 2. It sets: timing, plots, wait (arrays of options), sweep, out, n,
# rest (the remaining arguments, for parallel or sbatch), bin (the stereodock binary:
# $STEREODOCK, else this checkout's build/release/bin/stereodock, else `stereodock` on PATH),
# threads ($STEREODOCK_SHARD_THREADS, default 1) and set_args (the --set options, shell-quoted
# for a command line). q quotes one word for a command line.

q() { printf '%q' "$1"; }

campaign_parse() {
  local allow_wait=$1 script
  script=$(basename "$0")
  shift
  timing=(--no-timing) plots=() wait=() sets=()
  while [ $# -gt 0 ]; do
    case "$1" in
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
}
