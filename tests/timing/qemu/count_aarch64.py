#!/usr/bin/env python3
"""Counts the A64 instructions of a cross-built timing program's samples under qemu-user.

usage: count_aarch64.py <plugin.so> <program> <args>...
The program is built with -DTIMING_QEMU_MARKERS (README.md); the plugin is insn_count_plugin.c.
Prints one line per label: median and max of its samples (one sample: the count itself).
"""
import statistics
import subprocess
import sys


def main():
    plugin, program, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    cmd = ["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu", "-plugin", plugin, program] + args
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.stderr.write(proc.stderr)
        raise SystemExit(f"{' '.join(cmd)} exited with {proc.returncode}")
    samples, count = {}, None
    for line in proc.stderr.splitlines():
        if line.startswith("qemu-count "):
            count = int(line.split()[1])
        elif line.startswith("qemu-label ") and count is not None:
            samples.setdefault(line.split()[1], []).append(count)
            count = None
    for label, s in samples.items():
        if len(s) == 1:
            print(f"{label} {s[0]}")
        else:
            print(f"{label} median {int(statistics.median(s))} max {max(s)} samples {len(s)}")


if __name__ == "__main__":
    main()
