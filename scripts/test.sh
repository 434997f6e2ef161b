#!/usr/bin/env bash
# Runs every test: the host Release build (unit, property, oracle, CLI tests), the
# allocation-checking and sanitizer builds, and the aarch64 cross build under qemu-user.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

echo "== host Release build"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"
bash scripts/test-package.sh build  # install, outside project, moved prefix, Python

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (unit and CLI tests)"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBALANCE_SANITIZE=address,undefined -DBALANCE_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir build-asan --output-on-failure -j "$jobs" -L 'unit|cli' -LE slow

echo "== aarch64 cross build under qemu-user"
cmake -S . -B build-aarch64 -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake \
  -DBALANCE_BUILD_TOOLS=OFF -DWBC_BUILD_LOADERS=OFF -DBALANCE_ORACLE_TESTS=OFF \
  -DBALANCE_BUILD_BENCH=OFF >/dev/null
cmake --build build-aarch64 -j "$jobs"
ctest --test-dir build-aarch64 --output-on-failure -j "$jobs" -L unit -LE slow
