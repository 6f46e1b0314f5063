#!/usr/bin/env python3
"""Per-sphere position errors of one `stereodock estimate --json` pose on a validation case.

Usage: scripts/validation_sphere_errors.py TRUTH_JSON MARKER_YAML CASE_ID POSE_JSON

Maps the marker model's sphere centres (MARKER_YAML, metres in M) through the estimated H_T_M
of POSE_JSON and prints, per sphere, the difference from the case's true centre in H
(truth.json `sphere_centres_H_m`), in mm along x_H (the line of sight: + = estimated farther),
y_H and z_H. Used in docs/fitness.md ("The camera's tone curve") for case_021 and case_006.
Standard library only.
"""
import json
import re
import sys


def marker_centres(path):
    """name -> (x, y, z) from the marker file's `- name:` / `center_m: [...]` lines."""
    centres, name = {}, None
    for line in open(path):
        m = re.match(r"\s*-\s*name:\s*(\S+)", line)
        if m:
            name = m.group(1)
        m = re.match(r"\s*center_m:\s*\[([^\]]*)\]", line)
        if m and name:
            centres[name] = tuple(float(v) for v in m.group(1).split(","))
    return centres


def rotation(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    truth = {c["id"]: c for c in json.load(open(argv[1]))["cases"]}
    case = truth.get(argv[3])
    if case is None:
        sys.exit(f"{argv[1]}: no case {argv[3]}")
    pose = json.load(open(argv[4]))
    r, p = rotation(pose["quaternion_wxyz"]), pose["position_m"]
    for name, c_m in marker_centres(argv[2]).items():
        est = [p[i] + sum(r[i][j] * c_m[j] for j in range(3)) for i in range(3)]
        true = case["sphere_centres_H_m"][name]
        d = [1e3 * (est[i] - true[i]) for i in range(3)]
        print(f"{name:6s} x {d[0]:+.2f}  y {d[1]:+.2f}  z {d[2]:+.2f} mm")


if __name__ == "__main__":
    main(sys.argv)
