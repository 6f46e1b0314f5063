#!/usr/bin/env python3
"""Plots of the robustness sweep written by `stereodock sweep` (docs/robustness.md).

Usage: plot_sweep.py SWEEP_CSV OUT_DIR

Reads the sweep CSV (one row per disturbance x severity x estimator) and writes one PNG per
disturbance, OUT_DIR/sweep_<disturbance>.png: position error (median solid, p95 dashed, mm,
log scale), rotation error (median and p95, degrees) and detection rate (or, for the cells
without a marker, the false-detection rate) against the severity, both estimators on the
same axes. The clean cell (severity 0 of every disturbance's baseline) is drawn as a dotted
line per estimator. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator  # noqa: E402

COLOURS = {"rmga": "tab:blue", "blob": "tab:orange"}
LABELS = {"rmga": "RM-GA + refinement", "blob": "blob + triangulation"}
SEVERITY_LABEL = {
    "bubbles": "bubbles per frame in front of the marker",
    "occlusion": "hidden fraction of the sphere",
    "turbidity": "turbidity τ",
    "light": "global light gain",
    "led": "LED power (× default, 0 = off)",
    "noise": "Gaussian noise σ (DN)",
    "salt_pepper": "salt-and-pepper fraction of pixels",
    "distractors": "distractor spheres in marker colours",
    "motion_blur": "motion blur kernel length (px)",
    "no_marker_away": "distractor spheres (vehicle turned away)",
    "no_marker_far": "distractor spheres (marker beyond range)",
    "key_light": "share of the marker's light from a key light (0 = flat)",
    "shadows": "key-light share, backing plate, soft shadows",
    "hard_shadows": "key-light share, backing plate, hard shadows",
    "arm_grey": "albedo of arms, hub and post",
    "white_plate": "albedo of the backing plate",
    "pale_pool": "pool tiles blended towards white",
    "sphere_px": "sphere image radius (px)",
    "gamma": "gamma of both cameras (1 = linear)",
    "gamma_right": "gamma of the right camera (left linear)",
    "white_balance_right": "right camera warmer by w (gains 1-w, 1, 1+w)",
}


def num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    out_dir = argv[2]
    os.makedirs(out_dir, exist_ok=True)
    clean = {r["estimator"]: r for r in rows if r["kind"] == "clean"}
    names = []
    for r in rows:
        if r["kind"] != "clean" and r["disturbance"] not in names:
            names.append(r["disturbance"])
    for name in names:
        sel = [r for r in rows if r["disturbance"] == name]
        kind = sel[0]["kind"]
        present = sel[0]["marker_present"] == "1"
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
        for est in sorted({r["estimator"] for r in sel}, reverse=True):
            rs = sorted((r for r in sel if r["estimator"] == est), key=lambda r: num(r["severity"]))
            x = [num(r["severity"]) for r in rs]
            c = COLOURS.get(est, None)
            lab = LABELS.get(est, est)
            axes[0].plot(x, [num(r["pos_median_mm"]) for r in rs], "o-", color=c, label=lab + " median")
            axes[0].plot(x, [num(r["pos_p95_mm"]) for r in rs], "s--", color=c, label=lab + " p95")
            axes[1].plot(x, [num(r["rot_median_deg"]) for r in rs], "o-", color=c, label=lab + " median")
            axes[1].plot(x, [num(r["rot_p95_deg"]) for r in rs], "s--", color=c, label=lab + " p95")
            rate = "detection_rate" if present else "false_detection_rate"
            axes[2].plot(x, [100.0 * num(r[rate]) for r in rs], "o-", color=c, label=lab)
            if present and est in clean:
                axes[0].axhline(num(clean[est]["pos_p95_mm"]), color=c, ls=":", lw=1,
                                label=lab + " clean p95")
        axes[0].set_yscale("log")
        axes[0].yaxis.set_major_formatter(FormatStrFormatter("%g"))
        # labelled minor ticks at 2 and 5 of each decade only (all of them crowd near 1)
        axes[0].yaxis.set_minor_locator(LogLocator(base=10.0, subs=(2.0, 5.0)))
        axes[0].yaxis.set_minor_formatter(FormatStrFormatter("%g"))
        axes[0].tick_params(axis="y", which="minor", labelsize=7)
        for ax, keys in ((axes[0], ("pos_median_mm", "pos_p95_mm")), (axes[1], ("rot_median_deg", "rot_p95_deg"))):
            if not any(math.isfinite(num(r[k])) for r in sel for k in keys):
                ax.text(0.5, 0.5, "no detections in any cell", transform=ax.transAxes,
                        ha="center", va="center", color="grey")
        axes[0].set_ylabel("position error (mm)")
        axes[1].set_ylabel("rotation error (deg)")
        axes[2].set_ylabel(("detection" if present else "false-detection") + " rate (%)")
        axes[2].set_ylim(-5, 105)
        for ax in axes:
            ax.set_xlabel(SEVERITY_LABEL.get(kind, "severity"))
            ax.grid(True, alpha=0.3)
        # one legend for the three panels, below them, so that it covers no data
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=min(6, max(1, len(labels))), fontsize=8,
                   frameon=False)
        fig.suptitle(f"{name}: errors over detected poses (N = {sel[0]['poses']} per cell)")
        fig.tight_layout(rect=(0, 0.09, 1, 1))
        fig.savefig(os.path.join(out_dir, f"sweep_{name}.png"), dpi=90)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
