#!/usr/bin/env python3
"""Turns Google Benchmark JSON (stereodock_bench --benchmark_format=json) into the markdown
table of docs/benchmarks.md: median CPU and wall time per iteration, the counters, and the
ratios that matter on a shared machine (fast path against its reference in the same run).

Usage: scripts/bench_table.py bench.json [more.json ...] > table.md
"""
import json
import sys

PAIRS = [  # (ours, baseline in the same run, what the ratio says)
    ("BM_HueMasks", "BM_HueMasksReference", "colour masks vs cv::cvtColor + table"),
    ("BM_HueMasks", "BM_CvtColorHsvFull", "colour masks vs cv::cvtColor alone"),
    ("BM_FitnessEval/0", "BM_FitnessEvalReference/0", "fitness near the marker vs double-precision reference"),
    ("BM_FitnessEval/1", "BM_FitnessEvalReference/1", "fitness anywhere in the space vs reference"),
    ("BM_FrameGuardCheck", "BM_FrameGuardReference", "frame guard vs serial FNV + cv::mean"),
]


def fmt_time(ns):
    if ns >= 1e9:
        return f"{ns / 1e9:.2f} s"
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.1f} µs"
    return f"{ns:.0f} ns"


UNIT = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
SKIP = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations",
        "real_time", "cpu_time", "time_unit", "family_index", "per_family_instance_index",
        "aggregate_name", "aggregate_unit", "label", "error_occurred", "error_message"}


def main(paths):
    rows = {}
    for p in paths:
        with open(p) as f:
            data = json.load(f)
        for b in data["benchmarks"]:
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            name = b["run_name"] if "run_name" in b else b["name"]
            name = name.replace("/real_time", "").replace("/iterations:1", "")
            u = UNIT[b.get("time_unit", "ns")]
            counters = {k: v for k, v in b.items() if k not in SKIP and isinstance(v, (int, float))}
            rows[name] = (b["cpu_time"] * u, b["real_time"] * u, counters, b.get("label", ""))
    print("| benchmark | CPU time | wall time | counters |")
    print("|---|---|---|---|")
    for name, (cpu, wall, counters, label) in rows.items():
        c = ", ".join(f"{k} {v:.4g}" for k, v in counters.items() if k != "items_per_second")
        if label:
            c = (c + "; " if c else "") + label
        print(f"| `{name}` | {fmt_time(cpu)} | {fmt_time(wall)} | {c} |")
    print()
    print("| ratio (same run, CPU time) | value |")
    print("|---|---|")
    for ours, base, what in PAIRS:
        if ours in rows and base in rows:
            print(f"| {what} (`{base}` / `{ours}`) | {rows[base][0] / rows[ours][0]:.2f}× |")
    g1 = rows.get("BM_RmgaGeneration/threads:1")
    g2 = rows.get("BM_RmgaGeneration/threads:2")
    if g1 and g2:
        print(f"| one generation on 2 threads vs 1 (wall) | {g1[1] / g2[1]:.2f}× |")
    if g1 and "x_paper" in g1[2]:
        print(f"| generations of 60 per 33 ms vs the paper's 9 | {g1[2]['x_paper']:.1f}× |")
    loop = rows.get("BM_ClosedLoopDockFront9Generations")
    if loop and "x_realtime" in loop[2]:
        print(f"| closed loop, 9 generations: simulated s per wall s (target 10) | {loop[2]['x_realtime']:.2f}× |")
    loopb = rows.get("BM_ClosedLoopDockFrontBudget33ms")
    if loopb and "x_realtime" in loopb[2]:
        print(f"| closed loop, 33 ms budget: simulated s per wall s | {loopb[2]['x_realtime']:.2f}× |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
