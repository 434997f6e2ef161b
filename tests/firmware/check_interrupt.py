#!/usr/bin/env python3
"""Ends a real hrp4-controller run with a signal and checks that it ended cleanly.

Usage: check_interrupt.py EXE WORK_DIR SIGINT|SIGTERM

Starts the program on the full push-box scenario (25.5 s of controller time, far longer than
the test), waits until its log exists (the loop is configuring: the signal handlers are in
place), lets it run about 1 s more, sends the signal, and checks: exit code 128 + signal
number (130, 143), the printed summary says "interrupted", the JSON summary (parsed by
Python's json module) has outcome "interrupted" and fewer ticks than the whole scenario, and
the log was flushed: every tick of the summary is a complete line of the CSV.
"""

import json
import os
import signal
import subprocess
import sys
import time

FULL_SCENARIO_TICKS = 5101  # push-box: 25.5 s at 5 ms

exe, work, signame = sys.argv[1], sys.argv[2], sys.argv[3]
sig = getattr(signal, signame)
os.makedirs(work, exist_ok=True)
summary = os.path.join(work, "s.json")
log = os.path.join(work, "push-box.csv")
for path in (summary, log):
    if os.path.exists(path):
        os.remove(path)

proc = subprocess.Popen([exe, "--scenario", "push-box", "--log", work, "--summary", summary],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.monotonic() + 300
while not os.path.exists(log) and proc.poll() is None and time.monotonic() < deadline:
    time.sleep(0.05)
time.sleep(1.0)
errors = []
if proc.poll() is not None:
    errors.append(f"the program ended before the signal (exit {proc.returncode})")
proc.send_signal(sig)
try:
    out, err = proc.communicate(timeout=300)
except subprocess.TimeoutExpired:
    proc.kill()
    out, err = proc.communicate()
    errors.append("no exit within 300 s of the signal")

expected_rc = 128 + int(sig)
if proc.returncode != expected_rc:
    errors.append(f"exit code {proc.returncode}, expected {expected_rc}")
if "outcome       interrupted" not in out:
    errors.append("the printed summary does not say 'interrupted'")
try:
    with open(summary) as f:
        s = json.load(f, parse_constant=lambda c: errors.append(f"literal {c}"))
except (OSError, ValueError) as e:
    s = {}
    errors.append(f"summary {summary}: {e}")
if s:
    if s.get("outcome") != "interrupted":
        errors.append(f"outcome {s.get('outcome')!r}, expected 'interrupted'")
    ticks = s.get("ticks", 0)
    if not (0 < ticks < FULL_SCENARIO_TICKS):
        errors.append(f"ticks {ticks}: expected a run cut short")
    if s.get("log_records_dropped") != 0:
        errors.append(f"log_records_dropped {s.get('log_records_dropped')}")
    try:
        with open(log) as f:
            text = f.read()
        rows = [l for l in text.split("\n")[:-1] if l and not l.startswith("#")][1:]  # no header
        if not text.endswith("\n"):
            errors.append("the log's last line is incomplete (not flushed)")
        if len(rows) != ticks:
            errors.append(f"the log has {len(rows)} tick rows, the summary {ticks} ticks")
        elif rows and int(rows[-1].split(",")[0]) != ticks - 1:
            errors.append(f"the log's last tick is {rows[-1].split(',')[0]}, expected {ticks - 1}")
    except OSError as e:
        errors.append(f"log {log}: {e}")

if errors:
    print("\n".join(errors))
    print(f"--- stdout ---\n{out}\n--- stderr ---\n{err}")
    sys.exit(1)
print(f"{signame}: exit {proc.returncode}, {s['ticks']} ticks, log and summary complete")
