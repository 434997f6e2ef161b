#!/usr/bin/env python3
"""Plots a control-loop log (firmware/include/firmware/log_writer.hpp) like the paper's figures.

Usage: python3 scripts/plot-log.py out/log.csv [--regions out/log.regions.csv] --out out/

Reads the per-tick log and, if present, the region-snapshot file next to it (log.csv ->
log.regions.csv) and writes PNGs into --out:
  force_tracking.png    target vs measured normal force of each hand contact (Figs. 3-5, top)
  com_trajectory.png    CoM x, y over time and the x-y path (Figs. 3-5, middle)
  com_velocity.png      CoM velocity and the admittance target velocity (Figs. 3-5, bottom)
  margin_qp_timing.png  balance margin, QP iterations / active set, per-tick compute times
  region_evolution.png  successive region cross-sections overlaid, CoM marked (Fig. 6)
  region_snapshots.png  up to six snapshots side by side with their hand force bounds
  box_estimate.png      box x and base-estimate error (only when the log has them)
Needs python3-matplotlib (Debian) and numpy (a dependency of it). Exit status: 0 ok,
2 bad arguments or unreadable input, 3 matplotlib missing.
"""

import argparse
import math
import os
import sys

HANDS = (("rh", "right hand"), ("lh", "left hand"))
FEET = (("rf", "right foot"), ("lf", "left foot"))


def fail(message, status=2):
    print("plot-log.py: " + message, file=sys.stderr)
    sys.exit(status)


