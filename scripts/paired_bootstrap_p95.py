#!/usr/bin/env python3
"""Per cell, the change of the position error's p95 between two sweeps of the same poses, with
a paired bootstrap over the poses: is a p95 change beyond the p95's own sampling noise?

Reads two `sweep_poses.csv` files (`stereodock sweep ... --out DIR` writes DIR/sweep_poses.csv)
of the same sweep file on two builds; uses the poses detected in both. Prints per cell and
estimator: p95 before -> after, the mean change of the error per pose, and the 90 % interval
of the p95 change over 2000 resamples of the poses (seed 1). An interval that holds 0 is no
change the 100 poses of a cell can show.

Usage: scripts/paired_bootstrap_p95.py BEFORE/sweep_poses.csv AFTER/sweep_poses.csv
"""
import csv
import math
import random
import sys


def load(path):
    with open(path, newline="") as f:
        return {(r["disturbance"], r["severity"], r["estimator"], r["pose"]): r for r in csv.DictReader(f)}


def p95(values):
    x = sorted(values)
    k = 0.95 * (len(x) - 1)
    lo = int(math.floor(k))
    hi = min(lo + 1, len(x) - 1)
    return x[lo] + (x[hi] - x[lo]) * (k - lo)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = load(sys.argv[1]), load(sys.argv[2])
    rng = random.Random(1)
    cells = sorted({k[:3] for k in before})
    print("| disturbance | severity | estimator | poses | p95 (mm) | mean change (mm) | p95 change, 90 % |")
    print("|---|---:|---|---:|---:|---:|---|")
    for cell in cells:
        keys = [k for k in before if k[:3] == cell and k in after
                and before[k]["detected"] == "1" and after[k]["detected"] == "1"]
        if len(keys) < 10:
            continue
        e0 = [float(before[k]["error_mm"]) for k in keys]
        e1 = [float(after[k]["error_mm"]) for k in keys]
        changes = []
        for _ in range(2000):
            idx = [rng.randrange(len(keys)) for _ in keys]
            changes.append(p95([e1[i] for i in idx]) - p95([e0[i] for i in idx]))
        changes.sort()
        mean = sum(e1) / len(e1) - sum(e0) / len(e0)
        print(f"| {cell[0]} | {cell[1]} | {cell[2]} | {len(keys)} | {p95(e0):.2f} → {p95(e1):.2f} | "
              f"{mean:+.3f} | [{changes[100]:+.2f}, {changes[1900]:+.2f}] |")


if __name__ == "__main__":
    main()
