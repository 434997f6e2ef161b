#!/usr/bin/env python3
"""Checks an hrp4-controller log written with --log-format plotjuggler.

Usage: check_plotjuggler_log.py LOG TICKS

Read by Python's csv module: no comment line, one header line, TICKS rows of as many fields as
the header, the enum columns as names (phase "stand" at the start, fsm_state "active", qp_status
"optimal", detected_fault "none"), every other field a number.
"""

import csv
import sys

path, ticks = sys.argv[1], int(sys.argv[2])
errors = []
with open(path, newline="") as f:
    rows = list(csv.reader(f))
head, body = rows[0], rows[1:]
if any(r and r[0].startswith("#") for r in rows):
    errors.append("a comment line")
if len(body) != ticks:
    errors.append(f"{len(body)} rows, expected {ticks}")
named = {"phase": {"stand"}, "fsm_state": {"active"}, "qp_status": {"optimal"},
         "controller_status": {"ok"}, "detected_fault": {"none"}}
# Tick 0 reads the sample the activation's last settle tick already consumed (no physics step
# between them): the estimator calls it stale and keeps that estimate. Every later tick is fresh.
named["estimator_status"] = {"ok"}
if body and body[0][head.index("estimator_status")] not in ("ok", "stale readings"):
    errors.append(f"estimator_status at tick 0: {body[0][head.index('estimator_status')]}")
body_after_first = body[1:]
for name, allowed in named.items():
    rows_checked = body_after_first if name == "estimator_status" else body
    values = {r[head.index(name)] for r in rows_checked}
    if not values <= allowed:
        errors.append(f"{name}: {sorted(values)}, expected {sorted(allowed)}")
for r in body:
    if len(r) != len(head):
        errors.append(f"row of {len(r)} fields, header {len(head)}")
        break
    for k, v in enumerate(r):
        if head[k] in named:
            continue
        try:
            float(v)
        except ValueError:
            errors.append(f"{head[k]}: '{v}' is not a number")
            break
if errors:
    print("\n".join(errors[:20]))
    sys.exit(1)
print(f"{len(body)} rows x {len(head)} columns, enums as names")
