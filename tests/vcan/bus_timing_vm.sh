#!/bin/sh
# Inside the vcan VM (or on a host with vcan): candump records the four buses while the
# real-time bus run (test_can_bus_timing) goes; the capture is written to tmpfs during the run
# (a 9p write per buffer would disturb the timing) and copied to OUT at the end.
# usage: bus_timing_vm.sh OUT CANDUMP TIMING_EXE [ARGS...]
out=$1 candump=$2
shift 2
ifaces=${VCAN_IFACES:-"vcan0 vcan1 vcan2 vcan3"}
tmp=${TMPDIR:-/tmp}/bus_timing.$$
mkdir -p "$tmp" "$out" || exit 2
# -L: "(seconds.micros) interface id#data" (id##F+data for CAN FD), kernel receive stamps.
# shellcheck disable=SC2086
# -r: a 4 MB receive buffer and -d: report drops in the log (DROPCOUNT lines; the checker
# fails on them): a capture that lost frames cannot prove completeness.
"$candump" -L -d -r 4194304 $ifaces > "$tmp/candump.log" &
cpid=$!
sleep 0.3
"$@" --json "$out/run.json"
rc=$?
sleep 0.2
kill "$cpid" 2>/dev/null
wait "$cpid" 2>/dev/null
cp "$tmp/candump.log" "$out/candump.log" || rc=2
rm -rf "$tmp"
echo "bus_timing_vm: timing program exit $rc, $(wc -l < "$out/candump.log") frames captured"
exit $rc
