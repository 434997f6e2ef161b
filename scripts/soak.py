#!/usr/bin/env python3
"""Soak: the three scenarios back to back for a given span of simulated time, and a figure table.

Each scenario runs as one long process, `hrp4-controller --scenario S --repeat N` (N runs, each
from a fresh start: a new simulated world and loop, since a scenario script starts from
half-sitting with the table and the box at their places and cannot continue from another's end),
lock-step (as fast as the machine allows; --realtime paces it to the wall clock instead). The
span is split evenly between the scenarios; their processes run one after the other, or side by
side with --parallel (the same work in a third of the wall time on a machine with spare cores). What it checks, run by run and over the process:

  memory     the process's resident set (VmRSS), sampled from /proc every --sample-s while it
             runs, and the allocator's bytes in use (mallinfo2) at each run's end: neither may
             grow after the first run (RSS by more than --rss-slack-kb, the bytes in use by more
             than --heap-slack-b); the program returns the freed pages between runs
             (malloc_trim), so a run's resident set does not carry the last's
  estimator  |estimated - simulated base position| at each run's last tick (the program's
             line) and its maximum over the run (the log's base_error_m): no growth from run to
             run, and under --base-error-mm
  sameness   each run's log, timing columns apart, the same bytes as the first run's (the runs
             are fresh starts of one deterministic computation)
  deadline   overruns (the loop's deadline misses) and the ticks whose computation took over
             5 ms (the log's t_total_us; wall-clock: the machine's load is in it)
  log        records dropped by the log writer (the program's count) and the log's rows against
             the run's ticks
  outcome    every run completed, no fall

usage: soak.py [--build DIR] [--sim-s 600] [--out DIR] [--scenarios a,b,c] [--realtime] [--parallel]
              [--run-s S]  (each run cut at S s: a short soak, the CTest soak_short)
Exit 0 when every check holds, 1 otherwise, 2 when the program could not be run.
"""
import argparse
import csv
import hashlib
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

SCENARIO_S = {"force-regulation": 14.5, "push-box": 25.5, "push-light-box": 25.5}
RUN_LINE = re.compile(r"^run (\d+)/(\d+): (.*)$")
PERIOD_US = 5000.0
TIMING_COLUMN = re.compile(r"^t_.*_us$")


def parse_run_line(text):
    """'outcome completed sim_s 14.5 ...' -> dict (numbers as float, outcome may have spaces)."""
    m = re.match(r"outcome (.*?) sim_s (.*)$", text)
    if not m:
        return None
    fields = {"outcome": m.group(1)}
    words = ("sim_s " + m.group(2)).split()
    for k, v in zip(words[0::2], words[1::2]):
        fields[k] = float(v) if "." in v else int(v)
    return fields


def read_log(path):
    """Rows, max base error (m), ticks over the 5 ms period, overrun flags of one run's log and
    a digest of everything in it but the timing columns (t_*_us)."""
    rows, base_max, over_period, overrun_rows = 0, 0.0, 0, 0
    digest = hashlib.sha256()
    with open(path, newline="") as f:
        lines = (line for line in f if not line.startswith("#"))
        for r in csv.DictReader(lines):
            rows += 1
            digest.update(",".join(v for k, v in r.items() if not TIMING_COLUMN.match(k)).encode())
            e = float(r["base_error_m"])
            if math.isfinite(e):
                base_max = max(base_max, e)
            if float(r["t_total_us"]) > PERIOD_US:
                over_period += 1
            overrun_rows += int(r["overrun"])
    return rows, base_max, over_period, overrun_rows, digest.hexdigest()


class RssSampler(threading.Thread):
    def __init__(self, pid, period_s):
        super().__init__(daemon=True)
        self.pid, self.period_s, self.samples, self.stopped = pid, period_s, [], False

    def run(self):
        t0 = time.monotonic()
        while not self.stopped:
            try:
                with open(f"/proc/{self.pid}/status") as f:
                    for line in f:
                        if line.startswith("VmRSS:"):
                            self.samples.append((time.monotonic() - t0, int(line.split()[1])))
            except OSError:
                return
            time.sleep(self.period_s)


