#!/usr/bin/env python3
"""Checks the --summary JSON of an hrp4-controller run (tests/firmware/CMakeLists.txt).

Usage: check_controller_summary.py SUMMARY --scenario NAME --ticks N --log-dir DIR [--plots]
                                   [--max-right-force-rms-N F]

Parsed strictly (no NaN / Infinity literals, no duplicate keys) by Python's json module, an
independent parser. Checks the keys and their types, the values of a short completed run
(outcome, ticks, no fall, no fault), relations that must hold between fields (sim time = ticks x
5 ms, realtime_ratio = sim / wall, p50 <= p99 <= max), the log file in DIR, and with --plots the
PNGs when a python3 with matplotlib exists (the program looks for one the same way). With
--max-right-force-rms-N: the right hand was force-regulated (some regulated ticks) and the RMS
of its force error over those ticks is at most F.
"""

import argparse
import json
import math
import os
import subprocess
import sys

PERIOD_S = 0.005

REQUIRED = {
    "scenario": str, "backend": str, "outcome": str, "fell": bool,
    "box_displacement_m": float, "force_rms_error_N": dict, "force_max_error_N": dict,
    "min_margin_m": float, "com_outside_region_ticks": int, "tick_us": dict,
    "qp_failures": int, "estimator_degraded_ticks": int, "ticks": int, "overruns": int, "sim_time_s": float,
    "wall_time_s": float, "realtime_ratio": float, "base_height_min_m": float,
    "foot_slip_max_m": float, "fault": type(None),
}

errors = []


def check(cond, message):
    if not cond:
        errors.append(message)


def is_type(value, t):
    if t is float:  # a JSON number (an integer-looking one is fine), never a bool
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if t is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, t)


def reject_constant(name):
    raise ValueError("non-JSON constant %s" % name)


def no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    dup = {k for k in keys if keys.count(k) > 1}
    if dup:
        raise ValueError("duplicate keys %s" % sorted(dup))
    return dict(pairs)


