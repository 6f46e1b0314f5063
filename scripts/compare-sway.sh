#!/usr/bin/env bash
# Compares the paper's on/off sway law with the damped one (controller.sway_law: pd,
# docs/control.md "Sway with damping") on the three paper starts and a 40 s regulation,
# over N seeds each, and prints a Markdown table. Needs a Release build (scripts/build.sh).
# Usage: scripts/compare-sway.sh [seeds] [out_dir]     (default 10 seeds, out/compare-sway)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
out="${2:-out/compare-sway}"
bin=build/release/bin/stereodock
[ -x "$bin" ] || { echo "compare-sway.sh: $bin missing; run scripts/build.sh" >&2; exit 2; }
mkdir -p "$out"
for law in on_off pd; do
  for sc in dock-front dock-left dock-right regulate; do
    yaml="$out/$sc-$law.yaml"
    # the shipped scenario with the sway law replaced (later keys win in this copy)
    grep -v '^name:' "scenarios/$sc.yaml" | grep -v '^controller:' >"$yaml"
    printf 'name: %s-%s\ncontroller:\n  sway_law: %s\n' "$sc" "$law" "$law" >>"$yaml"
    [ "$sc" = regulate ] && sed -i 's/^duration_s: .*/duration_s: 40/' "$yaml"
    for s in $(seq 1 "$seeds"); do
      "$bin" simulate "$yaml" --out "$out/$sc-$law-$s" --seed "$s" >/dev/null 2>&1 || true
    done
  done
done
/usr/bin/python3 - "$out" "$seeds" <<'PY'
import csv, json, math, statistics as st, sys
out, seeds = sys.argv[1], int(sys.argv[2])
print(f"| start | sway law | docked | time to dock, median / max (s) | docking attempts, median / max | RMS / max \\|e_y\\| after 10 s (mm) |")
print("|---|---|---|---|---|---|")
for sc in ["dock-front", "dock-left", "dock-right", "regulate"]:
    for law in ["on_off", "pd"]:
        docked, times, attempts, rms, mx = 0, [], [], [], []
        for s in range(1, seeds + 1):
            d = f"{out}/{sc}-{law}-{s}"
            try:
                summ = json.load(open(d + "/summary.json"))
            except OSError:
                continue
            if summ.get("outcome") == "docked":
                docked += 1
                times.append(summ["time_to_dock_s"])
            attempts.append(summ.get("docking_attempts", 0))
            ys = [float(r["true_ey_m"]) for r in csv.DictReader(open(d + "/telemetry.csv"))
                  if float(r["t_s"]) >= 10.0 and r["state"] in ("servoing", "docking", "docked")]
            ys = [y for y in ys if math.isfinite(y)]
            if ys:
                rms.append(math.sqrt(sum(y * y for y in ys) / len(ys)))
                mx.append(max(abs(y) for y in ys))
        t = f"{st.median(times):.1f} / {max(times):.1f}" if times else "–"
        a = f"{st.median(attempts):.0f} / {max(attempts)}" if attempts and sc != "regulate" else "–"
        dk = f"{docked}/{seeds}" if sc != "regulate" else "(regulation)"
        e = f"{1e3 * st.median(rms):.1f} / {1e3 * max(mx):.1f}" if rms else "–"
        print(f"| {sc} | {law} | {dk} | {t} | {a} | {e} |")
PY
