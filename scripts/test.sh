#!/usr/bin/env bash
# Runs every test: the host Release build (unit, property, oracle, CLI, closed-loop and vcan
# tests), the AddressSanitizer + UBSan build (unit and CLI tests) and the aarch64 cross build
# under qemu-user (unit tests).
#
# A stage is a build directory, the tests it runs (ctest -L / -LE regular expressions) and its
# CMake options, in one array below. The labels also pick what the stage compiles: CMake gets
# them as BALANCE_TEST_LABELS / BALANCE_TEST_EXCLUDE_LABELS and the target test-programs builds
# only the selected tests' programs (tests/CMakeLists.txt). The host stage builds everything.
#
# Order, for a 2-core machine: the host build first; then the host tests (the long vcan tests
# in User-Mode Linux start first, by their COST) at normal priority, and beside them, at low
# priority (nice), the other stages one after the other (build, then tests), which fill the
# cycles the host tests leave idle. Their output is in build/stages.log, printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Each step reports its wall time and the CPU time of the processes it waited for (a User-Mode
# Linux guest's processes are not among them: they end with the guest).
timed() {
  local TIMEFORMAT="== $1: %R s wall, %U s user + %S s sys CPU"
  shift
  time "$@"
}

# The sanitizer stage leaves out the two no-allocation variants (label noalloc: they recompile
# the balance and wbc libraries with EIGEN_RUNTIME_NO_MALLOC to run cases the sanitized unit
# tests also run; the host and aarch64 stages run them), and fuzz_can_decode: clang builds it
# with its own sanitizers whatever the build type, and it runs with a fixed seed and run count,
# so it would be the host stage's run again. It is optimised at -O1 (as the sanitizers'
# documentation advises: the stage's build took 760 s of CPU against 1027 s at -O2, its tests
# 279 s against 249 s) and its debug information is -g1 (line tables and function names: what
# the sanitizers' stack traces print).
# Every stage compiles its test programs with precompiled headers (BALANCE_TEST_PCH,
# cmake/test_build_speed.cmake: the same code, less parsing; host Release: 376 -> 319 s of CPU
# for 56 test sources, the two headers 15 s). The two test programs in which GCC 12 then raises
# a false -Wstringop-overflow or -Warray-bounds at -O3 opt out (tests/wbc/model, tests/wbc/hrp4).
# The sanitizer stage's multi-source libraries compile as unity sources (BALANCE_UNITY_BUILD,
# same file: a few large translation units instead of one per source).
# Every stage links with gold (binutils; -fuse-ld=gold): the same programs, linked in less time
# than by ld.bfd (CPU: the host's 75 programs 12.5 -> 5.0 s, the sanitizer stage's 51 test
# programs 19.9 -> 12.6 s, the aarch64 stage's 25 3.6 -> 1.0 s).
link=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=gold -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=gold
      -DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=gold)
#     dir            ctest -L   ctest -LE    CMake options
host=(build          ""         ""           -DCMAKE_BUILD_TYPE=Release -DBALANCE_TEST_PCH=ON
      "${link[@]}")
asan=(build-asan     "unit|cli" "slow|fuzz|noalloc" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBALANCE_TEST_PCH=ON
      -DBALANCE_UNITY_BUILD=ON
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
      -DBALANCE_SANITIZE=address,undefined -DBALANCE_BUILD_BENCH=OFF "${link[@]}")
# aarch64 with GCC's default there, FMA contraction (-ffp-contract=fast: what a robot's own
# build gets; the QP's Givens rotations are guarded for it).
aarch64=(build-aarch64 unit     slow         -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake -DBALANCE_FP_CONTRACT=fast
         -DBALANCE_BUILD_TOOLS=OFF
         -DWBC_BUILD_LOADERS=OFF -DBALANCE_ORACLE_TESTS=OFF -DBALANCE_BUILD_BENCH=OFF
         -DBALANCE_TEST_PCH=ON "${link[@]}")

# build DIR LABELS EXCLUDE CMAKE_OPTIONS...: configure, then build the selected tests' programs
# (every target when no label is given).
build() {
  local dir=$1 labels=$2 exclude=$3
  shift 3
  cmake -S . -B "$dir" -G Ninja "-DBALANCE_TEST_LABELS=$labels" \
    "-DBALANCE_TEST_EXCLUDE_LABELS=$exclude" "$@" >/dev/null
  if [ -z "$labels$exclude" ]; then
    cmake --build "$dir" -j "$jobs"
    return
  fi
  cmake --build "$dir" -j "$jobs" --target test-programs
  # An unbuilt gtest program shows in ctest -N as <target>_NOT_BUILT, without labels, so no
  # selection would run it: it must be one that the selection leaves out.
  local t
  for t in $(ctest --test-dir "$dir" -N 2>/dev/null | sed -n 's/.*Test *#[0-9]*: \(.*\)_NOT_BUILT$/\1/p'); do
    if ! grep -qx "$t" "$dir/test-programs-skipped.txt"; then
      echo "test.sh: $t is not built in $dir: register it (balance_test_programs)" >&2
      return 1
    fi
  done
}

# run_tests DIR LABELS EXCLUDE
run_tests() {
  local sel=()
  [ -z "$2" ] || sel+=(-L "$2")
  [ -z "$3" ] || sel+=(-LE "$3")
  ctest --test-dir "$1" --output-on-failure -j "$jobs" "${sel[@]}"
}

echo "== host Release build"
timed "host build" build "${host[@]}"

(
  renice -n 15 -p "$BASHPID" >/dev/null
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (unit and CLI tests)"
  timed "asan build" build "${asan[@]}"
  echo "== aarch64 cross build"
  timed "aarch64 build" build "${aarch64[@]}"
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer tests"
  export ASAN_OPTIONS=detect_leaks=1
  timed "asan tests" run_tests "${asan[@]:0:3}"
  unset ASAN_OPTIONS
  echo "== aarch64 unit tests under qemu-user"
  timed "aarch64 tests" run_tests "${aarch64[@]:0:3}"
  echo "== ThreadSanitizer: the region worker, its triple buffers, the log writer thread"
  timed "tsan" bash scripts/test-hardening.sh tsan
) > build/stages.log 2>&1 &
stages=$!

echo "== host tests (the asan and aarch64 stages run beside them at low priority)"
host_rc=0
timed "host tests" run_tests "${host[@]:0:3}" || host_rc=$?
# The installed package: install, outside projects, moved prefix, Python (scripts/test-package.sh).
timed "package" bash scripts/test-package.sh build || host_rc=$?
stages_rc=0
wait "$stages" || stages_rc=$?
echo "== the asan and aarch64 stages (build/stages.log)"
grep -v '^\[[0-9]*/[0-9]*\] ' build/stages.log || true
[ "$host_rc" = 0 ] || echo "test.sh: host tests failed" >&2
[ "$stages_rc" = 0 ] || echo "test.sh: the asan / aarch64 stages failed" >&2
[ "$host_rc" = 0 ] && [ "$stages_rc" = 0 ]
