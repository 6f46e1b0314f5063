#!/usr/bin/env python3
"""Plots of one closed-loop run in the paper's style (Figs. 17, 19-22, 24-30).

Reads DIR/telemetry.csv (SI units, one row per 33 ms control period) and writes into DIR:
fitness.png, errors.png, position.png, thrust.png, trajectory_3d.png, trajectory_xy.png,
trajectory_xz.png. Plots show millimetres and degrees, as the paper does; the states
A (approach), B (visual servoing), C (docking), D (docked), L (safe, marker lost), S
(search), X (aborted) and
R (back off) are shaded.

Usage: plot_run.py DIR [--title TITLE]
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STATE_COLOURS = {
    "A": ("#dddddd", "A approach"),
    "B": ("#cfe2f3", "B visual servoing"),
    "C": ("#d9ead3", "C docking"),
    "D": ("#fff2cc", "D docked"),
    "L": ("#f4cccc", "L safe (marker lost)"),
    "R": ("#ead1dc", "R back off"),
    "S": ("#fce5cd", "S search (marker left the view)"),
    "X": ("#999999", "X aborted (no progress)"),
}


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_run.py: {path}: no telemetry rows")
    cols = {}
    for key in rows[0]:
        vals = []
        for r in rows:
            v = r[key]
            try:
                vals.append(float(v))
            except ValueError:
                vals.append(v)
        cols[key] = vals
    return cols


def state_segments(t, letters):
    segs = []
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or letters[i] != letters[start]:
            end_t = t[i] if i < len(t) else t[-1] + (t[-1] - t[-2] if len(t) > 1 else 0.033)
            segs.append((t[start], end_t, letters[start]))
            start = i
    return segs


def shade(ax, segs, legend=False):
    seen = set()
    for a, b, s in segs:
        colour, label = STATE_COLOURS.get(s, ("#ffffff", s))
        ax.axvspan(a, b, color=colour, alpha=0.6, lw=0,
                   label=label if legend and s not in seen else None)
        seen.add(s)


def nan_if(v):
    return v if isinstance(v, float) else math.nan


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    c = load(os.path.join(args.dir, "telemetry.csv"))
    t = c["t_s"]
    segs = state_segments(t, c["state_letter"])
    title = args.title or os.path.basename(os.path.normpath(args.dir))
    has_truth = "true_x_m" in c  # simulator telemetry; camera runs have no truth
    mm = lambda key: [1000.0 * nan_if(v) for v in c[key]]  # noqa: E731
    deg = lambda key: [math.degrees(nan_if(v)) for v in c[key]]  # noqa: E731

    # Fitness (paper Figs. 17a, 24b).
    fig, ax = plt.subplots(figsize=(9, 3.2))
    shade(ax, segs, legend=True)
    ax.plot(t, c["fitness"], lw=0.8, color="k", label="fitness F")
    ax.axhline(0.5, color="r", ls="--", lw=0.8, label="detection threshold 0.5")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("fitness F [-]")
    ax.set_ylim(-0.2, 1.05)
    ax.set_title(f"{title}: fitness of the RM-GA's best")
    ax.legend(loc="lower right", fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.dir, "fitness.png"), dpi=120)
    plt.close(fig)

    # Errors (paper Figs. 17b-e, 25).
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for ax, key, unit, conv, tol in [
        (axes[0], "x", "mm", mm, None),
        (axes[1], "y", "mm", mm, 20),
        (axes[2], "z", "mm", mm, 20),
        (axes[3], "yaw", "deg", deg, None),
    ]:
        shade(ax, segs, legend=(key == "x"))
        est = conv("e" + key + ("_rad" if key == "yaw" else "_m"))
        if has_truth:
            tru = conv("true_e" + key + ("_rad" if key == "yaw" else "_m"))
            ax.plot(t, tru, lw=0.8, color="tab:blue", label="true error (desired - true)")
        ax.plot(t, est, lw=0.6, color="tab:orange", alpha=0.8, label="estimated error (desired - estimate)")
        if tol:
            ax.axhline(tol, color="r", ls=":", lw=0.8)
            ax.axhline(-tol, color="r", ls=":", lw=0.8, label=f"±{tol} mm tolerance")
        ax.set_ylabel(f"e_{key} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7, ncol=2)
    axes[1].legend(loc="upper right", fontsize=7)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"{title}: pose errors e = desired - pose of the marker in H")
    fig.tight_layout()
    fig.savefig(os.path.join(args.dir, "errors.png"), dpi=120)
    plt.close(fig)

    # Relative position (paper Fig. 24 c, e, g, i).
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for ax, key, unit, conv, dkey in [
        (axes[0], "x", "mm", mm, "xd_m"),
        (axes[1], "y", "mm", mm, "yd_m"),
        (axes[2], "z", "mm", mm, "zd_m"),
        (axes[3], "yaw", "deg", deg, "yawd_rad"),
    ]:
        shade(ax, segs, legend=(key == "x"))
        suffix = "_rad" if key == "yaw" else "_m"
        if has_truth:
            ax.plot(t, conv("true_" + key + suffix), lw=0.8, color="tab:blue", label="true")
        ax.plot(t, conv("est_" + key + suffix), lw=0.6, color="tab:orange", alpha=0.8, label="estimated (RM-GA)")
        ax.plot(t, conv(dkey), lw=0.8, color="k", ls="--", label="desired")
        ax.set_ylabel(f"{key} of M in H [{unit}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"{title}: relative pose of the marker")
    fig.tight_layout()
    fig.savefig(os.path.join(args.dir, "position.png"), dpi=120)
    plt.close(fig)

    # Thrust (paper Figs. 17g-j, 24 d, f, h, j); on camera images (`stereodock run`, no
    # vehicle model) the commanded thruster voltages instead.
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    panels = [
        (axes[0], "force_surge_n", "surge thrust [N]"),
        (axes[1], "force_sway_n", "sway thrust [N]"),
        (axes[2], "force_heave_n", "heave thrust [N]"),
        (axes[3], "torque_yaw_nm", "yaw torque [N·m]"),
    ]
    if not has_truth:
        panels = [
            (axes[0], "v_hl_v", "left horizontal [V]"),
            (axes[1], "v_hr_v", "right horizontal [V]"),
            (axes[2], "v_vert_v", "vertical [V]"),
            (axes[3], "v_lat_v", "lateral [V]"),
        ]
    for ax, key, label in panels:
        shade(ax, segs, legend=(ax is axes[0]))
        if has_truth:
            ax.plot(t, c[key], lw=0.8, color="k", label="thrusters (in V, after lag)")
        else:
            ax.plot(t, c[key], lw=0.8, color="k", label="commanded voltage (2.5 V neutral)")
            ax.axhline(2.5, color="grey", ls=":", lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7, ncol=3)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(f"{title}: thrust and torque" if has_truth else f"{title}: thruster command voltages")
    fig.tight_layout()
    fig.savefig(os.path.join(args.dir, "thrust.png"), dpi=120)
    plt.close(fig)

    # Recognised trajectories (paper Figs. 28-30): the estimated marker position in H
    # while the pose was used (visual servoing onwards), coloured by state.
    pts = {}
    for i in range(len(t)):
        if c["pose_used"][i] != 1.0:
            continue
        s = c["state_letter"][i]
        pts.setdefault(s, ([], [], []))
        pts[s][0].append(1000 * c["est_x_m"][i])
        pts[s][1].append(1000 * c["est_y_m"][i])
        pts[s][2].append(1000 * c["est_z_m"][i])
    colours = {"B": "tab:blue", "C": "tab:green", "D": "tab:orange", "A": "grey", "L": "red", "R": "purple"}
    for name, ix, iy, xl, yl in [("xy", 0, 1, "x [mm]", "y [mm]"), ("xz", 0, 2, "x [mm]", "z [mm]")]:
        fig, ax = plt.subplots(figsize=(6, 5))
        for s, p in sorted(pts.items()):
            ax.plot(p[ix], p[iy], ".", ms=2, color=colours.get(s, "k"), label=STATE_COLOURS.get(s, ("", s))[1])
        ax.plot([600, 350], [0, 0] if iy == 1 else [-67, -67], "k--", lw=0.8, label="servoing -> docked pose")
        ax.set_xlabel(f"{xl} (marker in H)")
        ax.set_ylabel(f"{yl} (marker in H)")
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_title(f"{title}: recognised position, {name} plane")
        fig.tight_layout()
        fig.savefig(os.path.join(args.dir, f"trajectory_{name}.png"), dpi=120)
        plt.close(fig)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for s, p in sorted(pts.items()):
        ax.plot(p[0], p[1], p[2], ".", ms=2, color=colours.get(s, "k"), label=STATE_COLOURS.get(s, ("", s))[1])
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.invert_zaxis()
    ax.legend(fontsize=7)
    ax.set_title(f"{title}: recognised position of the marker in H (3D)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.dir, "trajectory_3d.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
