// hal::PerfCounters: with hardware counters, a loop of N volatile increments costs at least N
// instructions and some cycles; without them (this VM), open() says why and read() refuses
// instead of reporting zeros.
#include <gtest/gtest.h>

#include <cstring>

#include "hal/perf_counters.hpp"

namespace {

TEST(PerfCounters, CountsALoopOrSaysWhyNot) {
  hal::PerfCounters c;
  EXPECT_EQ(c.status(), hal::PerfStatus::kNotOpen);
  hal::PerfSample s{123, 456};
  EXPECT_FALSE(c.read(s));
  const hal::PerfStatus st = c.open();
  EXPECT_EQ(st, c.status());
  EXPECT_GT(std::strlen(c.reason()), 10u);
  if (st != hal::PerfStatus::kOk) {
    EXPECT_NE(c.error_number(), 0);
    EXPECT_FALSE(c.available());
    EXPECT_FALSE(c.read(s));
    EXPECT_EQ(s.cycles, 123u);  // untouched
    EXPECT_EQ(s.instructions, 456u);
    std::printf("no hardware counters here: %s\n", c.reason());
    return;
  }
  hal::PerfSample a, b;
  ASSERT_TRUE(c.read(a));
  constexpr int kIterations = 1000000;
  volatile int sink = 0;
  for (int i = 0; i < kIterations; ++i) sink = sink + 1;
  ASSERT_TRUE(c.read(b));
  const hal::PerfSample d = b - a;
  EXPECT_GE(d.instructions, static_cast<uint64_t>(kIterations));
  EXPECT_GT(d.cycles, 0u);
}

}  // namespace
