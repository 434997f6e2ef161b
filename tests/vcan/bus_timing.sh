#!/usr/bin/env bash
# ctest vcan_bus_timing: the real-time bus run with candump in the qemu VM (toolchain/vcan-vm.sh),
# then the capture check on the host (tests/vcan/check_candump.py, SYNC period asserted: mean
# 5 ms within 1 %; jitter and latencies reported).
# usage: bus_timing.sh OUT_DIR TIMING_EXE EMULATOR_EXE URDF CANDUMP [vcan-vm.sh options...]
# env: BUS_TIMING_CYCLES (default 2000), BUS_TIMING_PERIOD_MS (default 5: the issue's period;
#      another value measures what a slow host holds), VCAN_VM_SCRIPT (another runner).
set -euo pipefail
out=$1 timing=$(readlink -f "$2") emulator=$(readlink -f "$3") urdf=$(readlink -f "$4")
candump=$(readlink -f "$5")
shift 5
mkdir -p "$out"
out=$(readlink -f "$out")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$out"
rm -f "$out/candump.log" "$out/run.json" "$out/report.json"
set +e
bash "${VCAN_VM_SCRIPT:-$root/toolchain/vcan-vm.sh}" --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 240 --share "$out" \
  --file "$candump" --file "$timing" --file "$emulator" --file "$urdf" "$@" -- \
  "$here/bus_timing_vm.sh" "$out" "$candump" "$timing" --cycles "${BUS_TIMING_CYCLES:-2000}" \
  --period-ms "${BUS_TIMING_PERIOD_MS:-5}" \
  --emulator "$emulator" --urdf "$urdf"
rc=$?
set -e
[ -s "$out/candump.log" ] || { echo "bus_timing: no capture (run exit $rc)" >&2; exit 1; }
set +e
python3 "$here/check_candump.py" "$out/candump.log" --expect-period-ms "${BUS_TIMING_PERIOD_MS:-5}" \
  --min-cycles "${BUS_TIMING_CYCLES:-2000}" --json "$out/report.json"
crc=$?
set -e
echo "bus_timing: run exit $rc, check exit $crc (report $out/report.json)"
[ $rc = 0 ] && [ $crc = 0 ]
