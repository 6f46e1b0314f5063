#!/usr/bin/env bash
# Installs everything stereodock needs to build, test and plot, from Debian 12 packages only.
# Safe to run twice: apt-get skips what is already installed. Run as root (or with sudo).
# Usage: scripts/install-deps.sh [--test-data] [--cross-aarch64]
#   --test-data  also the packages that only tests read (scripts/run-tests.sh, and so CI,
#                passes it): opencv-doc, for OpenCV's stereo chessboard photographs in
#                /usr/share/doc/opencv-doc/examples/data (tests/apps/cli_calibrate_photos_test.cc,
#                docs/cameras.md). A 96 MB download (104 MB with libjs-mathjax, fonts-mathjax,
#                libjs-jquery) and 320 MB installed for 0.7 MB of photographs: not needed to build
#                or run stereodock, so not installed without the flag; the test skips without it.
#                And slurm-wlm, munge and parallel for the campaign tests (ctest campaign.slurm,
#                campaign.parallel; tests/campaign/campaign_test.sh starts its own single-node
#                Slurm on loopback; docs/campaigns.md): skipped, saying so, without them.
#   --cross-aarch64  the aarch64 cross compiler and qemu-user for scripts/cross-aarch64.sh (the
#                SIMD kernels' NEON paths and the estimator's tests under emulation,
#                docs/simd.md "aarch64"; CI runs it), and arm64 as a foreign architecture so
#                that apt can download the arm64 packages of Highway and OpenCV (unpacked into
#                the build folder, not installed).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libhwy-dev
  libopencv-dev libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libopencv-calib3d-dev libopencv-videoio-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  clang libclang-rt-14-dev libomp-dev
)
test_data_packages=(opencv-doc slurm-wlm munge parallel)
cross_packages=(g++-aarch64-linux-gnu qemu-user)
test_data=false
cross=false
for arg in "$@"; do
  case "$arg" in
    --test-data) packages+=("${test_data_packages[@]}"); test_data=true ;;
    --cross-aarch64) packages+=("${cross_packages[@]}"); cross=true ;;
    *) echo "usage: $0 [--test-data] [--cross-aarch64]" >&2; exit 2 ;;
  esac
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps.sh: run as root (or install sudo)" >&2; exit 1; fi
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if $cross && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "install-deps.sh: adding arm64 as a foreign architecture (apt-get download of the arm64 packages of Highway and OpenCV)"
  $SUDO dpkg --add-architecture arm64
  arm64_added=true
else
  arm64_added=false
fi
if [ ${#missing[@]} -eq 0 ] && ! $arm64_added; then
  echo "install-deps.sh: all ${#packages[@]} packages already installed"
else
  echo "install-deps.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# The photographs themselves: an image whose dpkg excludes /usr/share/doc (path-exclude in
# /etc/dpkg/dpkg.cfg.d/) installs opencv-doc without them, and the test would skip, not run.
photo=/usr/share/doc/opencv-doc/examples/data/left01.jpg
if $test_data && [ ! -f "$photo" ]; then
  echo "install-deps.sh: opencv-doc is installed but $photo is not there (dpkg path-exclude?)" >&2
  exit 1
fi
