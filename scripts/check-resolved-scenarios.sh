#!/usr/bin/env bash
# Compares the resolved scenario.yaml that `stereodock simulate` writes, for every shipped
# scenario (scenarios/*.yaml, scenarios/stress/*.yaml, any full scenario under sweeps/ and
# suites/), every suite entry with its `set:` overrides, and a few overrides of our own,
# between two binaries: byte-identical or the diff is shown and the exit code is 1.
# Usage: scripts/check-resolved-scenarios.sh OLD_BIN NEW_BIN
# Cheap: simulate writes scenario.yaml before the run and then opens telemetry.csv, which is
# made a directory here, so that it stops there (exit 2) without simulating anything.
set -u
if [ $# -ne 2 ]; then echo "usage: $0 OLD_BIN NEW_BIN" >&2; exit 2; fi
old=$1 new=$2
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

cases=()  # each: a scenario file, then its --set values, separated by '|'
for f in scenarios/*.yaml scenarios/stress/*.yaml sweeps/*.yaml suites/*.yaml; do
  grep -q '^start:' "$f" && cases+=("$f")
done
# The suites' entries with their overrides (python3 with PyYAML; skipped without).
if python3 -c 'import yaml' 2>/dev/null; then
  while IFS= read -r line; do cases+=("$line"); done < <(python3 - <<'PY'
import glob, yaml
for path in sorted(glob.glob("suites/*.yaml")):
    for e in yaml.safe_load(open(path)).get("scenarios", []):
        if isinstance(e, str): e = {"file": e}
        f = e["file"] if e["file"].endswith(".yaml") else "scenarios/" + e["file"] + ".yaml"
        if e.get("set"): print("|".join([f] + [str(s) for s in e["set"]]))
PY
)
else
  echo "python3 with PyYAML not found: the suites' overrides are not checked" >&2
fi
# Overrides of the keys the scenario's own tables read (poses, lists, degrees, percentages);
# the first is refused (an unknown key): its message is compared.
cases+=("scenarios/dock-front.yaml|start.yaml_deg=12.5" \
        "scenarios/dock-front.yaml|start.yaw_deg=12.345678|start.position_m=[0.1, -0.2, 0.3]" \
        "scenarios/dock-front.yaml|marker_pose.position_m=[1.2, 0.05, 0.35]|marker_pose.yaw_deg=-3.3" \
        "scenarios/dock-front-mismatch.yaml|mismatch.calibration.rotation_error_deg=0.3|mismatch.calibration.focal_error_pct=1.7" \
        "scenarios/dock-front-mismatch.yaml|mismatch.marker.seed=5|mismatch.marker.sphere_hue_error_deg=7.25" \
        "scenarios/dock-front.yaml|mismatch.calibration.rotation_error_deg=-0.123456789|mismatch.calibration.principal_point_error_left_px=[1.5, -2]" \
        "scenarios/regulate-push-yaw.yaml|disturbances.pushes=[{time_s: 5, axis: yaw, yaw_deg: 33.3}, {time_s: 9, axis: yaw, yaw_deg: -7.77, duration_s: 2}]" \
        "scenarios/regulate-push-x.yaml|disturbances.pushes=[{time_s: 5, axis: y, frame: vehicle, displacement_m: 0.123}, {time_s: 9, axis: z}]" \
        "scenarios/dock-front-current.yaml|disturbances.current.variation=random_walk|disturbances.current.amplitude_mps=[0.01, 0.02, 0]" \
        "scenarios/dock-front.yaml|vehicle.preset=bluerov2_heavy_scaled|vehicle.added_mass=[1, 2, 3, 4, 5, 6.5]" \
        "scenarios/dock-front.yaml|vehicle.preset=bluerov2_scaled" \
        "scenarios/dock-front.yaml|mode=regulate|seed=77|description=overridden|stop_after_docked_s=2.5" \
        "scenarios/dock-front.yaml|disturbances.distractors=[{start_s: 1, duration_s: 2, position_m: [1.0, 0.1, 0.3], hue_deg: 123.4, radius_m: 0.03}]" \
        "scenarios/dock-front.yaml|faults.thruster_failures=[{time_s: 3, thruster: vertical}]|faults.nan_pose=[{start_s: 1, duration_s: 0.5}]" \
        "scenarios/dock-front.yaml|faults.camera.drop_probability=0.25|faults.camera.freezes=[{start_s: 1, duration_s: 2, camera: left}]" \
        "scenarios/dock-front.yaml|disturbances.light_steps=[{time_s: 2, gain: 0.5}]|disturbances.occluders=[{start_s: 0, duration_s: 1, sphere: red}]")

run() {  # run BIN DIR CASE: writes DIR/scenario.yaml (or DIR/error.txt)
  local bin=$1 dir=$2 c=$3
  IFS='|' read -r -a parts <<< "$c"
  local args=("${parts[0]}")
  for s in "${parts[@]:1}"; do args+=(--set "$s"); done
  mkdir -p "$dir/telemetry.csv"
  "$bin" simulate "${args[@]}" --out "$dir" --quiet --no-plots > "$dir/stdout.txt" 2> "$dir/error.txt"
}

fail=0 n=0
for i in "${!cases[@]}"; do
  c=${cases[$i]}
  run "$old" "$tmp/old$i" "$c"; run "$new" "$tmp/new$i" "$c"
  n=$((n + 1))
  # The error message names the output directory: compared with it replaced.
  sed -i "s|$tmp/old$i|OUT|g" "$tmp/old$i/error.txt"; sed -i "s|$tmp/new$i|OUT|g" "$tmp/new$i/error.txt"
  for out in scenario.yaml error.txt; do
    a="$tmp/old$i/$out" b="$tmp/new$i/$out"
    [ -e "$a" ] || [ -e "$b" ] || continue
    if ! cmp -s "$a" "$b"; then
      echo "DIFFERS: $c ($out)"; diff "$a" "$b" | head -20; fail=1
    fi
  done
  [ -e "$tmp/new$i/scenario.yaml" ] || echo "note: no scenario.yaml for $c: $(head -c 300 "$tmp/new$i/error.txt")"
done
if [ $fail -eq 0 ]; then echo "resolved scenarios identical: $n cases"; else echo "resolved scenarios differ"; fi
exit $fail