def soak_scenario(args, scenario, repeats, results=None):
    out = os.path.join(args.out, scenario)
    os.makedirs(out, exist_ok=True)
    cmd = [args.controller or os.path.join(args.build, "firmware", "hrp4-controller"),
           "--scenario", scenario,
           "--repeat", str(repeats), "--log", out, "--summary", os.path.join(out, "summary.json")]
    if args.realtime:
        cmd.append("--realtime")
    if args.run_s:
        cmd += ["--duration-s", str(args.run_s)]
    print("soak:", " ".join(cmd), flush=True)
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    sampler = RssSampler(proc.pid, args.sample_s)
    sampler.start()
    runs = []
    for line in proc.stdout:
        m = RUN_LINE.match(line.strip())
        if m:
            fields = parse_run_line(m.group(3))
            fields["wall_end_s"] = time.monotonic() - t0
            runs.append(fields)
            print(f"soak: {scenario} {line.strip()}", flush=True)
    rc = proc.wait()
    sampler.stopped = True
    sampler.join()
    for k, run in enumerate(runs, start=1):
        log = os.path.join(out, f"{scenario}.run{k}.csv")
        (run["log_rows"], run["base_error_max_m"], run["ticks_over_5ms"], run["overrun_rows"],
         run["log_digest"]) = read_log(log)
        if not args.keep_logs and k < len(runs):  # the last run's log stays for inspection
            os.remove(log)
            regions = log[:-4] + ".regions.csv"
            if os.path.exists(regions):
                os.remove(regions)
    res = {"scenario": scenario, "repeats": repeats, "rc": rc, "runs": runs,
           "rss": sampler.samples, "wall_s": time.monotonic() - t0}
    if results is not None:
        results[scenario] = res
    return res


