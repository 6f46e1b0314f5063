#!/usr/bin/env python3
"""Joins a replay's estimates (`stereodock run` telemetry.csv) with the simulator's truth
(`stereodock simulate` telemetry.csv of the run that recorded the images) frame by frame:
recorded frame k is the simulator's period k. Prints, over the frames from --after-s on,
how many were detected and the position error (|est - true| of the marker's origin in H,
mm: median, nearest-rank p95, max) and the median rotation error (deg), and writes the
per-frame errors as CSV with --out. Frames and units: both files give H_T_M's translation in
metres (est_x_m ... / true_x_m ...) and roll/pitch/yaw in radians."""
import argparse
import csv
import math
import sys


def rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def angle_between_deg(a, b):
    tr = sum(a[i][j] * b[i][j] for i in range(3) for j in range(3))  # trace(A^T B)
    return math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1.0) / 2.0))))


def nearest_rank(values, p):
    v = sorted(values)
    return v[max(0, math.ceil(p / 100.0 * len(v)) - 1)] if v else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sim_csv")
    ap.add_argument("replay_csv")
    ap.add_argument("--after-s", type=float, default=1.0, help="count frames from this time on (default 1 s)")
    ap.add_argument("--out", help="per-frame errors CSV")
    a = ap.parse_args()
    sim = list(csv.DictReader(open(a.sim_csv)))
    rep = list(csv.DictReader(open(a.replay_csv)))
    if len(rep) > len(sim):
        sys.exit(f"replay_compare.py: {a.replay_csv} has {len(rep)} frames, {a.sim_csv} only {len(sim)}")
    rows, errors, rot_errors, missed = [], [], [], []
    for k, r in enumerate(rep):
        s = sim[k]
        t = float(s["t_s"])
        if t < a.after_s:
            continue
        detected = r["detected"] == "1"
        e_mm = rot = float("nan")
        if detected:
            e_mm = 1000 * math.dist([float(r[f"est_{c}_m"]) for c in "xyz"], [float(s[f"true_{c}_m"]) for c in "xyz"])
            rot = angle_between_deg(rotation(*[float(r[f"est_{c}_rad"]) for c in ("roll", "pitch", "yaw")]),
                                    rotation(*[float(s[f"true_{c}_rad"]) for c in ("roll", "pitch", "yaw")]))
            errors.append(e_mm)
            rot_errors.append(rot)
        else:
            missed.append(k)
        rows.append((k, t, float(s["true_x_m"]), int(detected), e_mm, rot, r["fitness"], r["state"]))
    if a.out:
        with open(a.out, "w") as f:
            f.write("frame,t_s,true_x_m,detected,position_error_mm,rotation_error_deg,fitness,state\n")
            for row in rows:
                f.write(",".join(str(x) for x in row) + "\n")
    n = len(rows)
    depth = [row[2] for row in rows]
    print(f"frames from {a.after_s:g} s: {n} (true depth {max(depth):.2f} -> {min(depth):.2f} m); "
          f"detected {len(errors)} of {n}; not detected: {len(missed)}"
          + (f" (frames {missed[:10]}{' ...' if len(missed) > 10 else ''})" if missed else ""))
    print(f"position error median {nearest_rank(errors, 50):.2f} mm, p95 {nearest_rank(errors, 95):.2f} mm, "
          f"max {max(errors) if errors else float('nan'):.2f} mm; rotation error median {nearest_rank(rot_errors, 50):.2f} deg")


if __name__ == "__main__":
    main()
