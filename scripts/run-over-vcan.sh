#!/usr/bin/env bash
# Scenario 2 (or the one given) over a real SocketCAN bus: the controller and the emulated
# HRP-4 drives as two processes on vcan0..vcan3, recorded by candump. On a kernel without CAN
# (this project's CI machines) it runs inside User-Mode Linux booted from Debian's own kernel
# (toolchain/vcan-uml.sh). Builds first (Release). Output in out/can/.
# usage: scripts/run-over-vcan.sh [force-regulation|push-box|push-light-box] [controller flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-push-box}
[ $# -gt 0 ] && shift
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target hrp4-controller hrp4-joint-emulator
exec bash toolchain/vcan-uml.sh --ifaces "vcan0 vcan1 vcan2 vcan3" --timeout 3600 -- \
  bash scripts/vcan-scenario.sh build "$scenario" out/can "$@"
