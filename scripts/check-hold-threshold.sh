#!/usr/bin/env bash
# What the estimator's best pose scores when the marker is NOT in view, under the stress
# suite's disturbances: the approach hold (docking.approach_hold) steers sway on any fresh
# pose with F >= approach_hold_fitness (0.2), so an empty view must stay well below it
# (docs/control.md "Sway and yaw hold during the approach"). Each run is dock-front or a
# stress scenario with the vehicle turned away from the marker (yaw 180, 90, -90 deg: the end
# wall with its T target, the side walls), the hold on, 12 s, seeds 1-2; the table lists the
# largest F over all frames, its 99th percentile, and the periods the hold steered (0 wanted).
# The last rows put three coloured balls (scenario distractors) into the empty view: they reach
# F 0.32, and the hold's second test (docking.approach_hold_min_cover: every sphere of the pose
# partly on its colour in both cameras) is what keeps it from steering on them.
# Usage: scripts/check-hold-threshold.sh [out_dir]   (default out/check-hold-threshold)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/check-hold-threshold}"
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "check-hold-threshold.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
: >"$out/jobs.txt"
for src in dock-front stress/bubbles-640 stress/noise-32 stress/turbid-1.0 stress/dim-0.075; do
  for yaw in 180 90 -90; do
    n="$(basename "$src")-yaw$yaw"
    sed -e "s/^  yaw_deg: 0/  yaw_deg: $yaw/" -e 's/^duration_s: .*/duration_s: 12/' -e '/^name:/d' \
      "scenarios/$src.yaml" >"$out/$n.yaml"
    printf 'name: %s\ndocking:\n  approach_hold: true\n  approach_hold_fitness: 0.2\n' "$n" >>"$out/$n.yaml"
    for s in 1 2; do echo "$out/$n.yaml $out/$n-s$s $s" >>"$out/jobs.txt"; done
  done
done
# Coloured balls in the empty view (the three sphere colours, 20 mm, spread 0.2-0.5 m apart,
# not in the marker's layout), 1.05 m ahead of the vehicle turned away (yaw 180 deg).
n=distractors-yaw180
sed -e 's/^  yaw_deg: 0/  yaw_deg: 180/' -e 's/^duration_s: .*/duration_s: 12/' -e '/^name:/d' \
  scenarios/dock-front.yaml >"$out/$n.yaml"
cat >>"$out/$n.yaml" <<YAML
name: $n
docking:
  approach_hold: true
  approach_hold_fitness: 0.2
disturbances:
  distractors:
    - {start_s: 0, duration_s: 12, position_m: [-1.2, 0.22, 0.35], radius_m: 0.02, colour: red}
    - {start_s: 0, duration_s: 12, position_m: [-1.2, -0.24, 0.45], radius_m: 0.02, colour: green}
    - {start_s: 0, duration_s: 12, position_m: [-1.2, 0.05, 0.25], radius_m: 0.02, colour: blue}
YAML
for s in 1 2; do echo "$out/$n.yaml $out/$n-s$s $s" >>"$out/jobs.txt"; done
# shellcheck disable=SC2016
xargs -P 2 -L 1 sh -c '"$0" simulate "$1" --out "$2" --seed "$3" --no-plots --quiet >/dev/null 2>&1' "$bin" <"$out/jobs.txt"
/usr/bin/python3 - "$out" <<'PY'
import csv, glob, os, sys
out = sys.argv[1]
print("| view | frames | max F | p99 F | periods the hold steered | detections |")
print("|---|---|---|---|---|---|")
for d in sorted(p for p in glob.glob(out + "/*") if os.path.isdir(p)):
    t = list(csv.DictReader(open(d + "/telemetry.csv")))
    f = sorted(float(r["fitness"]) for r in t if r["estimated"] == "1")
    hold = sum(r["state"] == "approach" and r["pose_used"] == "1" for r in t)
    det = sum(r["detected"] == "1" for r in t)
    print(f"| {os.path.basename(d)} | {len(f)} | {f[-1]:.3f} | {f[int(0.99 * (len(f) - 1))]:.3f} | {hold} | {det} |")
PY
