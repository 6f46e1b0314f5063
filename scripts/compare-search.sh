#!/usr/bin/env bash
# Measures the default search (sway, yaw, or face-and-sway by the marker's last yaw and
# bearing, docs/docking.md "Search under a current"; its runs are tagged `sway`, printed
# `default`) against the search that always yaws (search_sway_offset_v: 0, the behaviour
# before the sway search),
# under a lateral current, where the marker leaves the view because the vehicle drifts:
#   current-0.04 off      0.04 ± 0.01 m/s, the paper's approach and on/off sway
#   current-0.04 pd       0.04 ± 0.01 m/s, the paper's approach and the pd sway law
#   current-0.05 hold-pd  0.05 ± 0.01 m/s, the approach hold and the pd sway law
# (scenarios/stress/current-0.03.yaml with the velocity edited), N seeds each, two runs at a
# time, and prints a Markdown table. Needs a Release build (scripts/build.sh).
# Usage: scripts/compare-search.sh [seeds] [out_dir]   (default 20, out/compare-search)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-20}"
out="${2:-out/compare-search}"
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "compare-search.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
jobs="$out/jobs.txt"
: >"$jobs"
for vc in 0.04:off 0.04:pd 0.05:hold-pd; do
  v=${vc%%:*}
  cfg=${vc#*:}
  for search in sway yaw; do
    yaml="$out/current-$v-$cfg-$search.yaml"
    sed -e "s/velocity_mps: \[0.0, 0.03, 0.0\]/velocity_mps: [0.0, $v, 0.0]/" -e '/^name:/d' \
      scenarios/stress/current-0.03.yaml >"$yaml"
    printf 'name: current-%s-%s-%s\n' "$v" "$cfg" "$search" >>"$yaml"
    {
      [ "$cfg" != off ] && printf 'controller:\n  sway_law: pd\n'
      printf 'docking:\n'
      [ "$cfg" = hold-pd ] && printf '  approach_hold: true\n  approach_hold_fitness: 0.2\n'
      [ "$search" = yaw ] && printf '  search_sway_offset_v: 0\n'
      true
    } >>"$yaml"
    for s in $(seq 1 "$seeds"); do
      run="$out/current-$v-$cfg-$search-$s"
      [ -f "$run/summary.json" ] || echo "$yaml $run $s" >>"$jobs"  # already run: kept
    done
  done
done
# shellcheck disable=SC2016
xargs -P 2 -L 1 sh -c 'nice -n 10 "$0" simulate "$1" --out "$2" --seed "$3" --no-plots >/dev/null 2>&1 || true' "$bin" <"$jobs"
/usr/bin/python3 - "$out" "$seeds" <<'PY'
import json, statistics as st, sys
out, seeds = sys.argv[1], int(sys.argv[2])
print("| current | config | search | docked | time to dock, median / max (s) | docking attempts, median / max | searches: swayed / yawed / faced and swayed / found the marker | aborted | thrust on a stale pose |")
print("|---|---|---|---|---|---|---|---|---|")
for v, cfg in (("0.04", "off"), ("0.04", "pd"), ("0.05", "hold-pd")):
    for search in ("sway", "yaw"):
        docked, times, attempts, stale, aborted = 0, [], [], 0, 0
        swayed = yawed = faced = found = 0
        for s in range(1, seeds + 1):
            d = f"{out}/current-{v}-{cfg}-{search}-{s}"
            j = json.load(open(d + "/summary.json"))
            stale += j["thrust_on_stale_pose"]
            aborted += j["outcome"] == "aborted"
            if j["outcome"] == "docked":
                docked += 1
                times.append(j["time_to_dock_s"])
                attempts.append(j["docking_attempts"])
            for line in open(d + "/events.log"):
                swayed += "swaying towards it" in line
                yawed += "searching towards" in line
                faced += "to face it" in line
                found += "search -> servoing" in line
        t = f"{st.median(times):.1f} / {max(times):.1f}" if times else "–"
        a = f"{st.median(attempts):g} / {max(attempts)}" if attempts else "–"
        print(f"| {v} m/s | {cfg} | {'default' if search == 'sway' else search} | {docked}/{seeds} | {t} | {a} | {swayed} / {yawed} / {faced} / {found} | {aborted} | {stale} |")
PY
