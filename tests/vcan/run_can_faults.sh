#!/usr/bin/env bash
# Faults injected by the emulated drives on the real bus, each in a short force-regulation run
# (hrp4-controller --backend can and hrp4-joint-emulator over vcan0..vcan3): the controller must
# detect it (the HAL fault names the bus, node and reason), stop the drives (quick stop, held
# 0.5 s under supervision) and log why; the emulator's ground truth shows the robot standing.
# The runs need vcan: this script runs itself (--runs-only) through toolchain/vcan-uml.sh (in
# User-Mode Linux when the host kernel has no vcan), then checks every case's summaries on the
# host (check_can_fault.py: a Python start in the one-CPU guest cost 1.3 s a case).
# tests/vcan/can_faults.cmake splits the cases over two tests, so that ctest -j runs two guests.
# usage: run_can_faults.sh [--runs-only] SOURCE_DIR BUILD_DIR OUT_DIR [CASE...]   (default: all)
set -euo pipefail
runs_only=0
[ "${1:-}" = --runs-only ] && { runs_only=1; shift; }
src=$1 build=$2 out=$3
shift 3
fails=0
# Every fault at CAN cycle $at (0.5 s; the controller ticks from cycle ~23, after the settle and
# enable cycles: 0.4 s of control before the fault), the run --duration-s $duration_s: a detected
# fault ends the run 0.5 s after it (the hold), the flood's run completes. (At cycle 300 with
# 2.5 s, a case cost 200 cycles more, ~4 s in User-Mode Linux, and the flood 400.)
at=100
duration_s=1.5
# name | emulator flags | expected: reason bus node [detail]
cases=(
  "drop|--drop 2:3@$at|feedback lost|2|3"
  "duplicate|--duplicate 2:3@$at|duplicated frame|2|3"
  "corrupt|--corrupt 1:5@$at|corrupt frame|1|5"
  "delay|--delay 0:2@$at|feedback lost|0|2"
  "kill|--kill 3:4@$at|feedback lost|3|4"
  "ft_drop|--drop 0:48@$at|feedback lost|0|48"
  "drive_fault|--drive-fault 2:6@$at:2310|drive fault|2|6|0x2310"
  "flood|--flood 3:40@$at+20|none|-1|0"
)
selected=("$@")
chosen=()
for c in "${cases[@]}"; do
  name=${c%%|*}
  if [ ${#selected[@]} -eq 0 ] || printf '%s\n' "${selected[@]}" | grep -qx "$name"; then
    chosen+=("$c")
  fi
done
if [ "${#chosen[@]}" != "${#selected[@]}" ] && [ ${#selected[@]} -gt 0 ]; then
  echo "run_can_faults: unknown case in: ${selected[*]}"
  exit 1
fi
[ "${#chosen[@]}" -gt 0 ] || { echo "run_can_faults: no case"; exit 1; }

if [ "$runs_only" = 0 ]; then
  rm -rf "$out"
  mkdir -p "$out"
  names=()
  for c in "${chosen[@]}"; do names+=("${c%%|*}"); done
  set +e
  bash "$src/toolchain/vcan-uml.sh" --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 1500 -- \
    bash "$src/tests/vcan/run_can_faults.sh" --runs-only "$src" "$build" "$out" "${names[@]}"
  rc=$?
  set -e
  [ "$rc" = 0 ] || { echo "run_can_faults: the runs ended with status $rc"; exit "$rc"; }
  for c in "${chosen[@]}"; do
    IFS='|' read -r name flags reason bus node detail <<<"$c"
    args=(--reason "$reason" --bus "$bus" --node "$node" --inject-cycle "$at")
    [ -n "${detail:-}" ] && args+=(--detail "$detail")
    printf '%s: ' "$name"
    python3 "$src/tests/vcan/check_can_fault.py" "$out/$name/summary.json" \
      "$out/$name/emulator.json" "${args[@]}" || fails=$((fails + 1))
  done
  echo "run_can_faults: $fails of ${#chosen[@]} case(s) failed"
  [ "$fails" = 0 ]
  exit
fi

for c in "${chosen[@]}"; do
  IFS='|' read -r name flags reason bus node detail <<<"$c"
  echo "== $name: emulator $flags, expect: $reason (bus $bus node $node ${detail:-})"
  # No candump: the checks read the controller's and the emulator's summaries only.
  # A run whose configure step failed (boot-up / SDO answers late: its 2 s and 200 ms timeouts
  # are wall-clock, and a loaded host starves the one-CPU guest) has no result: run it once more.
  for attempt in 1 2; do
    set +e
    VCAN_CANDUMP=0 EMULATOR_ARGS="$flags" bash "$src/scripts/vcan-scenario.sh" "$build" \
      force-regulation "$out/$name" --duration-s "$duration_s" > "$out/$name.txt" 2>&1
    set -e
    grep -q '^HAL (can backend) configure: ' "$out/$name.txt" || break
    [ "$attempt" = 2 ] || { echo "(configure failed, no result: once more)"; head -n 1 "$out/$name.txt"; }
  done
  tail -n 14 "$out/$name.txt"
done
