#!/usr/bin/env bash
# Installs what building and testing need, from Debian 12 packages (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# Test-only oracles (never linked into the product): GLPK, qhull, MuJoCo, ODE (the dynamics
# oracle; the simulator will use it for real), urdfdom.
apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config \
  libeigen3-dev googletest libgtest-dev libbenchmark-dev \
  nlohmann-json3-dev libtinyxml2-dev \
  libglpk-dev libqhull-dev libmujoco-dev libode-dev liburdfdom-dev \
  g++-aarch64-linux-gnu qemu-user-static \
  python3 python3-matplotlib clang libclang-rt-14-dev valgrind \
  qemu-system-x86 busybox-static xz-utils binutils can-utils iproute2 user-mode-linux >/dev/null
echo "dependencies installed"
