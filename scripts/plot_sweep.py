#!/usr/bin/env python3
"""Plots of the robustness sweep written by `stereodock sweep` (docs/robustness.md).

Usage: plot_sweep.py SWEEP_CSV OUT_DIR

Reads the sweep CSV (one row per disturbance x severity x estimator) and writes one PNG per
disturbance, OUT_DIR/sweep_<disturbance>.png: position error (median solid, p95 dashed, mm,
log scale), rotation error (median and p95, degrees) and detection rate (or, for the cells
without a marker, the false-detection rate) against the severity, both estimators on the
same axes. The clean cell (severity 0 of every disturbance's baseline) is drawn as a dotted
line per estimator. The model-mismatch disturbances (kind mismatch_*, docs/mismatch.md) get a
fourth panel, the signed median depth error (%) against the geometric prediction, the
prediction's median position error in the first, and one more figure,
OUT_DIR/sweep_mismatch_overview.png: the median position error against each mismatch, both
estimators and the prediction. Needs matplotlib (Debian: python3-matplotlib).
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
    "mismatch_focal": "focal-length error (%)",
    "mismatch_principal_point": "principal-point error Δcx (px)",
    "mismatch_baseline": "baseline error (mm)",
    "mismatch_rotation": "right camera turned about its vertical (deg, + = outwards)",
    "mismatch_distortion": "fraction of the lens distortion ignored",
    "mismatch_sphere_center": "sphere-centre error (mm, random direction)",
    "mismatch_sphere_radius": "sphere-radius error (mm)",
    "mismatch_sphere_hue": "sphere-hue error (deg)",
}


def severity_label(kind, name):
    """The x label; the camera of a per-camera mismatch from the disturbance's name."""
    label = SEVERITY_LABEL.get(kind, "severity")
    for cam in ("left", "right"):
        if name.endswith("_" + cam):
            label += f", {cam} camera"
    return label


def with_clean(rs, clean_row, pred_pos="0"):
    """A mismatch curve with the clean cell as its severity-0 point (the same frames, no mismatch);
    `pred_pos` the prediction's position error there (0, or "nan" on a log axis)."""
    if clean_row is None or any(num(r["severity"]) == 0.0 for r in rs):
        return rs
    zero = dict(clean_row, severity="0", pred_pos_median_mm=pred_pos, pred_depth_rel_median_pct="0")
    return sorted(rs + [zero], key=lambda r: num(r["severity"]))


def plot_mismatch_overview(rows, names, out_dir):
    """One panel per mismatch disturbance: median position error, both estimators and the prediction."""
    names = [n for n in names if next(r for r in rows if r["disturbance"] == n)["kind"].startswith("mismatch_")]
    if not names:
        return
    clean = {r["estimator"]: r for r in rows if r["kind"] == "clean"}
    cols = min(4, len(names))
    nrows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 3.0 * nrows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        sel = [r for r in rows if r["disturbance"] == name]
        for est in sorted({r["estimator"] for r in sel}, reverse=True):
            rs = with_clean(sorted((r for r in sel if r["estimator"] == est), key=lambda r: num(r["severity"])),
                            clean.get(est))
            x = [num(r["severity"]) for r in rs]
            c = COLOURS.get(est, None)
            ax.plot(x, [num(r["pos_median_mm"]) for r in rs], "o-", color=c, label=LABELS.get(est, est))
            if est in clean:
                ax.axhline(num(clean[est]["pos_median_mm"]), color=c, ls=":", lw=1)
        est0 = sel[0]["estimator"]
        rs = with_clean(sorted((r for r in sel if r["estimator"] == est0), key=lambda r: num(r["severity"])),
                        clean.get(est0))
        ax.plot([num(r["severity"]) for r in rs], [num(r["pred_pos_median_mm"]) for r in rs], "kx--", lw=1,
                label="predicted (geometry)")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel(severity_label(sel[0]["kind"], name), fontsize=8)
        ax.set_ylabel("position error median (mm)", fontsize=8)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=8)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(f"model mismatch: median position error against the truth (N = {rows[0]['poses']} per cell; "
                 "severity 0 and dotted: clean)", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 0.97))
    fig.savefig(os.path.join(out_dir, "sweep_mismatch_overview.png"), dpi=90)
    plt.close(fig)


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
        mismatch = kind.startswith("mismatch_")
        fig, axes = plt.subplots(1, 4 if mismatch else 3, figsize=(17 if mismatch else 13, 3.8))
        for est in sorted({r["estimator"] for r in sel}, reverse=True):
            rs = sorted((r for r in sel if r["estimator"] == est), key=lambda r: num(r["severity"]))
            if mismatch:
                rs = with_clean(rs, clean.get(est))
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
            if mismatch:
                axes[3].plot(x, [num(r["depth_rel_median_pct"]) for r in rs], "o-", color=c, label=lab + " median")
        if mismatch:
            est0 = sel[0]["estimator"]
            rs = with_clean(sorted((r for r in sel if r["estimator"] == est0), key=lambda r: num(r["severity"])),
                            clean.get(est0), pred_pos="nan")
            x = [num(r["severity"]) for r in rs]
            axes[0].plot(x, [num(r["pred_pos_median_mm"]) for r in rs], "kx--", lw=1, label="predicted median")
            axes[3].plot(x, [num(r["pred_depth_rel_median_pct"]) for r in rs], "kx--", lw=1, label="predicted median")
            axes[3].axhline(0.0, color="grey", lw=0.5)
            axes[3].set_ylabel("depth error, signed (%)")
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
            ax.set_xlabel(severity_label(kind, name))
            ax.grid(True, alpha=0.3)
        # one legend for the three panels, below them, so that it covers no data
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=min(6, max(1, len(labels))), fontsize=8,
                   frameon=False)
        fig.suptitle(f"{name}: errors over detected poses (N = {sel[0]['poses']} per cell)")
        fig.tight_layout(rect=(0, 0.09, 1, 1))
        fig.savefig(os.path.join(out_dir, f"sweep_{name}.png"), dpi=90)
        plt.close(fig)
    plot_mismatch_overview(rows, names, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
