#pragma once
// Hardware cycles and instructions per benchmark iteration beside Google Benchmark's
// wall-clock time (hal/perf_counters.hpp). Without counters (this VM: `perf stat -e
// instructions true` says <not supported>) each benchmark gets the counter hw_counters = 0 and
// the program says why once on stderr; with them, cycles and instructions per iteration and
// hw_counters = 1.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "hal/perf_counters.hpp"

namespace bench {

inline hal::PerfCounters& hw_counters() {
  static hal::PerfCounters counters;
  static const bool opened = [] {
    if (counters.open() != hal::PerfStatus::kOk)
      std::fprintf(stderr,
                   "no hardware counters: %s (errno %d); cycles/instructions not reported\n",
                   counters.reason(), counters.error_number());
    return true;
  }();
  (void)opened;
  return counters;
}

// Accumulates the counts of the measured parts of a benchmark (begin() / end() around them).
class HwCounterAccumulator {
 public:
  HwCounterAccumulator() : counters_(hw_counters()) {}
  void begin() { ok_ = counters_.read(start_); }
  void end() {
    hal::PerfSample now;
    if (ok_ && counters_.read(now)) {
      const hal::PerfSample d = now - start_;
      total_.cycles += d.cycles;
      total_.instructions += d.instructions;
    }
  }
  // Per iteration of the benchmark loop.
  void report(benchmark::State& state) const {
    state.counters["hw_counters"] = counters_.available() ? 1 : 0;
    if (!counters_.available()) return;
    state.counters["cycles"] =
        benchmark::Counter(static_cast<double>(total_.cycles), benchmark::Counter::kAvgIterations);
    state.counters["instructions"] = benchmark::Counter(static_cast<double>(total_.instructions),
                                                        benchmark::Counter::kAvgIterations);
  }

 private:
  hal::PerfCounters& counters_;
  hal::PerfSample start_, total_;
  bool ok_ = false;
};

}  // namespace bench
