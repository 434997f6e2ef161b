#!/usr/bin/env python3
"""Runs one timing program under callgrind, checks its instruction counts against budgets.json.

Each sample is a callgrind dump the program triggers with timing::count(label, ...)
(callgrind_count.hpp): collection is on only inside the measured call, so a dump's total is the
exact number of instructions the call executed. A label counted once is one metric `label`; a
label counted several times is a series reported as `label/median` and `label/max`.

Exit codes: 0 pass, 1 fail, 77 skip (valgrind absent, or the budgets were recorded with another
toolchain: then only the determinism of the counts is checked).
"""
import argparse
import glob
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

SKIP = 77
UNDER_BUDGET_FRACTION = 0.90  # a count more than 10 % under its budget fails: lower the budget


def run_once(valgrind, program, args, workdir):
    out = os.path.join(workdir, "cg.out")
    for f in glob.glob(out + "*"):
        os.remove(f)
    cmd = [valgrind, "--tool=callgrind", "--collect-atstart=no", "--instr-atstart=no",
           "--dump-line=no",
           "--callgrind-out-file=" + out, "-q", program] + args
    t0 = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.monotonic() - t0
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout + proc.stderr)
        raise SystemExit(f"FAIL: {' '.join(cmd)} exited with {proc.returncode}")
    samples = {}  # label -> [counts in order]
    dumps = []
    for path in glob.glob(out + ".*"):
        suffix = path.rsplit(".", 1)[1]
        if suffix.isdigit():
            dumps.append((int(suffix), path))
    for _, path in sorted(dumps):
        label, total = None, None
        with open(path) as f:
            for line in f:
                if line.startswith("desc: Trigger: Client Request: "):
                    label = line[len("desc: Trigger: Client Request: "):].strip()
                elif line.startswith("totals:") or line.startswith("summary:"):
                    total = int(line.split()[1])
                    break
        if label is None or total is None:
            raise SystemExit(f"FAIL: cannot parse callgrind dump {path}")
        samples.setdefault(label, []).append(total)
    info = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0] == "timing-info":
            info.setdefault(parts[1], {})[parts[2]] = float(parts[3])
    if not samples:
        raise SystemExit("FAIL: the program produced no sample (is it instrumented?)")
    return samples, info, seconds


def metrics_of(samples):
    m = {}
    for label, counts in samples.items():
        if len(counts) == 1:
            m[label] = counts[0]
        else:
            m[label + "/median"] = int(statistics.median_low(counts))
            m[label + "/max"] = max(counts)
    return m


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--valgrind", default=shutil.which("valgrind") or "")
    p.add_argument("--program", required=True)
    p.add_argument("--budgets", required=True)
    p.add_argument("--toolchain", required=True, help="compiler, version, build type, processor")
    p.add_argument("--repeat", type=int, default=1, help="runs whose counts must be identical")
    p.add_argument("--results-dir", default=os.environ.get("TIMING_RESULTS_DIR", ""))
    p.add_argument("--name", required=True)
    p.add_argument("args", nargs="*", help="arguments of the program (its case)")
    a = p.parse_args()

    if not a.valgrind or not os.path.exists(a.valgrind):
        print("SKIP: valgrind not found (Debian package valgrind): no instruction counts")
        return SKIP
    with tempfile.TemporaryDirectory(prefix="timing-") as tmp:
        samples, info, seconds = run_once(a.valgrind, a.program, a.args, tmp)
        for r in range(1, a.repeat):
            again, _, s2 = run_once(a.valgrind, a.program, a.args, tmp)
            seconds += s2
            if again != samples:
                for label in sorted(set(samples) | set(again)):
                    if samples.get(label) != again.get(label):
                        print(f"FAIL: run {r + 1} of {label}: {again.get(label)} != {samples.get(label)}")
                return 1
            print(f"deterministic: run {r + 1} gave the same {sum(map(len, samples.values()))} counts")

    metrics = metrics_of(samples)
    with open(a.budgets) as f:
        budgets = json.load(f)
    if a.results_dir:
        os.makedirs(a.results_dir, exist_ok=True)
        with open(os.path.join(a.results_dir, a.name + ".json"), "w") as f:
            json.dump({"toolchain": a.toolchain, "metrics": metrics, "info": info,
                       "samples": {k: len(v) for k, v in samples.items()}}, f, indent=1)

    print(f"{'function':40s} {'instructions':>14s} {'budget':>14s}  samples")
    failures = []
    functions = budgets.get("functions", {})
    for key, count in sorted(metrics.items()):
        label = key.split("/")[0]
        entry = functions.get(key)
        budget = entry["budget"] if entry else None
        print(f"{key:40s} {count:14d} {budget if budget else '-':>14}  {len(samples[label])}")
        for k, v in sorted(info.get(label, {}).items()):
            print(f"    {k} = {v:g}")
        if budget is None:
            failures.append(f"{key}: no budget in {a.budgets} (tests/timing/update_budgets.py)")
        elif count > budget:
            failures.append(f"{key}: {count} instructions exceed the budget {budget} "
                            f"(+{100.0 * (count - budget) / budget:.1f} %)")
        elif count < UNDER_BUDGET_FRACTION * budget:
            failures.append(f"{key}: {count} instructions are more than 10 % under the budget "
                            f"{budget}: lower it (tests/timing/update_budgets.py)")
    print(f"valgrind time: {seconds:.1f} s")
    if budgets.get("toolchain") != a.toolchain:
        print(f"SKIP: budgets recorded with '{budgets.get('toolchain')}', this build is "
              f"'{a.toolchain}': counts are deterministic but not comparable")
        return SKIP
    for msg in failures:
        print("FAIL: " + msg)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
