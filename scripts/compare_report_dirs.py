#!/usr/bin/env python3
"""Compares the outputs of `stereodock report` (paper, --suite stress, --suite mismatch) of two
binaries run with the same options into two directories, as docs/suites.md "The built-in
reports" did when they moved into the library: every run's scenario.yaml and events.log byte
for byte, telemetry.csv without its wall-clock column (estimator_ms), summary.json without
its wall-clock fields (wall_time_s, wall_s, realtime_factor, mean_estimator_ms), and each
Markdown document after the second directory's path is replaced by the first's; the lines
of a document that still differ are printed (the stamp line with the minutes, and the
paper's generations per 33 ms are wall-clock figures). Exits 1 when anything but such
document lines differs.

Usage: scripts/compare_report_dirs.py BASE_DIR NEW_DIR
"""
import csv
import difflib
import json
import os
import sys

WALL_CLOCK_SUMMARY = {"wall_time_s", "wall_s", "realtime_factor", "mean_estimator_ms"}
WALL_CLOCK_COLUMNS = {"estimator_ms"}


def telemetry(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if name not in WALL_CLOCK_COLUMNS]
    return [[r[i] for i in keep] for r in rows]


def summary(path):
    with open(path) as f:
        j = json.load(f)
    return {k: v for k, v in j.items() if k not in WALL_CLOCK_SUMMARY}


def words(x, y):
    """The words of line x that line y replaces: "OLD -> NEW" per differing run of words."""
    a, b = x.split(" "), y.split(" ")
    out = []
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
        if tag != "equal":
            out.append(" ".join(a[i1:i2]) + " -> " + " ".join(b[j1:j2]))
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    base, new = (os.path.normpath(p) for p in sys.argv[1:])
    failed = False
    counts = {}
    for root, _, files in os.walk(base):
        for name in sorted(files):
            a = os.path.join(root, name)
            b = os.path.join(new, os.path.relpath(a, base))
            if not os.path.exists(b):
                print(f"MISSING {b}")
                failed = True
                continue
            if name == "telemetry.csv":
                same = telemetry(a) == telemetry(b)
            elif name == "summary.json":
                same = summary(a) == summary(b)
            elif name.endswith(".md"):
                old = open(a).read().splitlines()
                cur = open(b).read().replace(new, base).splitlines()
                if len(old) != len(cur):
                    print(f"DIFFERS {a} {b}: {len(old)} against {len(cur)} lines")
                    failed = True
                    continue
                diff = [(i, x, y) for i, (x, y) in enumerate(zip(old, cur)) if x != y]
                print(f"{a}: {len(diff)} of {len(old)} lines differ")
                for i, x, y in diff:
                    print(f"  line {i + 1}: " + "; ".join(words(x, y)))
                continue
            elif name.endswith(".png"):
                continue  # matplotlib's output, from identical telemetry
            else:
                same = open(a, "rb").read() == open(b, "rb").read()
            counts[name] = counts.get(name, 0) + 1
            if not same:
                print(f"DIFFERS {a} {b}")
                failed = True
    print("compared:", ", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
