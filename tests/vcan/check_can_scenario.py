#!/usr/bin/env python3
"""Compares a scenario run over the CAN bus with the same scenario in-process.

The bus adds only what a real bus adds: wire quantization (positions exact at 2^18 counts/rev,
velocities 1 count/s, torques 1 per mille, forces 1 mN, IMU 2^-30 / 1 urad/s / 10 um/s^2) and
the drives' CiA 402 handling; the physics, the controller and the lock-step timing are the same.
So the outcomes must agree within bounds set by that quantization's effect on a closed loop
(measured: box 154.6 vs 154.8 mm, right-hand RMS 4.94 vs 4.91 N, left 0.78 vs 0.29 N, margin
equal to 0.1 mm). The ground truth of the bus run comes from the emulator's own summary.
usage: check_can_scenario.py SIM_SUMMARY CAN_SUMMARY EMULATOR_SUMMARY
"""
import json
import sys

sim, can, emu = (json.load(open(p)) for p in sys.argv[1:4])
failures = []


def check(name, ok, detail):
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
    if not ok:
        failures.append(name)


def near(name, a, b, tol, unit):
    ok = a is not None and b is not None and abs(a - b) <= tol
    check(name, ok, f"in-process {a} vs bus {b} (tolerance {tol} {unit})")


check("backend", can["backend"] == "can" and sim["backend"] == "sim",
      f"{sim['backend']} / {can['backend']}")
check("ground truth", can["ground_truth"] == "none" and sim["ground_truth"] == "simulator",
      "the controller over the bus sees no simulator")
check("outcome", can["outcome"] == sim["outcome"] == "completed",
      f"{sim['outcome']} / {can['outcome']}")
check("ticks", can["ticks"] == sim["ticks"], f"{sim['ticks']} / {can['ticks']}")
check("no fault", can["fault"] is None and can["detected_fault"] is None,
      f"fault {can['fault']}, detected {can['detected_fault']}")
check("not fallen", not can["fell"] and not sim["fell"] and emu["base_min_height_m"] > 0.6,
      f"emulator base min height {emu['base_min_height_m']} m")
check("qp failures", can["qp_failures"] == 0, str(can["qp_failures"]))
check("CoM inside the region", can["com_outside_region_ticks"] == 0,
      f"{can['com_outside_region_ticks']} ticks outside")
check("foot slip", emu["foot_slip_max_m"] < 0.005, f"{emu['foot_slip_max_m']} m (bound 5 mm)")
check("emulator faults", emu["faults_raised"] == 0 and not emu["physics_fault"],
      f"{emu['faults_raised']} raised")
near("box displacement", sim["box_displacement_m"], emu["box_displacement_m"], 0.003, "m")
near("base min height", sim["base_height_min_m"], emu["base_min_height_m"], 0.01, "m")
near("min margin", sim["min_margin_m"], can["min_margin_m"], 0.005, "m")
for hand, tol in (("right_hand", 0.5), ("left_hand", 1.0)):
    near(f"force RMS {hand}", sim["force_rms_error_N"][hand], can["force_rms_error_N"][hand],
         tol, "N")
    check(f"regulated ticks {hand}",
          sim["force_regulated_ticks"][hand] == can["force_regulated_ticks"][hand],
          f"{sim['force_regulated_ticks'][hand]} / {can['force_regulated_ticks'][hand]}")
print(f"realtime ratio: in-process {sim['realtime_ratio']:.2f}, over the bus "
      f"{can['realtime_ratio']:.2f} (emulator cycle mean {emu['cycle_cost_us']['mean']:.0f} us)")
if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("the bus run reaches the in-process outcome")