def has_matplotlib():
    for py in ("python3", "/usr/bin/python3"):
        try:
            if subprocess.run([py, "-c", "import matplotlib"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0:
                return True
        except OSError:
            pass
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("summary")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--ticks", type=int, required=True)
    ap.add_argument("--log-dir", required=True)
    ap.add_argument("--plots", action="store_true")
    ap.add_argument("--max-right-force-rms-N", type=float)
    a = ap.parse_args()

    with open(a.summary, "r", encoding="utf-8") as f:
        text = f.read()
    try:
        s = json.loads(text, parse_constant=reject_constant, object_pairs_hook=no_duplicates)
    except ValueError as e:
        print("not valid JSON: %s\n%s" % (e, text))
        return 1
    if not isinstance(s, dict):
        print("not a JSON object")
        return 1

    for key, t in REQUIRED.items():
        if key not in s:
            errors.append("missing key %s" % key)
        elif not is_type(s[key], t):
            errors.append("%s is %r, expected %s" % (key, s[key], t.__name__))
    if errors:
        print("\n".join(errors))
        return 1

    check(s["scenario"] == a.scenario, "scenario %r" % s["scenario"])
    check(s["backend"] == "sim", "backend %r" % s["backend"])
    check(s["outcome"] == "completed", "outcome %r" % s["outcome"])
    check(s["fell"] is False, "fell")
    check(s["ticks"] == a.ticks, "ticks %d, expected %d" % (s["ticks"], a.ticks))
    check(s["fault"] is None, "fault %r" % s["fault"])
    check(s["overruns"] >= 0 and s["qp_failures"] >= 0, "negative counts")
    # A nominal run always has a foot down and valid, fresh readings, but for tick 0: it reads
    # the sample the activation's last settle tick already consumed (stale, estimate kept).
    check(s["estimator_degraded_ticks"] <= 1,
          "estimator degraded on %r ticks" % s["estimator_degraded_ticks"])
    if a.max_right_force_rms_N is not None:
        regulated = s.get("force_regulated_ticks", {}).get("right_hand")
        rms = s["force_rms_error_N"].get("right_hand")
        check(is_type(regulated, int) and regulated > 0, "right hand regulated ticks %r" % regulated)
        check(is_type(rms, float) and rms <= a.max_right_force_rms_N,
              "right hand force RMS error %r N, limit %g N" % (rms, a.max_right_force_rms_N))
    for group in ("force_rms_error_N", "force_max_error_N"):
        for hand in ("right_hand", "left_hand"):
            v = s[group].get(hand, "missing")
            check(v is None or (is_type(v, float) and v >= 0), "%s.%s = %r" % (group, hand, v))
    tick = s["tick_us"]
    for k in ("p50", "p99", "max"):
        check(is_type(tick.get(k), float) and tick[k] > 0, "tick_us.%s = %r" % (k, tick.get(k)))
    if not errors:
        check(tick["p50"] <= tick["p99"] <= tick["max"], "tick_us not ordered: %r" % tick)
    # Region age: an object of non-negative integers, median <= max, and stale ticks exactly
    # when the maximum is above zero.
    age = s.get("region_age_ticks")
    check(isinstance(age, dict) and all(is_type(age.get(k), int) and age[k] >= 0
                                        for k in ("p50", "max", "stale_ticks")),
          "region_age_ticks %r" % (age,))
    if not errors:
        check(age["p50"] <= age["max"] and (age["max"] > 0) == (age["stale_ticks"] > 0)
              and age["stale_ticks"] <= s["ticks"], "region_age_ticks %r" % (age,))
    # Hardware counters: "ok" with positive counts, or a reason and null counts.
    hw = s.get("tick_counters")
    keys = ("instructions_p50", "instructions_max", "cycles_p50", "cycles_max")
    if not isinstance(hw, dict) or not isinstance(hw.get("status"), str):
        check(False, "tick_counters %r" % (hw,))
    elif hw["status"] == "ok":
        check(all(is_type(hw.get(k), float) and hw[k] > 0 for k in keys)
              and hw["instructions_p50"] <= hw["instructions_max"], "tick_counters %r" % (hw,))
    else:
        check(len(hw["status"]) > 10 and all(hw.get(k, 0) is None for k in keys),
              "tick_counters %r" % (hw,))
    # The loop's period is 5 ms: controller time is ticks x period.
    check(abs(s["sim_time_s"] - a.ticks * PERIOD_S) < 1e-9, "sim_time_s %r" % s["sim_time_s"])
    check(s["wall_time_s"] > 0, "wall_time_s %r" % s["wall_time_s"])
    if s["wall_time_s"] > 0:
        ratio = s["sim_time_s"] / s["wall_time_s"]
        check(math.isclose(s["realtime_ratio"], ratio, rel_tol=1e-6),
              "realtime_ratio %r != sim / wall %r" % (s["realtime_ratio"], ratio))
    check(s["base_height_min_m"] > 0, "base_height_min_m %r" % s["base_height_min_m"])
    check(s["foot_slip_max_m"] >= 0, "foot_slip_max_m %r" % s["foot_slip_max_m"])
    # A margin below zero is a CoM outside the region: the two fields must agree.
    check((s["com_outside_region_ticks"] > 0) == (s["min_margin_m"] < 0),
          "min_margin_m %r vs com_outside_region_ticks %r"
          % (s["min_margin_m"], s["com_outside_region_ticks"]))

    log = os.path.join(a.log_dir, a.scenario + ".csv")
    if os.path.isfile(log):
        # One record per tick (or dropped and counted): '#' metadata, a header, then the rows.
        with open(log, "r", encoding="utf-8") as f:
            lines = [line for line in f if line.strip() and not line.startswith("#")]
        rows, dropped = len(lines) - 1, s.get("log_records_dropped", 0)
        check(rows + dropped == s["ticks"],
              "log %s: %d rows + %r dropped != %d ticks" % (log, rows, dropped, s["ticks"]))
    else:
        errors.append("no log at %s" % log)
    if a.plots and has_matplotlib():
        for png in ("force_tracking.png", "com_trajectory.png", "margin_qp_timing.png"):
            p = os.path.join(a.log_dir, png)
            ok = os.path.isfile(p)
            if ok:
                with open(p, "rb") as f:
                    ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
            check(ok, "--plots: %s missing or not a PNG" % p)

    if errors:
        print("\n".join(errors))
        print(text)
        return 1
    print("summary ok: %d ticks, wall %.2f s, realtime x%.2f" %
          (s["ticks"], s["wall_time_s"], s["realtime_ratio"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
