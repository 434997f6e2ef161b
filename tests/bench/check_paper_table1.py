#!/usr/bin/env python3
"""CTest check of paper_table1 (label paper): runs it on one recorded contact set per point
count and checks that the output is well-formed (table1.md / table1.csv / table1_sets.csv:
columns, one row per method and point count, finite non-negative times that add up) and,
against an independent method, that both projection variants converge to the exact region:
every projection volume is within 2 % of the exact method's volume and not above it by more
than 0.1 % (the projection returns an inner approximation; the exact region is simplified from
the inside to 10 um). Exit 0 ok, 1 a check failed.

Usage: check_paper_table1.py PAPER_TABLE1 SETS.bin OUT_DIR
"""

import csv
import math
import os
import subprocess
import sys

METHODS = ("projection-support", "projection-volume", "exact")


def main():
    exe, sets, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    run = subprocess.run([exe, sets, "--out", out, "--per-count", "1", "--repeat", "1"],
                         capture_output=True, text=True)
    print(run.stdout, run.stderr)
    errors = []
    if run.returncode != 0:
        errors.append(f"paper_table1 exited {run.returncode}")
    with open(os.path.join(out, "table1_sets.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "table1.csv"), newline="") as f:
        table = list(csv.DictReader(f))
    with open(os.path.join(out, "table1.md")) as f:
        md = f.read().splitlines()
    counts = sorted({int(r["points"]) for r in rows})
    if len(counts) < 2:
        errors.append(f"expected sets of several point counts, got {counts}")
    if len(rows) != 3 * len(counts) or len(table) != 3 * len(counts):
        errors.append(f"{len(rows)} set rows, {len(table)} table rows for {len(counts)} counts")
    if {r["method"] for r in table} != set(METHODS):
        errors.append(f"methods {sorted({r['method'] for r in table})}")
    for r in rows:
        t = {k: float(r[k]) for k in ("solve_ms", "measure_ms", "update_ms", "total_ms")}
        if any(not math.isfinite(v) or v < 0 for v in t.values()) or t["total_ms"] <= 0:
            errors.append(f"set {r['set']} {r['method']}: times {t}")
        if r["method"] != "exact" and t["solve_ms"] + t["measure_ms"] + t["update_ms"] > t["total_ms"] * 1.001:
            errors.append(f"set {r['set']} {r['method']}: phases exceed the total {t}")
        if r["status"] != "ok" or int(r["iterations"]) <= 0:
            errors.append(f"set {r['set']} {r['method']}: {r['status']}, {r['iterations']} iterations")
    exact = {r["set"]: float(r["volume_m3"]) for r in rows if r["method"] == "exact"}
    for r in rows:
        if r["method"] == "exact":
            continue
        v, e = float(r["volume_m3"]), exact[r["set"]]
        if not (0.98 * e <= v <= 1.001 * e):
            errors.append(f"set {r['set']} {r['method']}: volume {v} vs exact {e}")
    # Markdown: header, separator, the 6 rows and the set counts, 1 + 3 x counts columns.
    if len(md) != 9 or any(line.count("|") != 2 + 3 * len(counts) for line in md):
        errors.append(f"table1.md: {len(md)} lines, columns {[l.count('|') for l in md]}")
    for e in errors:
        print("FAIL: " + e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
