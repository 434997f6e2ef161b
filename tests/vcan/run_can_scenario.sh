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
bash "$src/toolchain/vcan-uml.sh" --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 1500 -- \
  bash "$src/scripts/vcan-scenario.sh" "$build" "$scenario" "$out/can"
echo "== comparison"
python3 "$src/tests/vcan/check_can_scenario.py" "$out/sim/summary.json" "$out/can/summary.json" \
  "$out/can/emulator.json"
echo "== the candump capture (lock-step: every node's PDOs each cycle, bus load vs the budget)"
python3 "$src/tests/vcan/check_candump.py" --lockstep --min-cycles 5000 \
  --json "$out/can/candump_report.json" "$out/can/candump.log"
