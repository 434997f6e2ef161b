#!/usr/bin/env bash
# The hardening checks that scripts/test.sh does not run (issue 15), one stage each:
#   fma-x86      host build with FMA contraction (-ffp-contract=fast -mfma, when the CPU has
#                FMA): the unit tests
#   fma-aarch64  the real-time libraries cross-built for aarch64 with -ffp-contract=fast (GCC's
#                aarch64 default; the usual cross build has it off): their unit tests under
#                qemu-aarch64-static
#   fuzz         the reader libFuzzer targets (tests/fuzz), 10^6 executions each (label
#                fuzz-long; fuzz_can_decode does its 10^6 in the default run)
#   tsan         ThreadSanitizer build of the region worker with its triple buffers, the exact
#                method's section thread
#                (test_region_runtime) and the log writer thread (test_log_ring, test_log_writer)
# Usage: scripts/test-hardening.sh [stage ...]   (default: all stages, in this order)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(fma-x86 fma-aarch64 fuzz tsan)
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

stage_fma_x86() {
  if ! grep -qw fma /proc/cpuinfo; then
    echo "skipped: this CPU has no FMA (the build would not run here)"
    return 0
  fi
  cmake -S . -B build-fma -G Ninja -DCMAKE_BUILD_TYPE=Release -DBALANCE_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS=-ffp-contract=fast -mfma" "-DCMAKE_C_FLAGS=-ffp-contract=fast -mfma" \
    "${launcher[@]}" >/dev/null
  cmake --build build-fma -j "$jobs"
  ctest --test-dir build-fma --output-on-failure -j "$jobs" -L unit -LE 'slow|fuzz'
}

stage_fma_aarch64() {
  cmake -S . -B build-aarch64-fma -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake -DBALANCE_FP_CONTRACT=fast \
    -DBALANCE_BUILD_TOOLS=OFF -DWBC_BUILD_LOADERS=OFF -DBALANCE_ORACLE_TESTS=OFF \
    -DBALANCE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build build-aarch64-fma -j "$jobs"
  ctest --test-dir build-aarch64-fma --output-on-failure -j "$jobs" -L unit -LE slow
}

stage_fuzz() {
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DBALANCE_FUZZ_LONG=ON \
    -DBALANCE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build build-fuzz -j "$jobs" --target fuzz_contact_set_build \
    fuzz_urdf_build fuzz_rsdf_build
  # Each run prints stat::number_of_executed_units (its execution count).
  local log=build-fuzz/fuzz-long.log
  if ! ctest --test-dir build-fuzz --output-on-failure -j "$jobs" -L fuzz-long -V >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz-long failed (whole output: $log)"
    return 1
  fi
  grep -E 'stat::number_of_executed_units|Test +#' "$log" || true
}

stage_tsan() {
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBALANCE_SANITIZE=thread -DBALANCE_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
  cmake --build build-tsan -j "$jobs" --target test_region_runtime test_log_ring test_log_writer
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --test-dir build-tsan \
    --output-on-failure -j "$jobs" -R '^(RegionQueries|ContactTransition|RegionWorker|SectionThread|TripleBuffer|LogRing|LogWriter)\.'
}

for stage in "${stages[@]}"; do
  echo "== ${stage}"
  start=$(date +%s)
  "stage_${stage//-/_}"
  echo "== ${stage}: $(($(date +%s) - start)) s"
done
