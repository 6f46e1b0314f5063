#!/usr/bin/env bash
# Compares the closed loop and the camera runtime of two `stereodock` binaries output for
# output (docs/architecture.md "Data flow of one control period"): `simulate` on a set of
# short scenarios (faults, the blob estimator, a push, a whole docking) and `run` on a
# recording that OLD's `simulate --record` wrote. Fixed generation counts, so every run is
# deterministic; the wall-clock fields are masked before comparing (the `estimator_ms`
# column; `wall_time_s`, `wall_s`, `realtime_factor`, `mean_estimator_ms` in summary.json).
# telemetry.csv, events.log and summary.json must then be byte-identical; a time-budget run
# (not deterministic) is only checked for the same CSV header. Prints one line per output
# and exits 1 if any differs.
# Usage: scripts/compare-telemetry.sh OLD_BIN [NEW_BIN] [OUT]
#   NEW_BIN defaults to build/release/bin/stereodock, OUT to out/compare-telemetry.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 OLD_BIN [NEW_BIN] [OUT]" >&2; exit 2; }
old="$1"
new="${2:-build/release/bin/stereodock}"
out="${3:-out/compare-telemetry}"
for b in "$old" "$new"; do [ -x "$b" ] || { echo "compare-telemetry.sh: $b missing" >&2; exit 2; }; done
mkdir -p "$out/scenarios"
# name  scenario  duration_s (the file's own when empty)
cases=(
  "dock-front dock-front ''"
  "nan dock-front-nan 11"
  "drops dock-front-drops 15"
  "black dock-front-black 12"
  "disconnect dock-front-disconnect 12"
  "lost dock-front-lost 19"
  "blob dock-front-blob ''"
  "push-y regulate-push-y 24"
  "thruster dock-front-thruster 12"
)
scenario_of() {  # name scenario duration -> path of the scenario to run
  local f="scenarios/$2.yaml"
  if [ "$3" != "''" ]; then
    f="$out/scenarios/$1.yaml"
    sed "s/^duration_s: .*/duration_s: $3/" "scenarios/$2.yaml" > "$f"
  fi
  echo "$f"
}
mask() {  # DIR -> DIR/masked.{csv,json}
  /usr/bin/python3 - "$1" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
with open(os.path.join(d, "telemetry.csv")) as f:
    rows = list(csv.reader(f))
k = rows[0].index("estimator_ms")
with open(os.path.join(d, "masked.csv"), "w") as f:
    for r in rows:
        f.write(",".join(r[:k] + r[k + 1:]) + "\n")
j = json.load(open(os.path.join(d, "summary.json")))
for key in ("wall_time_s", "wall_s", "realtime_factor", "mean_estimator_ms"):
    j.pop(key, None)
json.dump(j, open(os.path.join(d, "masked.json"), "w"), indent=1)
PY
}
status=0
same() {  # label a b
  if cmp -s "$2" "$3"; then echo "identical  $1"; else echo "DIFFERENT  $1"; status=1; fi
}
compare_dirs() {  # label dirA dirB
  mask "$2"; mask "$3"
  same "$1 telemetry.csv (estimator_ms masked)" "$2/masked.csv" "$3/masked.csv"
  same "$1 events.log" "$2/events.log" "$3/events.log"
  same "$1 summary.json (wall-clock fields masked)" "$2/masked.json" "$3/masked.json"
}
for c in "${cases[@]}"; do
  read -r name scen dur <<<"$c"
  f=$(scenario_of "$name" "$scen" "$dur")
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    rm -rf "$out/$side/$name"
    "$bin" simulate "$f" --out "$out/$side/$name" --no-plots --quiet >/dev/null
  done
  compare_dirs "simulate $name" "$out/old/$name" "$out/new/$name"
done
# A time budget: not deterministic; the same columns.
for side in old new; do
  bin=$old; [ $side = new ] && bin=$new
  rm -rf "$out/$side/budget"
  "$bin" simulate "$(scenario_of budget dock-front 6)" --budget-ms 33 --out "$out/$side/budget" --no-plots --quiet >/dev/null
done
same "simulate budget (33 ms) telemetry.csv header" <(head -1 "$out/old/budget/telemetry.csv") <(head -1 "$out/new/budget/telemetry.csv")
echo "           budget: $(grep -c estimator_busy "$out/new/budget/telemetry.csv" || true) estimator_busy periods (new)"
# `run` on a recording of OLD's simulator, replayed by both.
rec_scen=$(scenario_of replay dock-front-drops 10)
rm -rf "$out/rec" "$out/old/rec-sim"
"$old" simulate "$rec_scen" --record "$out/rec" --out "$out/old/rec-sim" --no-plots --quiet >/dev/null
for side in old new; do
  bin=$old; [ $side = new ] && bin=$new
  rm -rf "$out/$side/run"
  "$bin" run --left "$out/rec/left/%06d.png" --right "$out/rec/right/%06d.png" --scenario "$rec_scen" \
    --out "$out/$side/run" --no-plots --quiet --commands "$out/$side/run-commands.csv" >/dev/null
done
compare_dirs "run (replay of dock-front-drops)" "$out/old/run" "$out/new/run"
same "run --commands stream" "$out/old/run-commands.csv" "$out/new/run-commands.csv"
exit $status
