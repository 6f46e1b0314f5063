#!/usr/bin/env bash
# Compares the scene renderer of git revision REV with the working tree's, image for image,
# on the fixed set of stereo pairs of bench/render_check/render_check.cc (docs/rendering.md).
# Builds REV's library (one, or one per module) in build/compare-render-<sha>/ (from
# `git archive`, tests and benchmarks off) and the check driver against it; the working
# tree's driver is build/release/bin/stereodock_render_check (scripts/build.sh). Prints, per
# image, how many pixels differ and by how much (DN), and exits 1 if any does.
# Usage: scripts/compare-render.sh REV [out_dir]   (default out/compare-render)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 REV [out_dir]" >&2; exit 2; }
sha=$(git rev-parse --short "$1^{commit}")
out="${2:-out/compare-render}"
new=build/release/bin/stereodock_render_check
[ -x "$new" ] || { echo "compare-render.sh: $new missing; run scripts/build.sh" >&2; exit 2; }
wt="build/compare-render-$sha"
if [ ! -x "$wt/render_check" ]; then
  rm -rf "$wt" && mkdir -p "$wt/src"
  git archive "$sha" | tar -x -C "$wt/src"
  cmake -S "$wt/src" -B "$wt/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSTEREODOCK_BUILD_TESTS=OFF -DSTEREODOCK_BUILD_BENCH=OFF >/dev/null
  # One library (libstereodock.a) before the modules became libraries of their own
  # (libstereodock_<module>.a, built by stereodock_libraries).
  target=stereodock
  git cat-file -e "$sha:cmake/StereodockModules.cmake" 2>/dev/null && target=stereodock_libraries
  cmake --build "$wt/build" --target "$target" -j "${STEREODOCK_JOBS:-$(nproc)}" >/dev/null
  c++ -std=c++20 -O2 -fopenmp -I"$wt/src" -isystem /usr/include/eigen3 -isystem /usr/include/opencv4 \
    bench/render_check/render_check.cc -Wl,--start-group "$wt"/build/stereodock/libstereodock*.a -Wl,--end-group \
    -lopencv_calib3d -lopencv_videoio -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -lyaml-cpp \
    -o "$wt/render_check"
fi
rm -rf "$out/base" "$out/new" && mkdir -p "$out/base" "$out/new"
"$wt/render_check" --out "$out/base" >/dev/null
"$new" --out "$out/new" >/dev/null
/usr/bin/python3 - "$out" "$sha" <<'PY'
import glob, os, sys
import numpy as np
from PIL import Image
out, sha = sys.argv[1], sys.argv[2]
files = sorted(glob.glob(f"{out}/base/*.png"))
total = worst = 0
for f in files:
    a = np.asarray(Image.open(f)).astype(int)
    b = np.asarray(Image.open(os.path.join(out, "new", os.path.basename(f)))).astype(int)
    d = np.abs(a - b).max(axis=2)
    n = int((d > 0).sum())
    total += n
    worst = max(worst, int(d.max()))
    if n:
        print(f"{os.path.basename(f)}: {n} pixels differ, max {d.max()} DN, {(d > 8).sum()} by more than 8 DN")
print(f"{len(files)} images of {sha} against the working tree: {total} pixels differ, max {worst} DN")
sys.exit(1 if total else 0)
PY
