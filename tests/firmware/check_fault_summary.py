#!/usr/bin/env python3
"""Checks the --summary JSON of a run whose input monitor detected a fault.

Usage: check_fault_summary.py SUMMARY FAULT

The run must have ended after its safe behaviour (outcome "safe_stop", the program exits 1:
tests/firmware/CMakeLists.txt checks that), with the detection named (detected_fault.fault ==
FAULT), the safe behaviour's ticks counted, no HAL fault, and no fall.
"""

import json
import sys

path, fault = sys.argv[1], sys.argv[2]
with open(path) as f:
    s = json.load(f)
errors = []
if s["outcome"] != "safe_stop":
    errors.append(f"outcome {s['outcome']!r}, expected 'safe_stop'")
d = s.get("detected_fault")
if not isinstance(d, dict):
    errors.append(f"detected_fault is {d!r}")
else:
    if d["fault"] != fault:
        errors.append(f"detected_fault.fault {d['fault']!r}, expected {fault!r}")
    if not d["safe_mode_ticks"] > 0:
        errors.append(f"safe_mode_ticks {d['safe_mode_ticks']}")
    if not 0 < d["time_s"] < s["sim_time_s"]:
        errors.append(f"detected at {d['time_s']} s, the run ended at {s['sim_time_s']} s")
if s["fault"] is not None:
    errors.append(f"a HAL fault {s['fault']!r}: expected none")
if s["fell"]:
    errors.append("the robot fell")
if errors:
    print("\n".join(errors))
    sys.exit(1)
print(f"safe stop after {d['fault']} at {d['time_s']:.3f} s, {d['safe_mode_ticks']} safe ticks")
