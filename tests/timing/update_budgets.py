#!/usr/bin/env python3
"""Rewrites tests/timing/budgets.json from a run of the timing tests.

    TIMING_RESULTS_DIR=/tmp/timing-results ctest --test-dir build -L timing
    python3 tests/timing/update_budgets.py /tmp/timing-results

Every measured function gets budget = measured x (1 + headroom), rounded up (headroom 5 %
by default: a test fails above its budget, and more than 10 % under it). --only NAME... limits
the update to those functions (the others keep their entries); the toolchain of the results
replaces the file's (all results must come from one toolchain).
"""
import argparse
import glob
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("results_dir")
    p.add_argument("--budgets", default=os.path.join(HERE, "budgets.json"))
    p.add_argument("--headroom", type=float, default=0.05)
    p.add_argument("--only", nargs="*", default=None)
    a = p.parse_args()
    with open(a.budgets) as f:
        budgets = json.load(f)
    functions = budgets.setdefault("functions", {})
    toolchains = set()
    changed = 0
    for path in sorted(glob.glob(os.path.join(a.results_dir, "*.json"))):
        with open(path) as f:
            r = json.load(f)
        toolchains.add(r["toolchain"])
        for key, count in r["metrics"].items():
            if a.only is not None and key.split("/")[0] not in a.only and key not in a.only:
                continue
            old = functions.get(key, {})
            functions[key] = {"budget": int(math.ceil(count * (1.0 + a.headroom))), "measured": count}
            if old.get("measured") != count:
                print(f"{key}: {old.get('measured')} -> {count}")
                changed += 1
    if len(toolchains) != 1:
        sys.exit(f"results from {len(toolchains)} toolchains: {sorted(toolchains)}")
    budgets["toolchain"] = toolchains.pop()
    budgets["functions"] = dict(sorted(functions.items()))
    with open(a.budgets, "w") as f:
        json.dump(budgets, f, indent=2)
        f.write("\n")
    print(f"{a.budgets}: {changed} counts changed, toolchain {budgets['toolchain']}")


if __name__ == "__main__":
    main()
