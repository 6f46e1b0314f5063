#!/usr/bin/env bash
# Yaw pushes of growing size while regulating: scenarios/regulate-push-yaw-30.yaml with its one
# push at 20 s scaled to each size (all over 1 s, so the size in degrees is also the rate in
# deg/s), 30 s, seed 1. Prints per size the frames without a detection in 20-23 s, the largest
# true yaw of the marker in H, the time the marker was lost in all, and how it was lost and
# found (docs/docking.md "Why a marker lost mid-view while the vehicle turns is searched too").
# Usage: scripts/compare-yaw-push.sh [out_dir] [sizes_deg...]   (default out/compare-yaw-push, 15 18 20 22 25 30 40)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/compare-yaw-push}"
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(15 18 20 22 25 30 40)
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "compare-yaw-push.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
: >"$out/jobs.txt"
for deg in "${sizes[@]}"; do
  sed -e "s/yaw_deg: 30, duration_s: 1.0}/yaw_deg: $deg, duration_s: 1.0}/" -e 's/^duration_s: 50/duration_s: 30/' \
    -e "s/^name: .*/name: push-yaw-$deg/" scenarios/regulate-push-yaw-30.yaml >"$out/push-$deg.yaml"
  echo "$out/push-$deg.yaml $out/push-$deg" >>"$out/jobs.txt"
done
# shellcheck disable=SC2016
xargs -P 2 -L 1 sh -c '"$0" simulate "$1" --out "$2" --no-plots --quiet >/dev/null 2>&1' "$bin" <"$out/jobs.txt"
/usr/bin/python3 - "$out" "${sizes[@]}" <<'PY'
import csv, json, math, sys
out, sizes = sys.argv[1], sys.argv[2:]
print("| push | frames without detection, 20-23 s | max true yaw | lost in all | what happened |")
print("|---|---|---|---|---|")
for deg in sizes:
    d = f"{out}/push-{deg}"
    t = list(csv.DictReader(open(d + "/telemetry.csv")))
    s = json.load(open(d + "/summary.json"))
    push = [r for r in t if 20.0 <= float(r["t_s"]) <= 23.0]
    undet = sum(r["detected"] != "1" for r in push)
    yaw = max(abs(math.degrees(float(r["true_yaw_rad"]))) for r in push)
    ev = [l.split(": ", 2)[-1].strip() for l in open(d + "/events.log") if "transition" in l and float(l.split()[0]) > 19]
    what = "; ".join(e.split(":")[0] for e in ev) or "never lost for 1 s"
    print(f"| {deg}° in 1 s | {undet} | {yaw:.1f}° | {s['lost_marker_s']:.1f} s | {what} |")
PY
