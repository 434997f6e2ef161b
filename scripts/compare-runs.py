#!/usr/bin/env python3
"""Are two runs of a scenario the same behaviour? Compares their outputs byte for byte, timing apart.

usage: compare-runs.py DIR_A DIR_B [--scenario push-box]

Each DIR holds one run's outputs, as hrp4-controller (--log DIR --summary DIR/summary.json) and
scripts/vcan-scenario.sh write them: summary.json, <scenario>.csv, <scenario>.regions.csv and,
over CAN, emulator.json (the simulator's ground truth). Compared:
  * the JSON files key by key (nested keys flattened to a.b.c), every key but the timing ones
    (TIMING_KEYS: wall clock, tick times, hardware counters) and log_path (where the log was
    written): values as JSON texts, i.e. numbers at the full precision the writer used; where
    one writer printed fewer digits (older summaries: 9), at that precision, listed apart; keys
    only one side's writer has are listed, not counted as differences;
  * the CSV logs line by line: the '#' metadata lines and the header byte for byte, and in every
    record every field byte for byte but the timing columns (t_*_us: wall-clock durations of the
    tick's parts); a column renamed in case only (a unit suffix _n -> _N) is the same column.
Prints what was compared, what was left out, and every difference (the first few of a column);
exit 0 when identical, 1 when not, 2 when a file is missing from one side only.
"""
import argparse
import json
import os
import re
import sys

TIMING_KEYS = re.compile(
    r"^(tick_us(\..*)?|wall_time_s|realtime_ratio|tick_counters(\..*)?|max_lateness_us|"
    r"region_compute_max_us|cycle_cost_us(\..*)?|wall_s|.*_wall_s|.*\.wall_s)$")
IGNORED_KEYS = re.compile(r"^log_path$")
TIMING_COLUMN = re.compile(r"^t_.*_us$")


def flatten(value, prefix=""):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: json.dumps(value)}


def significant_digits(text):
    mantissa = text.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    return len(mantissa)


def same_at(a_text, b_text):
    """Two JSON numbers the same at the shorter text's precision (an older summary writer
    printed 9 significant digits, the newer the shortest text that reads back exactly)."""
    try:
        a, b = float(a_text), float(b_text)
    except ValueError:
        return False
    n = max(1, min(significant_digits(a_text), significant_digits(b_text)))
    return f"{a:.{n}g}" == f"{b:.{n}g}"


def compare_json(a_path, b_path):
    a = flatten(json.load(open(a_path)))
    b = flatten(json.load(open(b_path)))
    skipped = sorted(k for k in set(a) | set(b) if TIMING_KEYS.match(k) or IGNORED_KEYS.match(k))
    keys = sorted(k for k in set(a) & set(b) if k not in skipped)
    # A key one side's writer does not have (the summary gained fields between versions) is
    # listed, and is not a difference of behaviour.
    only = {side: sorted(k for k in set(x) - set(y) if k not in skipped)
            for side, x, y in (("A", a, b), ("B", b, a))}
    diffs = [f"  {k}: {a[k]} vs {b[k]}" for k in keys if a[k] != b[k] and not same_at(a[k], b[k])]
    rounded = [k for k in keys if a[k] != b[k] and same_at(a[k], b[k])]
    if rounded:
        print(f"  {len(rounded)} numbers equal at the shorter text's significant digits (one "
              f"writer printed fewer): " + ", ".join(f"{k}={a[k]}|{b[k]}" for k in rounded))
    print(f"{os.path.basename(a_path)}: {len(keys) - len(diffs)} of {len(keys)} common keys "
          f"identical (left out: {', '.join(skipped) or 'none'})")
    for side, ks in only.items():
        if ks:
            print(f"  only in {side}: " + ", ".join(f"{k}={(a if side == 'A' else b)[k]}"
                                                  for k in ks))
    for d in diffs:
        print(d)
    return not diffs


def compare_csv(a_path, b_path, max_shown=5):
    with open(a_path, "rb") as f:
        a_lines = f.read().split(b"\n")
    with open(b_path, "rb") as f:
        b_lines = f.read().split(b"\n")
    ok = True
    meta_a = [line for line in a_lines if line.startswith(b"#")]
    meta_b = [line for line in b_lines if line.startswith(b"#")]
    if meta_a != meta_b:
        ok = False
        print(f"{os.path.basename(a_path)}: metadata lines differ")
    rows_a = [line for line in a_lines if not line.startswith(b"#") and line]
    rows_b = [line for line in b_lines if not line.startswith(b"#") and line]
    if not rows_a or not rows_b or rows_a[0].lower() != rows_b[0].lower():
        print(f"{os.path.basename(a_path)}: the header lines differ")
        return False
    header = rows_a[0].decode().split(",")
    renamed = [f"{x}->{y}" for x, y in zip(header, rows_b[0].decode().split(",")) if x != y]
    if renamed:  # a unit suffix's spelling (_n -> _N): the same column, its values compared
        print(f"{os.path.basename(a_path)}: {len(renamed)} columns renamed in case only: "
              + ", ".join(renamed[:4]) + (", ..." if len(renamed) > 4 else ""))
    skip = [i for i, name in enumerate(header) if TIMING_COLUMN.match(name)]
    keep = [i for i in range(len(header)) if i not in skip]
    if len(rows_a) != len(rows_b):
        ok = False
        print(f"{os.path.basename(a_path)}: {len(rows_a) - 1} vs {len(rows_b) - 1} records")
    by_column = {}
    identical_bytes = 0
    for n, (ra, rb) in enumerate(zip(rows_a[1:], rows_b[1:]), start=1):
        if ra == rb:
            identical_bytes += 1
            continue
        fa, fb = ra.split(b","), rb.split(b",")
        if len(fa) != len(fb):
            by_column.setdefault("<field count>", []).append((n, len(fa), len(fb)))
            continue
        for i in keep:
            if fa[i] != fb[i]:
                by_column.setdefault(header[i], []).append((n, fa[i].decode(), fb[i].decode()))
    records = min(len(rows_a), len(rows_b)) - 1
    print(f"{os.path.basename(a_path)}: {records} records, {len(keep)} of {len(header)} columns "
          f"compared (left out: {', '.join(header[i] for i in skip) or 'none'}); "
          f"{identical_bytes} records identical with the timing columns too")
    for col, hits in by_column.items():
        ok = False
        print(f"  column {col}: {len(hits)} records differ, first at record(s) "
              + "; ".join(f"{h[0]}: {h[1]} vs {h[2]}" for h in hits[:max_shown]))
    if ok:
        print("  identical apart from the timing columns")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--scenario", default="push-box")
    args = ap.parse_args()
    files = ["summary.json", "emulator.json", f"{args.scenario}.csv",
             f"{args.scenario}.regions.csv"]
    ok, missing = True, False
    for name in files:
        pa, pb = os.path.join(args.a, name), os.path.join(args.b, name)
        if not os.path.exists(pa) and not os.path.exists(pb):
            continue
        if not (os.path.exists(pa) and os.path.exists(pb)):
            print(f"{name}: only in {'A' if os.path.exists(pa) else 'B'}")
            missing = True
            continue
        ok &= compare_json(pa, pb) if name.endswith(".json") else compare_csv(pa, pb)
    print("compare-runs:", "IDENTICAL" if ok and not missing else "DIFFERENT")
    return 2 if missing else (0 if ok else 1)


if __name__ == "__main__":
    sys.exit(main())
