#!/usr/bin/env bash
# Measures the approach hold (docking.approach_hold, docs/control.md "Sway and yaw hold
# during the approach") under a lateral current of 0.04 and 0.05 m/s (± 0.01 m/s, 40 s,
# scenarios/stress/current-0.03.yaml with the velocity edited) and on the three paper starts,
# over N seeds each, and prints a Markdown table. Needs a Release build (scripts/build.sh).
# The current runs last duration_s (default 150 s, the stress file's; a shorter one makes
# the runs that never dock cheaper: with the hold, docking took ~24 s of simulated time).
# Usage: scripts/compare-approach-hold.sh [seeds] [out_dir] [start_seeds] [duration_s]
#        (default 10 seeds for the currents, 5 for the paper starts, out/compare-approach-hold, 150)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
out="${2:-out/compare-approach-hold}"
start_seeds="${3:-5}"
duration="${4:-150}"
half=$(( (seeds + 1) / 2 ))
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "compare-approach-hold.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
# config name -> the keys appended to the scenario copy (later keys win in these copies)
config_keys() {
  case "$1" in
    off) ;;
    pd) printf 'controller:\n  sway_law: pd\n' ;;
    hold) printf 'docking:\n  approach_hold: true\n  approach_hold_fitness: 0.2\n' ;;
    hold-pd) printf 'controller:\n  sway_law: pd\ndocking:\n  approach_hold: true\n  approach_hold_fitness: 0.2\n' ;;
  esac
}
run() {  # scenario-yaml name config seeds
  local src="$1" name="$2" cfg="$3" n="$4" yaml="$out/$2-$3.yaml"
  grep -v '^name:' "$src" >"$yaml"
  printf 'name: %s-%s\n' "$name" "$cfg" >>"$yaml"
  config_keys "$cfg" >>"$yaml"
  for s in $(seq 1 "$n"); do
    [ -f "$out/$name-$cfg-$s/summary.json" ] && continue  # already run (rerun: delete out_dir)
    nice -n 10 "$bin" simulate "$yaml" --out "$out/$name-$cfg-$s" --seed "$s" --no-plots >/dev/null 2>&1 || true
  done
}
for v in 0.04 0.05; do
  sed -e "s/velocity_mps: \[0.0, 0.03, 0.0\]/velocity_mps: [0.0, $v, 0.0]/" -e "s/^duration_s: .*/duration_s: $duration/" \
    scenarios/stress/current-0.03.yaml >"$out/current-$v.src.yaml"
  for cfg in off hold-pd; do run "$out/current-$v.src.yaml" "current-$v" "$cfg" "$seeds"; done
done
for v in 0.04; do  # the parts alone: the damped sway law without the hold, the hold without it
  for cfg in pd hold; do run "$out/current-$v.src.yaml" "current-$v" "$cfg" "$half"; done
done
for sc in dock-front dock-left dock-right; do
  for cfg in hold-pd hold; do run "scenarios/$sc.yaml" "$sc" "$cfg" "$start_seeds"; done
done
/usr/bin/python3 - "$out" "$seeds" "$start_seeds" <<'PY'
import csv, json, math, statistics as st, sys
out, seeds, start_seeds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
print("| scenario | config | docked | time to dock, median / max (s) | docking attempts, median / max | \\|y\\| of the marker at servoing's start, median / max (mm) | thrust on a stale pose |")
print("|---|---|---|---|---|---|---|")
half = (seeds + 1) // 2
rows = [("current-0.04", "off", seeds), ("current-0.04", "pd", half), ("current-0.04", "hold", half),
        ("current-0.04", "hold-pd", seeds), ("current-0.05", "off", seeds), ("current-0.05", "hold-pd", seeds)]
