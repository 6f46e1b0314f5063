#!/usr/bin/env bash
# Cross-builds the SIMD layer, its kernels and the kernel-equivalence harness for aarch64
# (Debian's g++-aarch64-linux-gnu) and runs the harness under qemu-aarch64 on a Cortex-A72, the
# Raspberry Pi 4 of a BlueROV2 (NEON; docs/simd.md "aarch64"). The kernels take raw rows and
# build without OpenCV; Highway's arm64 library comes from Debian's libhwy-dev:arm64 and
# libhwy1:arm64, unpacked into the build folder (no arm64 package is installed on the host, so
# the host's libc is not tied to arm64's); GoogleTest is built from the host's /usr/src/googletest.
#
# Usage: scripts/cross-aarch64.sh [BUILD_DIR]     (default build/aarch64)
# Needs: g++-aarch64-linux-gnu qemu-user googletest (apt-get install), and apt knowing arm64
# packages: `dpkg --add-architecture arm64 && apt-get update` (once, as root).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/aarch64}
cxx=aarch64-linux-gnu-g++
cpu=${STEREODOCK_QEMU_CPU:-cortex-a72}
start=$(date +%s)

for tool in "$cxx" qemu-aarch64; do
  command -v "$tool" >/dev/null || { echo "cross-aarch64.sh: $tool missing (apt-get install g++-aarch64-linux-gnu qemu-user)" >&2; exit 1; }
done
gtest_src=/usr/src/googletest/googletest
[ -f "$gtest_src/src/gtest-all.cc" ] || { echo "cross-aarch64.sh: $gtest_src missing (apt-get install googletest)" >&2; exit 1; }
mkdir -p "$out"

# Highway for arm64, unpacked from Debian's packages.
sysroot=$out/sysroot
if [ ! -f "$sysroot/usr/lib/aarch64-linux-gnu/libhwy.so" ]; then
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "cross-aarch64.sh: apt does not know arm64 packages: run 'dpkg --add-architecture arm64 && apt-get update' as root" >&2
    exit 1
  fi
  mkdir -p "$out/debs" "$sysroot"
  (cd "$out/debs" && apt-get download libhwy-dev:arm64 libhwy1:arm64)
  for deb in "$out"/debs/*.deb; do dpkg-deb -x "$deb" "$sysroot"; done
fi

# Eigen (header-only; the renderer's kernels include render/render_math.h) from the host's headers.
flags=(-std=c++20 -O2 -Wall -Wextra -Wpedantic -Wshadow=local -Werror -I"$root" -isystem "$sysroot/usr/include"
  -isystem /usr/include/eigen3)

# GoogleTest, once per build folder.
if [ ! -f "$out/libgtest.a" ]; then
  echo "building GoogleTest for aarch64"
  "$cxx" -std=c++20 -O2 -isystem "$gtest_src/include" -I"$gtest_src" -c "$gtest_src/src/gtest-all.cc" -o "$out/gtest-all.o"
  "$cxx" -std=c++20 -O2 -isystem "$gtest_src/include" -c "$gtest_src/src/gtest_main.cc" -o "$out/gtest_main.o"
  aarch64-linux-gnu-ar rcs "$out/libgtest.a" "$out/gtest-all.o" "$out/gtest_main.o"
fi

# The layer, every kernel written with it, and the harness.
sources=(
  stereodock/common/simd.cc
  stereodock/estimation/fitness_section.cc
  stereodock/estimation/frame_digest.cc
  stereodock/render/box_kernel.cc
  stereodock/render/upsample_kernel.cc
  stereodock/vision/hue_kernel.cc
  tests/common/simd_equivalence_test.cc
)
objects=()
for src in "${sources[@]}"; do
  obj=$out/obj/${src%.cc}.o
  mkdir -p "$(dirname "$obj")"
  echo "compiling $src"
  # As stereodock/CMakeLists.txt: the float kernels round as their references (no FMA contraction).
  extra=()
  case "$src" in
    stereodock/estimation/fitness_section.cc | stereodock/render/*_kernel.cc) extra=(-ffp-contract=off) ;;
  esac
  "$cxx" "${flags[@]}" "${extra[@]}" -isystem "$gtest_src/include" -c "$root/$src" -o "$obj"
  objects+=("$obj")
done
"$cxx" "${objects[@]}" "$out/libgtest.a" -L"$sysroot/usr/lib/aarch64-linux-gnu" -lhwy -lpthread \
  -o "$out/simd_equivalence_test"
build_end=$(date +%s)

echo "running the kernel-equivalence harness under qemu-aarch64 -cpu $cpu"
QEMU_LD_PREFIX=/usr/aarch64-linux-gnu LD_LIBRARY_PATH="$sysroot/usr/lib/aarch64-linux-gnu" \
  qemu-aarch64 -cpu "$cpu" "$out/simd_equivalence_test"
end=$(date +%s)
echo "cross-aarch64.sh: build $(( build_end - start )) s, tests $(( end - build_end )) s"
