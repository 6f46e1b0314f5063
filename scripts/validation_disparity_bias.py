#!/usr/bin/env python3
"""The validation set's range error as a disparity error (docs/validation.md, "A shared range bias").

Reads a `stereodock validate` CSV (its along_mm column: the error along the line of sight,
negative = the estimate nearer) and the set's truth.json (the marker's distance x of H_T_M)
and prints, per pair and as median / min / max, the disparity error dd = f B dZ / Z^2 that
the range error amounts to. f and B are given (defaults: the set's rig, f ~ 450 px,
B = 0.14 m; read them from its calib.yaml for another rig).

  scripts/validation_disparity_bias.py out/validation-rmga/validation.csv \
      ../shared/validation/truth.json [--f-px 450] [--baseline-m 0.14] [--per-pair]
"""
import argparse
import csv
import json
import statistics
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("truth")
    ap.add_argument("--f-px", type=float, default=450.0)
    ap.add_argument("--baseline-m", type=float, default=0.14)
    ap.add_argument("--per-pair", action="store_true")
    a = ap.parse_args()
    with open(a.truth) as f:
        truth = {c["id"]: c for c in json.load(f)["cases"]}
    out = []
    with open(a.csv) as f:
        for row in csv.DictReader(f):
            if not row.get("along_mm"):
                continue
            if row["id"] not in truth:
                sys.exit(f"{a.csv}: case {row['id']} is not in {a.truth}")
            z = truth[row["id"]]["H_T_M"]["position_m"][0]
            dd = -a.f_px * a.baseline_m * float(row["along_mm"]) * 1e-3 / (z * z)
            out.append((row["id"], row["condition"], dd))
    if not out:
        sys.exit(f"{a.csv}: no detection with an along_mm value")
    if a.per_pair:
        for i, c, dd in out:
            print(f"{i}  {c:12s} {dd:+.4f} px")
    v = [dd for _, _, dd in out]
    print(f"{len(v)} detections: disparity error median {statistics.median(v):+.4f} px, "
          f"min {min(v):+.4f}, max {max(v):+.4f}")


if __name__ == "__main__":
    main()
