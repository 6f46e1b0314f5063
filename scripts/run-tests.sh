#!/usr/bin/env bash
# Quick-start command 2: installs the dependencies, builds, and runs the whole test suite.
# Usage: scripts/run-tests.sh [release|asan]   (default release; CI runs both, see .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
scripts/install-deps.sh --test-data   # with opencv-doc's photographs for the calibrate test
scripts/build.sh "$config"
if [ "$config" = asan ]; then
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi
ctest --test-dir "build/$config" --output-on-failure -j "${STEREODOCK_TEST_JOBS:-2}" --timeout 1800
