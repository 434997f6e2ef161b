#pragma once
// Internal to the CAN master: CanRobotHal::wait_until, shared by the configuration
// (can_robot_hal_configure.cpp) and the cycle (can_robot_hal.cpp).
#include <time.h>

#include <array>
#include <cstddef>

#include "hal/can/can_robot_hal.hpp"

namespace hal::can {

inline std::size_t idx(int i) { return static_cast<std::size_t>(i); }

template <typename Done>
bool CanRobotHal::wait_until(int64_t timeout_ns, int bus_only, Done done, int64_t settle_ns) {
  if (done()) return true;
  ++own_syscalls_;
  const int64_t end = monotonic_ns() + timeout_ns;
  int64_t left = timeout_ns;
  for (;;) {
    std::array<bool, kBusCount> ready{};
    CanStatus st;
    ++own_syscalls_;
    if (bus_only >= 0) {
      st = buses_[idx(bus_only)].wait_readable(left);
      ready[idx(bus_only)] = st == CanStatus::kOk;
    } else {
      st = wait_any_readable(bus_ptrs_.data(), kBusCount, left, ready.data());
    }
    if (st == CanStatus::kOk) drain(ready.data());
    if (done()) return true;
    if (st != CanStatus::kOk && st != CanStatus::kTimeout) return false;
    if (st == CanStatus::kOk && settle_ns > 0) {
      timespec ts{0, static_cast<long>(settle_ns)};
      ++own_syscalls_;
      (void)clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
    }
    ++own_syscalls_;
    left = end - monotonic_ns();
    if (left <= 0) return false;
  }
}

}  // namespace hal::can
