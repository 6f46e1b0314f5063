#!/usr/bin/env bash
# An approach through a calibrated rig, rendered by our simulator and replayed by
# `stereodock run` as a recorded image sequence (docs/validation.md "An approach through the
# validation rig"). 1) `stereodock simulate SCENARIO --calib CALIB --record OUT/frames`
# renders both cameras and closes the loop on them; 2) `stereodock run` replays the PNG
# sequences through the same calibration with a real-time budget per frame (the docking loop
# on recorded images: no truth reaches it); 3) scripts/replay_compare.py joins the replay's
# estimates with the simulator's truth frame by frame and prints detection and error after
# the first second. Exit 0 whatever the figures; the test ReplayApproach.* asserts them.
# Usage: scripts/replay-approach.sh [OUT] [CALIB] [SCENARIO] [extra `run` options...]
#   defaults: out/replay-approach, ../shared/validation/calib.yaml,
#             scenarios/approach-validation-rig.yaml; `run` gets --budget-ms 33 unless
#             extra options are given (e.g. --generations 100 for a reproducible replay).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/replay-approach}"
calib="${2:-../shared/validation/calib.yaml}"
scenario="${3:-scenarios/approach-validation-rig.yaml}"
shift $(( $# < 3 ? $# : 3 ))
extra=("$@")
[ ${#extra[@]} -gt 0 ] || extra=(--budget-ms 33)
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "replay-approach.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
[ -f "$calib" ] || { echo "replay-approach.sh: no calibration at $calib" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"
"$bin" simulate "$scenario" --calib "$calib" --record "$out/frames" --out "$out/sim" --no-plots --quiet
"$bin" run --left "$out/frames/left/%06d.png" --right "$out/frames/right/%06d.png" --calib "$calib" \
  --scenario "$scenario" --out "$out/replay" --no-plots --quiet "${extra[@]}"
/usr/bin/python3 scripts/replay_compare.py "$out/sim/telemetry.csv" "$out/replay/telemetry.csv" --out "$out/replay_errors.csv"
