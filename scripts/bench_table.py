#!/usr/bin/env python3
"""Turns Google Benchmark JSON (stereodock_bench --benchmark_format=json) into the markdown
table of docs/benchmarks.md: median CPU and wall time per iteration, the counters, and the
ratios that matter on a shared machine (fast path against its reference in the same run).

Usage: scripts/bench_table.py bench.json [more.json ...] > table.md
"""
import json
import sys

RIGS = {0: "pinhole", 1: "radtan5 (validation rig)", 2: "rational8", 3: "fisheye"}  # bench/bench_scene.h

PAIRS = [  # (ours, baseline in the same run, what the ratio says)
    ("BM_HueMasks", "BM_HueMasksReference", "colour masks vs cv::cvtColor + table"),
    ("BM_HueMasks", "BM_CvtColorHsvFull", "colour masks vs cv::cvtColor alone"),
    ("BM_FrameGuardCheck", "BM_FrameGuardReference", "frame guard vs serial FNV + cv::mean"),
] + [
    (f"BM_FitnessEval/{a}/rig:{r}", f"BM_FitnessEvalReference/{a}/rig:{r}",
     f"fitness {where} vs double-precision reference, {RIGS[r]}")
    for r in RIGS for a, where in ((0, "near the marker"), (1, "anywhere in the space"))
]

# (benchmark without its /rig:N, counter): generations per 33 ms on a distorted rig against
# the pinhole rig's in the same run (target of issue 16: >= 0.8).
RIG_RATIOS = [
    ("BM_RmgaGeneration/threads:1", "generations_per_33ms", "one generation (threads 1)"),
    ("BM_RmgaFrame/refine:0", "generations", "33 ms frame, refinement off"),
    ("BM_RmgaFrame/refine:1", "generations", "33 ms frame, refinement on"),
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
    for base, counter, what in RIG_RATIOS:
        pin = rows.get(f"{base}/rig:0")
        for r in (1, 2, 3):
            dis = rows.get(f"{base}/rig:{r}")
            if pin and dis and counter in pin[2] and counter in dis[2]:
                print(f"| generations per 33 ms, {RIGS[r]} vs pinhole: {what} | "
                      f"{dis[2][counter] / pin[2][counter]:.2f}× |")
    g1 = rows.get("BM_RmgaGeneration/threads:1/rig:0") or rows.get("BM_RmgaGeneration/threads:1")
    g2 = rows.get("BM_RmgaGeneration/threads:2/rig:0") or rows.get("BM_RmgaGeneration/threads:2")
    if g1 and g2:
        print(f"| one generation on 2 threads vs 1 (wall) | {g1[1] / g2[1]:.2f}× |")
    if g1 and "x_paper" in g1[2]:
        print(f"| generations of 60 per 33 ms vs the paper's 9 | {g1[2]['x_paper']:.1f}× |")
    for r in RIGS:
        for name, what in (("BM_ClosedLoopDockFront9Generations", "9 generations"),
                           ("BM_ClosedLoopDockFrontBudget33ms", "33 ms budget")):
            loop = rows.get(f"{name}/rig:{r}") or (rows.get(name) if r == 0 else None)
            if loop and "x_realtime" in loop[2]:
                print(f"| closed loop, {what}, {RIGS[r]}: simulated s per wall s | {loop[2]['x_realtime']:.2f}× |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
