#!/usr/bin/env python3
"""Plots the paper's Fig. "Impact of linearization" from paper_linearization's CSV files.

Usage: python3 scripts/plot-paper-evaluation.py DIR   (reads DIR/linearization_volume.csv and
DIR/linearization_time.csv, writes DIR/linearization.png)
  top:    region volume against the LP count of the projection method, one line per number of
          cone sides, and the 64-sided region's volume (exact method) as the reference
  bottom: computation time (median thread CPU time) against the number of sides, projection
          (solid) and exact (dashed), one colour per number of contact points
Needs python3-matplotlib (Debian). Exit status: 0 ok, 2 bad arguments or input, 3 no matplotlib.
"""

import csv
import os
import sys


def fail(message, status=2):
    print("plot-paper-evaluation.py: " + message, file=sys.stderr)
    sys.exit(status)


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def main():
    if len(sys.argv) != 2:
        fail("usage: plot-paper-evaluation.py DIR")
    d = sys.argv[1]
    volume = read(os.path.join(d, "linearization_volume.csv"))
    timing = read(os.path.join(d, "linearization_time.csv"))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib is missing (Debian: python3-matplotlib)", 3)

    ref = [r for r in volume if r["method"] == "exact"]
    if not ref or not timing:
        fail(f"{d}: no reference volume or no timing rows")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 7.2))
    reference = float(ref[0]["volume_m3"])
    sides = sorted({int(r["sides"]) for r in volume if r["method"] == "projection"})
    for s in sides:
        rows = [r for r in volume if r["method"] == "projection" and int(r["sides"]) == s]
        top.plot([int(r["lp_solves"]) for r in rows], [float(r["volume_m3"]) for r in rows],
                 label=f"{s} sides")
    top.axhline(reference, color="k", linestyle="--", linewidth=1,
                label=f"64 sides (exact): {reference:.4f} m$^3$")
    top.set_xlabel("iterations (LPs solved)")
    top.set_ylabel("region volume (m$^3$)")
    top.set_ylim(0.8 * reference, 1.01 * reference)
    top.set_title(f"set {ref[0]['set']}: {ref[0]['points']} contact points, 8 CoM accelerations",
                  fontsize=9)
    top.legend(fontsize=7, loc="lower right")
    top.grid(alpha=0.3)

    points = sorted({int(r["points"]) for r in timing})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, p in enumerate(points):
        for method, style in (("projection", "-"), ("exact", "--")):
            rows = sorted((r for r in timing if int(r["points"]) == p and r["method"] == method),
                          key=lambda r: int(r["sides"]))
            bottom.plot([int(r["sides"]) for r in rows], [float(r["median_cpu_ms"]) for r in rows],
                        style, marker="o", markersize=3, color=colours[i % len(colours)],
                        label=f"{method}, {p} points")
    bottom.set_yscale("log")
    bottom.set_xlabel("friction cone sides")
    bottom.set_ylabel("computation time (ms, CPU, median)")
    bottom.legend(fontsize=7, ncol=2)
    bottom.grid(alpha=0.3, which="both")
    fig.tight_layout()
    out = os.path.join(d, "linearization.png")
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
