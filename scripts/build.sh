#!/usr/bin/env bash
# Configures and builds stereodock. Usage: scripts/build.sh [release|asan]
#   release: build/release, -O3, the configuration users run and benchmarks measure.
#   asan:    build/asan, AddressSanitizer + UndefinedBehaviorSanitizer, -O1 -g1 (line tables
#            only: the reports' stack traces keep their file:line, and the build is about a
#            third faster than with full -g, which does not change the generated code).
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
jobs="${STEREODOCK_JOBS:-$(nproc)}"
case "$config" in
  release)
    cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTEREODOCK_WERROR=ON ;;
  asan)
    cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTEREODOCK_SANITIZE=ON \
      -DSTEREODOCK_BUILD_BENCH=OFF -DSTEREODOCK_WERROR=ON ;;
  *) echo "usage: $0 [release|asan]" >&2; exit 2 ;;
esac
cmake --build "build/$config" -j "$jobs"
