#!/usr/bin/env python3
"""Checks one fault-injection run over the CAN bus (tests/vcan/run_can_faults.sh).

Expected: the controller's summary reports the HAL fault with the given reason, bus and node
(and EMCY code), detected within 2 cycles of the injection, the drives stopped and held for the
whole 0.5 s; the emulator (the simulator's ground truth) shows the robot still standing.
--reason none: the injection must be tolerated (the run completes, no fault).
usage: check_can_fault.py SUMMARY EMULATOR --reason R --bus B --node N --inject-cycle C
       [--detail 0xCODE]
"""
import argparse
import json

ap = argparse.ArgumentParser()
ap.add_argument("summary")
ap.add_argument("emulator")
ap.add_argument("--reason", required=True)
ap.add_argument("--bus", type=int, required=True)
ap.add_argument("--node", type=int, required=True)
ap.add_argument("--detail", type=lambda s: int(s, 16))
ap.add_argument("--inject-cycle", type=int, required=True)
a = ap.parse_args()
s = json.load(open(a.summary))
e = json.load(open(a.emulator))
problems = []
if a.reason == "none":
    if s["outcome"] != "completed" or s["fault"] is not None:
        problems.append(f"expected no fault, got {s['outcome']} / {s['fault']}")
else:
    f = s["fault"]
    if s["outcome"] != "hal_fault" or f is None:
        problems.append(f"expected a HAL fault, got outcome {s['outcome']}")
    else:
        if f["reason"] != a.reason:
            problems.append(f"reason {f['reason']!r}, expected {a.reason!r}")
        if f["bus"] != a.bus or f["node"] != a.node:
            problems.append(f"bus {f['bus']} node {f['node']}, expected {a.bus} / {a.node}")
        if a.detail is not None and f["detail"] != a.detail:
            problems.append(f"detail 0x{f['detail']:x}, expected 0x{a.detail:x}")
        if f["hold_ticks"] != 100:
            problems.append(f"drives held {f['hold_ticks']} ticks after the fault, expected 100")
        # The controller's clock counts the emulator's cycles from the first SYNC (5 ms each).
        detected_cycle = round(f["time_s"] / 0.005)
        if not (a.inject_cycle - 1 <= detected_cycle <= a.inject_cycle + 2):
            problems.append(f"detected at cycle {detected_cycle}, injected at {a.inject_cycle}")
if e["base_min_height_m"] < 0.6 or e["foot_slip_max_m"] > 0.005 or e["physics_fault"]:
    problems.append(f"robot: base min {e['base_min_height_m']} m, slip {e['foot_slip_max_m']} m")
print(("FAIL " + "; ".join(problems)) if problems else "ok: " + (
    "tolerated" if a.reason == "none" else f"{a.reason} on bus {a.bus} node {a.node}"))
raise SystemExit(1 if problems else 0)
