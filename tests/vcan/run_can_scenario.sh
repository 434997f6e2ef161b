#!/usr/bin/env bash
# One scenario twice: in-process (the ODE simulation behind sim::SimRobotHal) and over the CAN
# bus (hrp4-controller --backend can and hrp4-joint-emulator as two processes on vcan0..vcan3,
# recorded by candump; in User-Mode Linux when the host kernel has no vcan), then
# check_can_scenario.py compares the two summaries and check_candump.py checks the capture.
# usage: run_can_scenario.sh SOURCE_DIR BUILD_DIR OUT_DIR SCENARIO
set -euo pipefail
src=$1 build=$2 out=$3 scenario=$4
rm -rf "$out"
mkdir -p "$out/sim" "$out/can"
echo "== in-process ($scenario)"
"$build/firmware/hrp4-controller" --scenario "$scenario" --log "$out/sim" \
  --summary "$out/sim/summary.json" | tail -n 4
echo "== over the CAN bus ($scenario)"
# The capture covers the boot, the activation and the first ~1000 cycles (80000 frames, ~79 a
# cycle): the cycle structure is the same on every cycle, and without candump for the rest of
# the run the test costs less (in User-Mode Linux every frame candump reads is a wake-up and a
# system call). The summaries compare the whole run. (The guest does not inherit this shell's
# environment: the variable is set by `env` inside it.)
bash "$src/toolchain/vcan-uml.sh" --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 1500 -- \
  env VCAN_CANDUMP_FRAMES=80000 bash "$src/scripts/vcan-scenario.sh" "$build" "$scenario" "$out/can"
echo "== comparison"
python3 "$src/tests/vcan/check_can_scenario.py" "$out/sim/summary.json" "$out/can/summary.json" \
  "$out/can/emulator.json"
echo "== the candump capture (lock-step: every node's PDOs each cycle, bus load vs the budget)"
python3 "$src/tests/vcan/check_candump.py" --lockstep --truncated --min-cycles 950 \
  --json "$out/can/candump_report.json" "$out/can/candump.log"
