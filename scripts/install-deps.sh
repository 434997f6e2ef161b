#!/usr/bin/env bash
# Installs what building and testing need, from Debian 12 packages. Run as root (a minimal
# Debian has no sudo): `bash scripts/install-deps.sh` for everything (CI), or
# `bash scripts/install-deps.sh --product` for only what the product and the main job need
# (then configure with -DBUILD_TESTING=OFF).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive

# The product: libraries, programs (their command line: CLI11; their JSON: nlohmann-json), the
# Python module, the plots of the main job.
product=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev libtinyxml2-dev libode-dev
  python3 python3-dev pybind11-dev python3-numpy python3-matplotlib
)
# Only the tests: GoogleTest, the test oracles (never linked into the product: GLPK, qhull,
# MuJoCo, urdfdom, SciPy), Google Benchmark, the cross build under qemu-user (qemu-user: the
# dynamic build, which loads the A64 instruction-count plugin of tests/timing/qemu), the fuzzer,
# the allocation / timing tools and the CAN bus (vcan in User-Mode Linux, candump).
tests=(
  googletest libgtest-dev libbenchmark-dev
  libglpk-dev libqhull-dev libmujoco-dev liburdfdom-dev python3-scipy
  g++-aarch64-linux-gnu qemu-user-static qemu-user
  clang libclang-rt-14-dev valgrind
  qemu-system-x86 busybox-static xz-utils binutils can-utils iproute2 user-mode-linux
)

case "${1:-}" in
  --product) packages=("${product[@]}") ;;
  "") packages=("${product[@]}" "${tests[@]}") ;;
  *) echo "usage: install-deps.sh [--product]" >&2; exit 2 ;;
esac
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
echo "dependencies installed"
