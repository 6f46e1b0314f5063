#!/usr/bin/env python3
"""Compares two sweep.csv files of `stereodock sweep` cell by cell (same disturbance,
severity, estimator): detections, false locks and the position error's median and p95 (mm),
before -> after, and flags a cell as worse when it detects fewer poses (by more than
--detect-slack), locks falsely more often, or its median or p95 grows by more than
--rel-slack (relative) and --abs-slack-mm (absolute) at once. Prints a Markdown table of the
changed cells (or all with --all) and a one-line verdict; exit 0 whatever it finds (exit 2
on unreadable input). Times per frame are not compared: they carry the machine's load.

Usage: scripts/compare_sweeps.py BEFORE.csv AFTER.csv [--all] [--estimator rmga|blob]
"""
import argparse
import csv
import math
import sys


def load(path):
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"compare_sweeps.py: {path}: {e}")
    cells = {}
    for r in rows:
        cells[(r["disturbance"], r["kind"], r["severity"], r["estimator"])] = r
    return cells


def num(r, key):
    try:
        v = float(r[key])
        return v if math.isfinite(v) else None
    except (KeyError, ValueError):
        return None


def fmt(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--all", action="store_true", help="list every cell, not only the changed ones")
    ap.add_argument("--estimator", help="only this estimator's cells")
    ap.add_argument("--detect-slack", type=int, default=1, help="detections fewer by more than this are worse (default 1)")
    ap.add_argument("--rel-slack", type=float, default=0.10, help="relative error growth allowed (default 0.10)")
    ap.add_argument("--abs-slack-mm", type=float, default=0.05, help="absolute error growth allowed, mm (default 0.05)")
    a = ap.parse_args()
    before, after = load(a.before), load(a.after)
    print("| disturbance | severity | estimator | detected | false locks | median (mm) | p95 (mm) | verdict |")
    print("|---|---:|---|---:|---:|---:|---:|---|")
    worse, better, missing = [], [], []
    for key, b in before.items():
        if a.estimator and key[3] != a.estimator:
            continue
        if key not in after:
            missing.append(key)
            continue
        n = after[key]
        db, dn = int(b["detected"]), int(n["detected"])
        fb, fn = int(b["false_locks"]), int(n["false_locks"])
        present = b["marker_present"] == "1"
        reasons, gains = [], []
        if present and dn < db - a.detect_slack:
            reasons.append("fewer detections")
        if present and dn > db + a.detect_slack:
            gains.append("more detections")
        if fn > fb:
            reasons.append("more false locks")
        if fn < fb:
            gains.append("fewer false locks")
        if not present and dn > db + a.detect_slack:
            reasons.append("more detections without a marker")
        for col, label in (("pos_median_mm", "median"), ("pos_p95_mm", "p95")):
            vb, vn = num(b, col), num(n, col)
            if vb is None or vn is None:
                continue
            if vn > vb * (1 + a.rel_slack) and vn - vb > a.abs_slack_mm:
                reasons.append(f"{label} up")
            if vn < vb * (1 - a.rel_slack) and vb - vn > a.abs_slack_mm:
                gains.append(f"{label} down")
        verdict = ("worse: " + ", ".join(reasons)) if reasons else ("better: " + ", ".join(gains)) if gains else "same"
        if reasons:
            worse.append(key)
        elif gains:
            better.append(key)
        if a.all or verdict != "same":
            print(f"| {key[0]} | {key[2]} | {key[3]} | {db} → {dn} | {fb} → {fn} | "
                  f"{fmt(num(b, 'pos_median_mm'))} → {fmt(num(n, 'pos_median_mm'))} | "
                  f"{fmt(num(b, 'pos_p95_mm'))} → {fmt(num(n, 'pos_p95_mm'))} | {verdict} |")
    compared = len([k for k in before if (not a.estimator or k[3] == a.estimator) and k in after])
    print(f"\n{compared} cells compared: {len(better)} better, {len(worse)} worse, "
          f"{compared - len(better) - len(worse)} the same"
          + (f"; {len(missing)} cells of {a.before} not in {a.after}" if missing else ""))
    if worse:
        print("worse: " + "; ".join(f"{k[0]} {k[2]} {k[3]}" for k in worse))


if __name__ == "__main__":
    main()