rows += [(sc, c, start_seeds) for sc in ("dock-front", "dock-left", "dock-right") for c in ("hold", "hold-pd")]
for sc, cfg, n in rows:
    docked, times, attempts, ys, stale, ran = 0, [], [], [], 0, 0
    for s in range(1, n + 1):
        d = f"{out}/{sc}-{cfg}-{s}"
        try:
            summ = json.load(open(d + "/summary.json"))
        except OSError:
            continue
        ran += 1
        if summ.get("outcome") == "docked":
            docked += 1
            times.append(summ["time_to_dock_s"])
        attempts.append(summ.get("docking_attempts", 0))
        stale += summ.get("thrust_on_stale_pose", 0)
        prev = None
        for r in csv.DictReader(open(d + "/telemetry.csv")):
            if prev == "approach" and r["state"] == "servoing":
                ys.append(abs(float(r["true_y_m"])))
                break
            prev = r["state"]
    t = f"{st.median(times):.1f} / {max(times):.1f}" if times else "–"
    a = f"{st.median(attempts):.0f} / {max(attempts)}" if attempts else "–"
    y = f"{1e3 * st.median(ys):.0f} / {1e3 * max(ys):.0f}" if ys else "–"
    print(f"| {sc} | {cfg} | {docked}/{ran} | {t} | {a} | {y} | {stale} |")

# The vehicle's arrival in servoing (truth, W) and when the hold started (events.log).
print()
print("| scenario | config | hold start, median (min–max) s | vehicle's sideways offset in W at servoing's start, median (max) mm | its sideways speed then, median (max) mm/s |")
print("|---|---|---|---|---|")
for sc, cfg, n in [("current-0.04", "off", seeds), ("current-0.04", "hold-pd", seeds),
                   ("current-0.05", "off", seeds), ("current-0.05", "hold-pd", seeds)]:
    hs, ys, vs = [], [], []
    for s in range(1, n + 1):
        d = f"{out}/{sc}-{cfg}-{s}"
        try:
            rows = list(csv.DictReader(open(d + "/telemetry.csv")))
        except OSError:
            continue
        for line in open(d + "/events.log"):
            if " hold: " in line:
                hs.append(float(line.split()[0]))
                break
        for i, r in enumerate(rows):
            if r["state"] == "servoing":
                a = rows[i - 15]  # 0.5 s before
                ys.append(1e3 * float(r["veh_y_m"]))
                vs.append(1e3 * (float(r["veh_y_m"]) - float(a["veh_y_m"])) / (float(r["t_s"]) - float(a["t_s"])))
                break
    h = f"{st.median(hs):.1f} ({min(hs):.1f}–{max(hs):.1f})" if hs else "–"
    if ys:
        print(f"| {sc} | {cfg} | {h} | {st.median(ys):.0f} ({max(ys):.0f}) | {st.median(vs):.0f} ({max(vs):.0f}) |")

# How good the sub-detection poses of the approach are (the runs without the hold).
yaw, dy, side, n_side, yaw_det = [], [], 0, 0, []
for v in ("0.04", "0.05"):
    for s in range(1, seeds + 1):
        try:
            rows = list(csv.DictReader(open(f"{out}/current-{v}-off-{s}/telemetry.csv")))
        except OSError:
            continue
        for r in rows:
            if r["state"] != "approach" or r["fitness"] == "nan":
                continue
            f = float(r["fitness"])
            e_yaw = math.degrees(float(r["est_yaw_rad"]) - float(r["true_yaw_rad"]))
            if 0.2 <= f < 0.5:
                yaw.append(e_yaw)
                dy.append(1e3 * (float(r["est_y_m"]) - float(r["true_y_m"])))
                ty, ey = float(r["true_y_m"]), float(r["est_y_m"])
                if abs(ty) > 0.02:
                    n_side += 1
                    side += (ty > 0) == (ey > 0)
            elif f >= 0.5 and r["detected"] == "1":
                yaw_det.append(e_yaw)
q = lambda v, p: sorted(v)[int(p * (len(v) - 1))]
if yaw:
    print()
    print(f"approach frames with 0.2 <= F < 0.5 (runs without the hold): {len(yaw)}; marker's side right in {side} of {n_side} "
          f"with |y| > 20 mm; y error median {st.median(dy):.0f} mm (p10 {q(dy, .1):.0f}, p90 {q(dy, .9):.0f}); "
          f"yaw error median {st.median(yaw):.1f} deg (p10 {q(yaw, .1):.1f}, p90 {q(yaw, .9):.1f})")
if yaw_det:
    print(f"approach detections: {len(yaw_det)}; yaw error median {st.median(yaw_det):.1f} deg (p90 {q(yaw_det, .9):.1f})")
PY