def read_csv(path):
    """Returns (metadata dict, column names, dict name -> list of floats)."""
    meta, names, rows = {}, None, []
    with open(path, "r", encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if not line:
                continue
            if line.startswith("#"):
                key, sep, value = line[1:].partition(":")
                if sep:
                    meta[key.strip()] = value.strip()
                continue
            fields = line.split(",")
            if names is None:
                names = fields
                continue
            if len(fields) != len(names):
                fail("%s: a line has %d fields, the header %d" % (path, len(fields), len(names)))
            rows.append([float(x) for x in fields])
    if names is None:
        fail("%s: no column header line" % path)
    columns = {n: [r[k] for r in rows] for k, n in enumerate(names)}
    return meta, names, columns


def names_list(meta, key):
    value = meta.get(key, "")
    return value.split(";") if value else []


def phase_changes(t, phase):
    """(time, phase index) at the start of each phase."""
    out = []
    for k, p in enumerate(phase):
        if k == 0 or p != phase[k - 1]:
            out.append((t[k], int(p)))
    return out


def mark_phases(ax, changes, phase_names, label=False):
    for time, p in changes[1:]:
        ax.axvline(time, color="0.75", linewidth=0.8, linestyle=":")
    if label:
        for time, p in changes:
            name = phase_names[p] if p < len(phase_names) else str(p)
            ax.text(time, 1.0, " " + name, transform=ax.get_xaxis_transform(), fontsize=6,
                    rotation=90, va="top", ha="left", color="0.4")


def shade_active(ax, t, active, color):
    start = None
    for k, a in enumerate(active):
        if a and start is None:
            start = t[k]
        if (not a or k == len(active) - 1) and start is not None:
            ax.axvspan(start, t[k], color=color, alpha=0.08, linewidth=0)
            start = None


def plot_log(plt, meta, c, out_dir, written):
    np_t = c["time_s"]
    phase_names = names_list(meta, "phases")
    changes = phase_changes(np_t, c["phase"])
    title = meta.get("scenario", "")

    def save(fig, name):
        fig.tight_layout()
        path = os.path.join(out_dir, name)
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

    # Force tracking: target vs measured normal force per hand contact.
    hands = [h for h in HANDS if any(c[h[0] + "_active"])] or list(HANDS)
    fig, axes = plt.subplots(len(hands), 1, figsize=(8, 2.6 * len(hands)), sharex=True,
                             squeeze=False)
    for ax, (slot, label) in zip(axes[:, 0], hands):
        shade_active(ax, np_t, c[slot + "_active"], "tab:green")
        ax.plot(np_t, c[slot + "_target_fn_N"], "--", color="tab:red", label="target")
        ax.plot(np_t, c[slot + "_meas_fn_N"], color="tab:blue", label="measured")
        ax.set_ylabel(label + " normal force [N]")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
        mark_phases(ax, changes, phase_names, label=(ax is axes[0, 0]))
    axes[-1, 0].set_xlabel("time [s]")
    axes[0, 0].set_title(("%s: " % title if title else "") + "contact force tracking")
    save(fig, "force_tracking.png")

    # CoM trajectory: x, y over time and the horizontal path.
    fig = plt.figure(figsize=(10, 4.5))
    ax_x = fig.add_subplot(2, 2, 1)
    ax_y = fig.add_subplot(2, 2, 3, sharex=ax_x)
    ax_xy = fig.add_subplot(1, 2, 2)
    ax_x.plot(np_t, c["com_x_m"], color="tab:blue")
    ax_x.set_ylabel("CoM x [m]")
    ax_y.plot(np_t, c["com_y_m"], color="tab:orange")
    ax_y.set_ylabel("CoM y [m]")
    ax_y.set_xlabel("time [s]")
    for ax in (ax_x, ax_y):
        ax.grid(alpha=0.3)
        mark_phases(ax, changes, phase_names)
    ax_xy.plot(c["com_x_m"], c["com_y_m"], color="tab:purple", linewidth=1)
    if np_t:
        ax_xy.plot(c["com_x_m"][0], c["com_y_m"][0], "o", color="tab:green", label="start")
        ax_xy.plot(c["com_x_m"][-1], c["com_y_m"][-1], "s", color="tab:red", label="end")
    ax_xy.set_xlabel("CoM x [m]")
    ax_xy.set_ylabel("CoM y [m]")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.xaxis.set_major_locator(plt.MaxNLocator(5))
    ax_xy.grid(alpha=0.3)
    ax_xy.legend(fontsize=8)
    ax_x.set_title("CoM trajectory")
    save(fig, "com_trajectory.png")

    # CoM velocity vs the admittance task's target velocity.
    fig, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    for ax, axis in zip(axes, "xyz"):
        ax.plot(np_t, c["com_target_v%s_mps" % axis], "--", color="tab:red", label="target")
        ax.plot(np_t, c["com_v%s_mps" % axis], color="tab:blue", label="estimated")
        ax.set_ylabel("CoM v%s [m/s]" % axis)
        ax.grid(alpha=0.3)
        mark_phases(ax, changes, phase_names)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title("CoM velocity and admittance target")
    axes[-1].set_xlabel("time [s]")
    save(fig, "com_velocity.png")

    # Balance margin, QP effort and compute time per tick.
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axes[0].plot(np_t, c["region_margin_m"], color="tab:green")
    axes[0].axhline(0.0, color="k", linewidth=0.8)
    axes[0].set_ylabel("CoM margin [m]")
    axes[0].set_title("balance margin, QP and timing")
    axes[1].plot(np_t, c["qp_iterations"], color="tab:blue", linewidth=0.6, label="iterations")
    axes[1].plot(np_t, c["qp_active_set"], color="tab:orange", linewidth=0.6,
                 label="active set")
    axes[1].set_ylabel("QP")
    axes[1].legend(loc="upper right", fontsize=8)
    for key, label in (("t_total_us", "total"), ("t_qp_us", "QP build+solve"),
                       ("t_region_us", "region"), ("t_estimate_us", "estimate")):
        axes[2].plot(np_t, c[key], linewidth=0.8, label=label)
    period_s = float(meta.get("period_s", "nan"))
    if math.isfinite(period_s):
        axes[2].axhline(period_s * 1e6, color="k", linestyle="--", linewidth=0.8,
                        label="period")
    over = [t for t, o in zip(np_t, c["overrun"]) if o]
    if over:
        axes[2].plot(over, [max(c["t_total_us"])] * len(over), "v", color="tab:red",
                     label="overrun (%d)" % len(over))
    axes[2].set_ylabel("compute time [us]")
    axes[2].legend(loc="upper right", fontsize=7, ncol=2)
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        mark_phases(ax, changes, phase_names)
    save(fig, "margin_qp_timing.png")

    # Ground truth only the simulator knows.
    box = c["box_x_m"]
    err = c["base_error_m"]
    if any(math.isfinite(v) for v in box) or any(math.isfinite(v) for v in err):
        fig, axes = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True)
        axes[0].plot(np_t, box, color="tab:brown")
        axes[0].set_ylabel("box x [m]")
        axes[1].plot(np_t, err, color="tab:gray")
        axes[1].set_ylabel("base estimate error [m]")
        axes[1].set_xlabel("time [s]")
        for ax in axes:
            ax.grid(alpha=0.3)
        save(fig, "box_estimate.png")


def group_snapshots(c):
    """List of snapshots (dicts) in file order."""
    snaps = {}
    order = []
    for k, index in enumerate(c["snapshot"]):
        s = snaps.get(index)
        if s is None:
            s = {key: c[key][k] for key in c if key not in ("vertex", "x_m", "y_m")}
            s["polygon"] = []
            snaps[index] = s
            order.append(index)
        if c["vertex"][k] >= 0:
            s["polygon"].append((c["x_m"][k], c["y_m"][k]))
    return [snaps[i] for i in order]


