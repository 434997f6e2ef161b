#!/usr/bin/env bash
# Runs one scenario over the CAN bus on vcan0..vcan3 that already exist (run it through
# scripts/run-over-vcan.sh, which provides them, in User-Mode Linux if need be): candump records
# the four buses, hrp4-joint-emulator plays the robot's nodes with the ODE physics behind them,
# hrp4-controller --backend can drives them. Writes into OUT: summary.json (the controller's),
# emulator.json (the simulator's ground truth), candump.log, the controller's log.
# usage: [EMULATOR_ARGS="--drop 2:3@300 ..."] [VCAN_CANDUMP=0] vcan-scenario.sh BUILD_DIR SCENARIO OUT
#        [controller flags...]
# VCAN_CANDUMP=0: no candump.log (for runs whose capture nobody reads: in User-Mode Linux candump's
# one system call per frame is ~40 % of a fault run's CPU time).
# VCAN_CANDUMP_FRAMES=N: candump stops after N frames (all buses together): the capture covers the
# boot and the first cycles only, the run goes on without candump's cost (check the capture with
# check_candump.py --truncated).
set -euo pipefail
build=$1 scenario=$2 out=$3
shift 3
# Both programs take the same scenario names (the emulator builds that scenario's scene).
case $scenario in
  force-regulation|1|push-box|2|push-light-box|3) ;;
  *) echo "vcan-scenario: unknown scenario $scenario" >&2; exit 2 ;;
esac
mkdir -p "$out"
ifaces="vcan0 vcan1 vcan2 vcan3"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

if [ "${VCAN_CANDUMP:-1}" != 0 ] && command -v candump >/dev/null; then
  # The kernel caps a socket's receive buffer at net.core.rmem_max (208 KiB by default, ~200 FD
  # frames): raise it when we may (root in the test VM), so candump's -r takes effect.
  if [ -w /proc/sys/net/core/rmem_max ]; then
    [ "$(cat /proc/sys/net/core/rmem_max)" -ge 8388608 ] || echo 8388608 > /proc/sys/net/core/rmem_max
  fi
  # shellcheck disable=SC2086  # $ifaces: four words
  # -L: log format, "(seconds.micros) interface id#data" (id##flags+data for CAN FD), with the
  # kernel's receive timestamps; every frame of the four buses.
  # -r: a 4 MB receive buffer (candump reads one frame per system call); -d: drops are written
  # into the log (tests/vcan/check_candump.py fails on them: a lossy capture proves nothing).
  # nice -15: candump reads one frame per system call and must drain the sockets as the frames
  # come, also on a single loaded CPU (User-Mode Linux), or the buffers overflow over minutes.
  count=()
  [ "${VCAN_CANDUMP_FRAMES:-0}" -gt 0 ] && count=(-n "$VCAN_CANDUMP_FRAMES")
  nice -n -15 candump -L -d -r 4194304 "${count[@]}" $ifaces > "$out/candump.log" &
  pids+=($!)
fi
# shellcheck disable=SC2086  # EMULATOR_ARGS: words on purpose (fault injection flags)
"$build/firmware/hrp4-joint-emulator" --can-ifaces "$ifaces" --scenario "$scenario" \
  --summary "$out/emulator.json" ${EMULATOR_ARGS:-} &
emu=$!
pids+=($emu)
set +e
"$build/firmware/hrp4-controller" --backend can --can-ifaces "$ifaces" --scenario "$scenario" \
  --log "$out" --summary "$out/summary.json" "$@"
rc=$?
# The controller's finalize closes its buses without stopping the nodes (no NMT stop), so the
# emulator, lock-step behind the controller's SYNC, has nothing more to run: SIGTERM makes it
# write its summary and exit. (A grace loop of `sleep 0.1`s waiting for an exit that never came
# cost 30 s of wall and 13 s of CPU per run in User-Mode Linux, whose fork/exec is slow.)
kill "$emu" 2>/dev/null
wait "$emu"
erc=$?
set -e
echo "vcan-scenario: controller exit $rc, emulator exit $erc"
exit $rc