def judge(res, args):
    """The figures of one scenario's process and the checks that fail (a list of reasons)."""
    runs, rss = res["runs"], res["rss"]
    fails = []
    if res["rc"] != 0:
        fails.append(f"exit code {res['rc']}")
    if len(runs) != res["repeats"]:
        fails.append(f"{len(runs)} of {res['repeats']} runs reported")
    if not runs:
        return {}, fails
    # RSS after the first run's end (configure and the first run's growth are init) vs later.
    first_end = runs[0]["wall_end_s"]
    later = [kb for t, kb in rss if t > first_end]
    rss_first = runs[0]["rss_kB"]
    rss_growth = (max(later) - rss_first) if later else 0
    # The allocator's bytes in use at the runs' ends move by a few hundred bytes either way (a
    # worker thread may get the main arena in one run and another arena in the next): a leak is
    # the last run above the smaller of the first two by more than --heap-slack-b.
    heap = [r["heap_in_use_B"] for r in runs]
    heap_growth = heap[-1] - min(heap[:2])
    ends = [r["base_error_end_mm"] for r in runs]
    fig = {
        "scenario": res["scenario"],
        "runs": len(runs),
        "sim_s": sum(r["sim_s"] for r in runs),
        "wall_s": res["wall_s"],
        "rss_first_kB": rss_first,
        "rss_max_kB": max(kb for _, kb in rss) if rss else float("nan"),
        "rss_last_kB": runs[-1]["rss_kB"],
        "rss_growth_kB": rss_growth,
        "rss_samples": len(rss),
        "heap_first_B": heap[0],
        "heap_growth_B": heap_growth,
        "heap_spread_B": max(heap) - min(heap),
        "base_end_mm_first": ends[0],
        "base_end_mm_last": ends[-1],
        "base_end_mm_max": max(ends),
        "base_end_mm_spread": max(ends) - min(ends),
        "base_max_mm": 1e3 * max(r["base_error_max_m"] for r in runs),
        "overruns": sum(int(r["overruns"]) for r in runs),
        "ticks_over_5ms": sum(r["ticks_over_5ms"] for r in runs),
        "tick_max_us": max(r["tick_max_us"] for r in runs),
        "log_dropped": sum(int(r["log_dropped"]) for r in runs),
        "log_rows_missing": sum(int(r["ticks"]) - r["log_rows"] for r in runs),
        "falls": sum(int(r["fell"]) for r in runs),
        # Fresh starts of one scenario are the same computation: their logs, timing apart,
        # must be the same bytes (state leaking from one run into the next would show here).
        "runs_like_first": sum(1 for r in runs if r["log_digest"] == runs[0]["log_digest"]),
        "not_completed": sum(1 for r in runs if r["outcome"] != "completed"),
    }
    if fig["not_completed"]:
        fails.append(f"{fig['not_completed']} runs not completed")
    if fig["falls"]:
        fails.append(f"{fig['falls']} falls")
    if rss_growth > args.rss_slack_kb:
        fails.append(f"RSS grew {rss_growth} kB after the first run")
    if heap_growth > args.heap_slack_b:
        fails.append(f"heap in use grew {heap_growth} B after the first run")
    if fig["base_max_mm"] > args.base_error_mm:
        fails.append(f"base estimate off by {fig['base_max_mm']:.2f} mm")
    if fig["base_end_mm_spread"] > args.base_drift_mm:
        fails.append(f"base error at the runs' ends spreads {fig['base_end_mm_spread']:.3f} mm")
    if fig["runs_like_first"] != len(runs):
        fails.append(f"only {fig['runs_like_first']} of {len(runs)} logs equal the first's "
                     "(timing columns apart)")
    if fig["overruns"]:
        fails.append(f"{fig['overruns']} overruns")
    if fig["log_dropped"] or fig["log_rows_missing"]:
        fails.append(f"log: {fig['log_dropped']} dropped, {fig['log_rows_missing']} rows missing")
    if args.strict_tick and fig["ticks_over_5ms"]:
        fails.append(f"{fig['ticks_over_5ms']} ticks over 5 ms")
    return fig, fails


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--controller", help="the hrp4-controller program (default BUILD/firmware/)")
    ap.add_argument("--sim-s", type=float, default=600.0, help="simulated time in all (s)")
    ap.add_argument("--scenarios", default="force-regulation,push-box,push-light-box")
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--realtime", action="store_true", help="pace to the wall clock")
    ap.add_argument("--run-s", type=float, default=0.0,
                    help="cut each run at this much controller time (a short soak: the CTest)")
    ap.add_argument("--parallel", action="store_true",
                    help="the scenarios' processes side by side instead of one after the other")
    ap.add_argument("--sample-s", type=float, default=1.0, help="RSS sampling period")
    ap.add_argument("--rss-slack-kb", type=int, default=256,
                    help="RSS growth after the first run still accepted (page-granular noise)")
    ap.add_argument("--heap-slack-b", type=int, default=4096,
                    help="growth of the allocator's bytes in use from the first runs to the last")
    ap.add_argument("--base-error-mm", type=float, default=20.0)
    ap.add_argument("--base-drift-mm", type=float, default=1.0,
                    help="spread of the base error at the runs' ends")
    ap.add_argument("--strict-tick", action="store_true",
                    help="fail on any tick computation over 5 ms (wall clock: needs a quiet machine)")
    ap.add_argument("--keep-logs", action="store_true")
    ap.add_argument("--json", help="write the figures as JSON here")
    args = ap.parse_args()
    scenarios = args.scenarios.split(",")
    for s in scenarios:
        if s not in SCENARIO_S:
            print(f"soak: unknown scenario {s}", file=sys.stderr)
            return 2
    share = args.sim_s / len(scenarios)
    def run_s(s):
        return min(args.run_s, SCENARIO_S[s]) if args.run_s else SCENARIO_S[s]

    repeats = {s: max(1, math.ceil(share / run_s(s) - 1e-9)) for s in scenarios}
    if args.parallel:
        done = {}
        threads = [threading.Thread(target=soak_scenario, args=(args, s, repeats[s], done))
                   for s in scenarios]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        results = [done[s] for s in scenarios]
    else:
        results = [soak_scenario(args, s, repeats[s]) for s in scenarios]
    figs, all_fails = [], []
    for res in results:
        fig, fails = judge(res, args)
        if fig:
            figs.append(fig)
        all_fails += [f"{res['scenario']}: {f}" for f in fails]
    cols = [("scenario", "{}"), ("runs", "{}"), ("sim_s", "{:.1f}"), ("wall_s", "{:.1f}"),
            ("rss_first_kB", "{}"), ("rss_last_kB", "{}"), ("rss_growth_kB", "{}"), ("heap_growth_B", "{}"), ("heap_spread_B", "{}"),
            ("base_end_mm_first", "{:.3f}"), ("base_end_mm_last", "{:.3f}"),
            ("base_end_mm_spread", "{:.3f}"), ("base_max_mm", "{:.2f}"), ("overruns", "{}"),
            ("ticks_over_5ms", "{}"), ("tick_max_us", "{:.0f}"), ("log_dropped", "{}"),
            ("log_rows_missing", "{}"), ("falls", "{}"), ("runs_like_first", "{}")]
    print()
    print("| " + " | ".join(c for c, _ in cols) + " |")
    print("|" + "---|" * len(cols))
    for fig in figs:
        print("| " + " | ".join(f.format(fig[c]) for c, f in cols) + " |")
    total_sim = sum(f["sim_s"] for f in figs)
    total_wall = (max if args.parallel else sum)(f["wall_s"] for f in figs)
    print(f"\nsoak: {total_sim:.1f} s simulated in {total_wall:.1f} s wall "
          f"({total_sim / total_wall:.2f}x real time, {'paced' if args.realtime else 'lock-step'}"
          f"{', the scenarios side by side' if args.parallel else ''}; "
          f"load average {os.getloadavg()[0]:.2f})")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"figures": figs, "failures": all_fails, "sim_s": total_sim,
                       "wall_s": total_wall, "raw": results}, f, indent=2)
    for f in all_fails:
        print("soak: FAIL", f)
    print("soak:", "PASS" if not all_fails else "FAIL")
    return 0 if not all_fails else 1


if __name__ == "__main__":
    sys.exit(main())
