#pragma once
// Compute-time measurement of the tick's parts (steady clock, microseconds): log and summary
// only, never an input of the control.
#include <chrono>

namespace firmware {

using SteadyClock = std::chrono::steady_clock;

[[nodiscard]] inline double us_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double, std::micro>(SteadyClock::now() - t0).count();
}

}  // namespace firmware
