#pragma once
// Exact instruction counts of one call under valgrind's callgrind (run_timing.py starts the
// program with --collect-atstart=no --instr-atstart=no, so that the set-up runs at the speed of
// an uninstrumented valgrind). count() turns instrumentation on at its first call (and leaves
// it on: turning it on flushes valgrind's translations), switches collection on around the
// callable only and dumps the counters under its label, which zeroes them; outside valgrind the
// client requests are a few no-op instructions and the callable simply runs.
//
// A test build may inject a slowdown into one function (TIMING_INJECT_SLOWDOWN=<label>, see
// CMakeLists.txt): the callable then runs twice inside the measured region, as a function whose
// work doubled would, and that function's budget test must fail.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstring>

#ifdef TIMING_QEMU_MARKERS
// Cross builds counted under qemu-user (qemu/insn_count_plugin.c): the plugin counts the guest
// instructions from the entry of timing_qemu_begin() to the entry of timing_qemu_end().
extern "C" __attribute__((noinline, used)) inline void timing_qemu_begin() { __asm__ volatile(""); }
extern "C" __attribute__((noinline, used)) inline void timing_qemu_end() { __asm__ volatile(""); }
#endif

namespace timing {

[[nodiscard]] inline bool slowed_down(const char* label) {
#ifdef TIMING_INJECT_SLOWDOWN
  return std::strcmp(label, TIMING_INJECT_SLOWDOWN) == 0;
#else
  (void)label;
  return false;
#endif
}

[[nodiscard]] inline bool under_valgrind() { return RUNNING_ON_VALGRIND != 0; }

// Instrumentation on / off. Each switch flushes valgrind's translations (about 0.1 s of
// re-instrumentation for the controller): a replay of thousands of ticks switches it on only
// for windows of counted ticks, so that the ticks between run at uninstrumented speed.
inline bool& instrumented_flag() {
  static bool on = false;
  return on;
}
[[nodiscard]] inline bool instrumented() { return instrumented_flag(); }
inline void set_instrumented(bool on) {
  if (on == instrumented_flag()) return;
  if (on) {
    CALLGRIND_START_INSTRUMENTATION;
  } else {
    CALLGRIND_STOP_INSTRUMENTATION;
  }
  instrumented_flag() = on;
}

// Counts fn() as one sample of `label` (a label counted several times is a series: the
// runner reports its median and max).
template <class F>
void count(const char* label, F&& fn) {
  const bool twice = slowed_down(label);
  if (!instrumented()) set_instrumented(true);
  CALLGRIND_ZERO_STATS;
  CALLGRIND_TOGGLE_COLLECT;
#ifdef TIMING_QEMU_MARKERS
  timing_qemu_begin();
#endif
  fn();
  if (twice) fn();
#ifdef TIMING_QEMU_MARKERS
  timing_qemu_end();
  std::fprintf(stderr, "qemu-label %s\n", label);  // after the plugin's "qemu-count <n>"
#endif
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(label);
}

// Facts about the sample the runner copies into its report (pivots, iterations, frames): one
// line "timing-info <label> <key> <value>" on stdout.
inline void info(const char* label, const char* key, double value) {
  std::printf("timing-info %s %s %.17g\n", label, key, value);
}

}  // namespace timing
