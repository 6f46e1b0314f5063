#!/usr/bin/env bash
# The paper's on/off sway law against the damped one (controller.sway_law: pd, docs/control.md
# "Sway with damping") on stress scenarios (scenarios/stress/), N seeds each, two runs at a
# time; prints a Markdown table. Runs already in out_dir are kept. Needs a Release build.
# Usage: scripts/compare-sway-stress.sh [seeds] [out_dir] [scenario ...]
#        (default 20, out/compare-sway-stress, bubbles-640 current-0.03)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-20}"
out="${2:-out/compare-sway-stress}"
shift $(( $# < 2 ? $# : 2 ))
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(bubbles-640 current-0.03)
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "compare-sway-stress.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
jobs="$out/jobs.txt"
: >"$jobs"
for sc in "${scenarios[@]}"; do
  [ -f "scenarios/stress/$sc.yaml" ] || { echo "compare-sway-stress.sh: no scenarios/stress/$sc.yaml" >&2; exit 2; }
  for law in on_off pd; do
    yaml="$out/$sc-$law.yaml"
    # the shipped scenario with the sway law replaced; a scenario with its own controller
    # section is refused rather than silently merged
    if grep -q '^controller:' "scenarios/stress/$sc.yaml"; then
      echo "compare-sway-stress.sh: $sc sets its own controller; not supported" >&2
      exit 2
    fi
    grep -v '^name:' "scenarios/stress/$sc.yaml" >"$yaml"
    printf 'name: %s-%s\ncontroller:\n  sway_law: %s\n' "$sc" "$law" "$law" >>"$yaml"
    for s in $(seq 1 "$seeds"); do
      run="$out/$sc-$law-$s"
      [ -f "$run/summary.json" ] || echo "$yaml $run $s" >>"$jobs"
    done
  done
done
# shellcheck disable=SC2016
xargs -P 2 -L 1 sh -c '"$0" simulate "$1" --out "$2" --seed "$3" --no-plots >/dev/null 2>&1 || true' "$bin" <"$jobs"
/usr/bin/python3 - "$out" "$seeds" "${scenarios[@]}" <<'PY'
import json, statistics as st, sys
out, seeds, scenarios = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
print("| scenario | sway law | docked | time to dock, median / max (s) | docking attempts, median / max | lost-marker time, median / max (s) | RMS e_y while docking, median over runs (mm) | thrust on a stale pose |")
print("|---|---|---|---|---|---|---|---|")
for sc in scenarios:
    for law in ("on_off", "pd"):
        docked, times, attempts, lost, rms, stale = 0, [], [], [], [], 0
        for s in range(1, seeds + 1):
            j = json.load(open(f"{out}/{sc}-{law}-{s}/summary.json"))
            stale += j["thrust_on_stale_pose"]
            lost.append(j["lost_marker_s"])
            if j["outcome"] == "docked":
                docked += 1
                times.append(j["time_to_dock_s"])
                attempts.append(j["docking_attempts"])
                for ph in j["phases"]:
                    if ph["phase"] == "docking":
                        rms.append(ph["rms_y_mm"])
        t = f"{st.median(times):.1f} / {max(times):.1f}" if times else "–"
        a = f"{st.median(attempts):g} / {max(attempts)}" if attempts else "–"
        r = f"{st.median(rms):.1f}" if rms else "–"
        print(f"| {sc} | {law} | {docked}/{seeds} | {t} | {a} | {st.median(lost):.1f} / {max(lost):.1f} | {r} | {stale} |")
PY
