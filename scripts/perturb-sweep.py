#!/usr/bin/env python3
"""Runs hrp4-controller --perturb SEED over N seeds of each scenario in parallel jobs and writes
a Markdown and a CSV table (seed, scenario, outcome, box displacement, minimum margin, force
RMS per hand) with the totals.

  scripts/perturb-sweep.py [--controller build/firmware/hrp4-controller] [--seeds 100]
      [--first-seed 1] [--scenarios force-regulation push-box push-light-box] [--jobs 2]
      [--out out/perturb] [--nice 10] [--duration-s S] [--keep-logs]

Outcome of a run (from its JSON summary and exit code):
  fall          the simulator saw the base drop (summary "fell")
  qp failure    the QP failed on some tick ("qp_failures" > 0)
  safe stop     the input monitor detected a fault and the safe behaviour ran (the reason:
                the monitor's fault, device, index and time)
  ok            the scenario completed (exit code 0)
  anything else: the controller's outcome token and exit code.
A run whose CoM left the region on some tick is marked in the "com outside" column. Runs
already summarised in --out are not run again (delete the folder to start over). Exit code: 0
when there is no fall, no QP failure and no CoM outside the region; 1 otherwise.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import pathlib
import subprocess
import sys


def classify(summary, rc):
    if summary is None:
        return "no summary (exit %d)" % rc
    if summary.get("fell"):
        return "fall"
    if (summary.get("qp_failures") or 0) > 0:
        return "qp failure"
    d = summary.get("detected_fault")
    if d:
        return "safe stop: %s on %s %s at %.2f s" % (d["fault"], d["device"], d["index"],
                                                     d["time_s"])
    if summary.get("outcome") == "completed" and rc == 0:
        return "ok"
    return "%s (exit %d)" % (summary.get("outcome"), rc)


def run_one(args, scenario, seed):
    out = pathlib.Path(args.out)
    summary_path = out / ("%s-%d.json" % (scenario, seed))
    rc_path = out / ("%s-%d.rc" % (scenario, seed))
    if not (summary_path.exists() and rc_path.exists()):
        log_dir = out / "logs" / ("%s-%d" % (scenario, seed))
        cmd = ["nice", "-n", str(args.nice), args.controller, "--scenario", scenario,
               "--perturb", str(seed), "--log", str(log_dir), "--summary", str(summary_path)]
        if args.duration_s:
            cmd += ["--duration-s", str(args.duration_s)]
        with open(out / ("%s-%d.txt" % (scenario, seed)), "w") as text:
            rc = subprocess.call(cmd, stdout=text, stderr=subprocess.STDOUT)
        rc_path.write_text("%d\n" % rc)
        if not args.keep_logs and log_dir.is_dir():  # absent when the run stopped at its arguments
            for f in log_dir.glob("*.csv"):
                f.unlink()
            log_dir.rmdir()
    rc = int(rc_path.read_text())
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, ValueError):
        summary = None
    return scenario, seed, rc, summary


def fmt(v, scale=1.0, digits=1):
    return "" if v is None else "%.*f" % (digits, v * scale)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    root = pathlib.Path(__file__).resolve().parent.parent
    p.add_argument("--controller", default=str(root / "build" / "firmware" / "hrp4-controller"))
    p.add_argument("--seeds", type=int, default=100)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--scenarios", nargs="+",
                   default=["force-regulation", "push-box", "push-light-box"])
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out", default="out/perturb")
    p.add_argument("--nice", type=int, default=10)
    p.add_argument("--duration-s", type=float, default=0.0)
    p.add_argument("--keep-logs", action="store_true")
    args = p.parse_args()
    pathlib.Path(args.out).mkdir(parents=True, exist_ok=True)

    # Seed-major order: an interrupted sweep has about as many seeds of each scenario.
    work = [(s, seed) for seed in range(args.first_seed, args.first_seed + args.seeds)
            for s in args.scenarios]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for scenario, seed, rc, summary in pool.map(lambda w: run_one(args, *w), work):
            s = summary or {}
            rms = s.get("force_rms_error_N") or {}
            row = {
                "seed": seed, "scenario": scenario, "outcome": classify(summary, rc),
                "exit": rc,
                "box_displacement_mm": fmt(s.get("box_displacement_m"), 1e3),
                "min_margin_mm": fmt(s.get("min_margin_m"), 1e3),
                "force_rms_right_N": fmt(rms.get("right_hand"), 1.0, 2),
                "force_rms_left_N": fmt(rms.get("left_hand"), 1.0, 2),
                "com_outside_ticks": s.get("com_outside_region_ticks", ""),
            }
            rows.append(row)
            print("%-16s seed %4d: %s" % (scenario, seed, row["outcome"]), flush=True)

    out = pathlib.Path(args.out)
    with open(out / "perturb-sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    kinds = ["ok", "safe stop", "fall", "qp failure"]
    lines = ["# Perturbation sweep", "",
             "| scenario | runs | ok | safe stop | fall | QP failure | other | CoM outside |",
             "|---|---|---|---|---|---|---|---|"]
    bad = 0
    for scenario in args.scenarios + ["all"]:
        rs = [r for r in rows if scenario in ("all", r["scenario"])]
        counts = [sum(r["outcome"].startswith(k) for r in rs) for k in kinds]
        other = len(rs) - sum(counts)
        outside = sum(1 for r in rs if r["com_outside_ticks"] not in ("", 0))
        lines.append("| %s | %d | %s | %d | %d |" % (scenario, len(rs),
                     " | ".join(str(c) for c in counts), other, outside))
        if scenario == "all":
            bad = counts[2] + counts[3] + outside
    lines += ["", "| seed | scenario | outcome | box displacement (mm) | min margin (mm) | "
              "force RMS right (N) | force RMS left (N) | CoM outside (ticks) |",
              "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %s | %s | %s | %s | %s | %s | %s |" % (
            r["seed"], r["scenario"], r["outcome"], r["box_displacement_mm"],
            r["min_margin_mm"], r["force_rms_right_N"], r["force_rms_left_N"],
            r["com_outside_ticks"]))
    (out / "perturb-sweep.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:len(args.scenarios) + 5]))
    print("tables: %s, %s" % (out / "perturb-sweep.md", out / "perturb-sweep.csv"))
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
