#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang + ASan + UBSan) in build/fuzz and runs each on a
# temporary copy of its seed corpus (fuzz/corpus/<target>/ is never written).
# Usage: scripts/run-fuzz.sh [seconds_per_target] [target...]
#   seconds_per_target: default 30 (4 targets: about 2 minutes plus the build)
#   target: a subset of fuzz_marker_yaml fuzz_calibration fuzz_scenario_yaml fuzz_image_pair
# Exits non-zero when a target finds a crash, sanitizer report, leak, timeout (> 10 s per input)
# or out-of-memory (> 2048 MB); the input is kept in build/fuzz/artifacts/<target>/ and its
# path printed. Reproduce with: build/fuzz/fuzz/<target> <file>. docs/fuzzing.md has more.
# STEREODOCK_FUZZ_SEED=N fixes libFuzzer's random seed (-seed=N) so that runs explore about
# the same inputs (CI sets it; not bit for bit: libFuzzer's corpus bookkeeping varies a little,
# and the time limit still bounds the run). Unset, every run explores anew. STEREODOCK_FUZZ_RUNS=N also
# stops each target after N inputs (-runs=N), so that a faster machine does not go past what
# a seeded run elsewhere covered.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
all_targets=(fuzz_marker_yaml fuzz_calibration fuzz_scenario_yaml fuzz_image_pair)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
case "$seconds" in ''|*[!0-9]*) echo "usage: $0 [seconds_per_target] [target...]" >&2; exit 2 ;; esac

if ! command -v clang++ >/dev/null 2>&1 ||
   ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "run-fuzz.sh: clang or its fuzzer runtime is missing; running scripts/install-deps.sh"
  scripts/install-deps.sh
fi

build=build/fuzz
# -g1: line tables only (a crash's stack trace keeps file:line; the build is faster than -g).
cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DSTEREODOCK_BUILD_FUZZ=ON -DSTEREODOCK_BUILD_TESTS=OFF -DSTEREODOCK_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "${STEREODOCK_JOBS:-$(nproc)}" --target stereodock_fuzz

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
summary=()
for t in "${targets[@]}"; do
  [ -d "fuzz/corpus/$t" ] || { echo "run-fuzz.sh: unknown target $t" >&2; exit 2; }
  work="$build/run/$t"
  artifacts="$build/artifacts/$t"
  rm -rf "$work"
  mkdir -p "$work" "$artifacts"
  cp -r "fuzz/corpus/$t" "$work/corpus"
  dict=()
  case "$t" in *yaml|fuzz_calibration) dict=(-dict=fuzz/yaml.dict) ;; esac
  echo "::: $t: ${seconds} s on a copy of fuzz/corpus/$t (log: $work/fuzz.log)"
  seed=()
  [ -n "${STEREODOCK_FUZZ_SEED:-}" ] && seed=(-seed="$STEREODOCK_FUZZ_SEED")
  [ -n "${STEREODOCK_FUZZ_RUNS:-}" ] && seed+=(-runs="$STEREODOCK_FUZZ_RUNS")
  rc=0
  "$build/fuzz/$t" "${dict[@]}" "${seed[@]}" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$work/corpus" >"$work/fuzz.log" 2>&1 || rc=$?
  last=$(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -n 1 || true)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    summary+=("$t: FAILED (exit $rc) after ${runs:-?} runs")
    echo "::: $t FAILED (exit $rc); last lines of the log:"
    tail -n 40 "$work/fuzz.log"
    found=$(grep -oE "(Test unit written to|artifact_prefix.*; Test unit written to) [^ ]+" "$work/fuzz.log" |
            awk '{print $NF}' || true)
    for f in $found; do echo "::: crash input kept: $f"; done
  else
    summary+=("$t: ok, ${runs:-?} runs, cov ${cov:-?}, ft ${ft:-?}")
  fi
done
echo "::: fuzz summary (${seconds} s per target)"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "run-fuzz.sh: ${#failed[@]} target(s) found a problem: ${failed[*]}" >&2
  exit 1
fi