def bounds_text(s):
    parts = []
    for slot, _ in HANDS:
        lo, hi = s[slot + "_fmin_N"], s[slot + "_fmax_N"]
        if lo != 0.0 or hi != 0.0:
            parts.append("%s [%.3g, %.3g] N" % (slot, lo, hi))
    return ", ".join(parts) if parts else "no hand contact"


def plot_regions(plt, meta, c, out_dir, written):
    snaps = group_snapshots(c)
    if not snaps:
        return
    labels = names_list(meta, "snapshot_labels")
    cmap = plt.get_cmap("viridis")

    def closed(poly):
        return [p[0] for p in poly] + [poly[0][0]], [p[1] for p in poly] + [poly[0][1]]

    fig, ax = plt.subplots(figsize=(6, 6))
    for k, s in enumerate(snaps):
        color = cmap(k / max(1, len(snaps) - 1))
        if s["polygon"]:
            xs, ys = closed(s["polygon"])
            ax.plot(xs, ys, color=color, linewidth=1)
        ax.plot(s["com_x_m"], s["com_y_m"], "x", color=color, markersize=5)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(snaps[0]["time_s"],
                                                               snaps[-1]["time_s"] + 1e-9))
    fig.colorbar(sm, ax=ax, label="time [s]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.set_title("balance region evolution (%d snapshots), x = CoM" % len(snaps))
    fig.tight_layout()
    path = os.path.join(out_dir, "region_evolution.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)

    # Small multiples like Fig. 6: up to six snapshots spread over the run.
    count = min(6, len(snaps))
    picks = sorted({round(k * (len(snaps) - 1) / max(1, count - 1)) for k in range(count)})
    all_x = [p[0] for s in snaps for p in s["polygon"]] + [s["com_x_m"] for s in snaps]
    all_y = [p[1] for s in snaps for p in s["polygon"]] + [s["com_y_m"] for s in snaps]
    fig, axes = plt.subplots(1, len(picks), figsize=(2.6 * len(picks), 3.0), squeeze=False)
    for ax, k in zip(axes[0], picks):
        s = snaps[k]
        if s["polygon"]:
            xs, ys = closed(s["polygon"])
            ax.fill(xs, ys, color="tab:blue", alpha=0.25)
            ax.plot(xs, ys, color="tab:blue", linewidth=1)
        ax.plot(s["com_x_m"], s["com_y_m"], "x", color="tab:red")
        if all_x and all(math.isfinite(v) for v in all_x + all_y):
            ax.set_xlim(min(all_x) - 0.02, max(all_x) + 0.02)
            ax.set_ylim(min(all_y) - 0.02, max(all_y) + 0.02)
        ax.set_aspect("equal", adjustable="box")
        label = int(s["label"])
        name = labels[label] if label < len(labels) else str(label)
        ax.set_title("t=%.2f s %s\n%s" % (s["time_s"], name, bounds_text(s)), fontsize=7)
        ax.tick_params(labelsize=6)
    fig.tight_layout()
    path = os.path.join(out_dir, "region_snapshots.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)


def main():
    parser = argparse.ArgumentParser(description="Plot a balance-controller log as PNGs.")
    parser.add_argument("log", help="per-tick log CSV (e.g. out/log.csv)")
    parser.add_argument("--regions", help="region-snapshot CSV (default: next to the log)")
    parser.add_argument("--out", default=".", help="output directory for the PNGs")
    args = parser.parse_args()

    try:
        import matplotlib
        matplotlib.use("Agg")  # headless
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is missing (%s): install it with `apt-get install python3-matplotlib`"
             " or `pip install matplotlib`" % e, status=3)

    if not os.path.isfile(args.log):
        fail("no such log file: %s" % args.log)
    regions = args.regions
    if regions is None:
        base = args.log[:-4] if args.log.endswith(".csv") else args.log
        regions = base + ".regions.csv"
    os.makedirs(args.out, exist_ok=True)

    meta, names, columns = read_csv(args.log)
    required = ["time_s", "phase", "com_x_m", "rh_target_fn_N", "region_margin_m", "t_total_us"]
    missing = [n for n in required if n not in columns]
    if missing:
        fail("%s: not a control-loop log (missing columns %s)" % (args.log, ", ".join(missing)))
    if not columns["time_s"]:
        fail("%s: the log has no records" % args.log)

    written = []
    plot_log(plt, meta, columns, args.out, written)
    if os.path.isfile(regions):
        rmeta, _, rcolumns = read_csv(regions)
        plot_regions(plt, rmeta, rcolumns, args.out, written)
    else:
        print("plot-log.py: no region snapshots (%s): skipping the region plots" % regions,
              file=sys.stderr)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
