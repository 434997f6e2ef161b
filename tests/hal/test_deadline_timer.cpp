// hal::DeadlineTimer against the test's own CLOCK_MONOTONIC readings. Only hard properties are
// asserted (never a bound on how long a sleep took, which depends on the machine's load):
// wait_next() never returns before its deadline, deadlines advance by exactly one period, an
// overrun caused on purpose is reported with its lateness and re-anchored (no catch-up burst),
// a signal during the sleep does not end it early, and bad use gives a status.
#include <gtest/gtest.h>
#include <sys/time.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <set>
#include <string>

#include "hal/deadline_timer.hpp"

namespace hal {
namespace {

constexpr int64_t kPeriodNs = 2'000'000;  // 2 ms: the tests stay short

// The oracle clock, read here rather than through the timer.
int64_t mono_ns() {
  timespec ts{};
  EXPECT_EQ(clock_gettime(CLOCK_MONOTONIC, &ts), 0);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_at_least_ns(int64_t ns) {
  const int64_t until = mono_ns() + ns;
  while (mono_ns() < until) {
    timespec ts{0, 200'000};
    nanosleep(&ts, nullptr);
  }
}

TEST(DeadlineTimer, NotStartedAndBadPeriod) {
  DeadlineTimer t;
  EXPECT_FALSE(t.started());
  EXPECT_EQ(t.wait_next(), TimerStatus::kNotStarted);
  EXPECT_EQ(t.stats().ticks, 0u);

  EXPECT_EQ(t.start(0), TimerStatus::kBadPeriod);
  EXPECT_FALSE(t.started());
  EXPECT_EQ(t.start(-kPeriodNs), TimerStatus::kBadPeriod);
  EXPECT_EQ(t.start_at(0, mono_ns()), TimerStatus::kBadPeriod);
  EXPECT_EQ(t.wait_next(), TimerStatus::kNotStarted);

  // A rejected restart stops a running timer rather than keeping the old period.
  ASSERT_EQ(t.start(kPeriodNs), TimerStatus::kOnTime);
  EXPECT_TRUE(t.started());
  EXPECT_EQ(t.start(-1), TimerStatus::kBadPeriod);
  EXPECT_FALSE(t.started());
  EXPECT_EQ(t.wait_next(), TimerStatus::kNotStarted);

  ASSERT_EQ(t.start(kPeriodNs), TimerStatus::kOnTime);
  t.stop();
  EXPECT_EQ(t.wait_next(), TimerStatus::kNotStarted);
}

TEST(DeadlineTimer, StartAnchorsNow) {
  DeadlineTimer t;
  const int64_t before = mono_ns();
  ASSERT_EQ(t.start(kPeriodNs), TimerStatus::kOnTime);
  const int64_t after = mono_ns();
  EXPECT_GE(t.deadline_ns(), before);
  EXPECT_LE(t.deadline_ns(), after);
  EXPECT_EQ(t.period_ns(), kPeriodNs);
  EXPECT_EQ(t.next_deadline_ns(), t.deadline_ns() + kPeriodNs);
}

TEST(DeadlineTimer, NeverEarlyAndExactAdvance) {
  DeadlineTimer t;
  ASSERT_EQ(t.start(kPeriodNs), TimerStatus::kOnTime);
  const int kTicks = 100;
  int on_time = 0, overruns = 0;
  bool phase_kept = true;  // no overrun yet: every deadline is anchor + k periods
  const int64_t anchor = t.deadline_ns();
  for (int k = 1; k <= kTicks; ++k) {
    const int64_t previous = t.deadline_ns();
    const int64_t called = mono_ns();
    const TimerStatus st = t.wait_next();
    const int64_t returned = mono_ns();
    ASSERT_TRUE(st == TimerStatus::kOnTime || st == TimerStatus::kOverrun) << to_string(st);
    if (st == TimerStatus::kOnTime) {
      ++on_time;
      EXPECT_EQ(t.deadline_ns(), previous + kPeriodNs) << "tick " << k;
      if (phase_kept) {
        EXPECT_EQ(t.deadline_ns(), anchor + k * kPeriodNs) << "tick " << k;
      }
      // Hard property: it never returns before the deadline.
      EXPECT_GE(returned, t.deadline_ns()) << "tick " << k;
      EXPECT_GE(t.last_wake_ns(), t.deadline_ns());
      EXPECT_EQ(t.last_lateness_ns(), 0);
      EXPECT_EQ(t.last_skipped_periods(), 0u);
    } else {
      // The machine is shared: a preempted tick is legitimate, and must be reported
      // consistently (it really was late).
      ++overruns;
      phase_kept = false;
      EXPECT_GT(returned, previous + kPeriodNs);
      EXPECT_EQ(t.last_lateness_ns(), t.last_wake_ns() - (previous + kPeriodNs));
      EXPECT_GE(t.last_wake_ns(), called);
    }
    EXPECT_EQ(t.next_deadline_ns(), t.deadline_ns() + kPeriodNs);
  }
  EXPECT_EQ(t.stats().ticks, static_cast<uint64_t>(kTicks));
  EXPECT_EQ(t.stats().overruns, static_cast<uint64_t>(overruns));
  EXPECT_GE(t.stats().max_wake_latency_ns, 0);
  // Measured, not asserted.
  std::printf("[ measured ] %d on time, %d overruns, max wake latency %.1f us\n", on_time, overruns,
              1e-3 * static_cast<double>(t.stats().max_wake_latency_ns));
}

TEST(DeadlineTimer, DeliberateOverrunIsReportedAndReanchored) {
  DeadlineTimer t;
  ASSERT_EQ(t.start(kPeriodNs), TimerStatus::kOnTime);
  const int64_t anchor = t.deadline_ns();
  const int64_t missed = anchor + kPeriodNs;
  sleep_at_least_ns(3 * kPeriodNs);  // the "tick" took three periods
  const int64_t called = mono_ns();
  ASSERT_EQ(t.wait_next(), TimerStatus::kOverrun);
  const int64_t returned = mono_ns();

  // Lateness is measured from the missed deadline: at least two whole periods.
  const int64_t late = t.last_lateness_ns();
  EXPECT_GE(late, 2 * kPeriodNs);
  EXPECT_EQ(late, t.last_wake_ns() - missed);
  EXPECT_GE(t.last_skipped_periods(), 2u);
  EXPECT_EQ(t.last_skipped_periods(), static_cast<uint64_t>(late / kPeriodNs));
  EXPECT_GE(t.last_wake_ns(), called);
  EXPECT_LE(t.last_wake_ns(), returned);

  // Re-anchored at the detection time: the next deadline is a full period in its future, not
  // on the old grid (which would be at most one period away, or already past).
  EXPECT_EQ(t.deadline_ns(), t.last_wake_ns());
  EXPECT_EQ(t.next_deadline_ns(), t.last_wake_ns() + kPeriodNs);
  EXPECT_GT(t.next_deadline_ns(), called);
  EXPECT_GT(t.next_deadline_ns(), anchor + 3 * kPeriodNs);

  EXPECT_EQ(t.stats().ticks, 1u);
  EXPECT_EQ(t.stats().overruns, 1u);
  EXPECT_EQ(t.stats().skipped_periods, t.last_skipped_periods());
  EXPECT_EQ(t.stats().max_lateness_ns, late);

  // No catch-up burst: the following tick starts no earlier than one full period after the
  // overrun, whatever it returns.
  const int64_t reanchored = t.next_deadline_ns();
  const TimerStatus second = t.wait_next();
  const int64_t returned2 = mono_ns();
  EXPECT_GE(returned2, reanchored);
  if (second == TimerStatus::kOnTime) {
    EXPECT_EQ(t.deadline_ns(), reanchored);
    EXPECT_EQ(t.stats().overruns, 1u);
  }
  EXPECT_EQ(t.stats().ticks, 2u);
}

TEST(DeadlineTimer, StartAtAnchorInThePastOrFuture) {
  DeadlineTimer t;
  // Ten periods ago: the first deadline (anchor + 1 period) is 9 periods late.
  const int64_t now = mono_ns();
  ASSERT_EQ(t.start_at(kPeriodNs, now - 10 * kPeriodNs), TimerStatus::kOnTime);
  ASSERT_EQ(t.wait_next(), TimerStatus::kOverrun);
  EXPECT_GE(t.last_skipped_periods(), 9u);
  EXPECT_GE(t.last_lateness_ns(), 9 * kPeriodNs);

  // Three periods ahead: the deadline is exactly anchor + 1 period, and the call sleeps to it.
  const int64_t anchor = mono_ns() + 3 * kPeriodNs;
  ASSERT_EQ(t.start_at(kPeriodNs, anchor), TimerStatus::kOnTime);
  EXPECT_EQ(t.stats().ticks, 0u);  // start resets the statistics
  EXPECT_EQ(t.stats().overruns, 0u);
  ASSERT_EQ(t.wait_next(), TimerStatus::kOnTime);
  EXPECT_EQ(t.deadline_ns(), anchor + kPeriodNs);
  EXPECT_GE(mono_ns(), anchor + kPeriodNs);
}

volatile sig_atomic_t g_alarms = 0;
void on_alarm(int) { g_alarms = g_alarms + 1; }

TEST(DeadlineTimer, SignalDuringSleepDoesNotEndItEarly) {
  // A handler without SA_RESTART: clock_nanosleep returns EINTR, which must be retried.
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_alarm;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  struct sigaction old;
  ASSERT_EQ(sigaction(SIGALRM, &sa, &old), 0);

  constexpr int64_t kLongPeriodNs = 30'000'000;
  DeadlineTimer t;
  g_alarms = 0;
  ASSERT_EQ(t.start(kLongPeriodNs), TimerStatus::kOnTime);
  const int64_t anchor = t.deadline_ns();
  itimerval it{};
  it.it_value.tv_usec = 5'000;  // 5 ms into the 30 ms sleep
  ASSERT_EQ(setitimer(ITIMER_REAL, &it, nullptr), 0);
  const TimerStatus st = t.wait_next();
  const int64_t returned = mono_ns();
  // Only if this thread was preempted past the whole period did the alarm come after the sleep.
  for (int i = 0; i < 1000 && g_alarms == 0; ++i) sleep_at_least_ns(1'000'000);
  itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &old, nullptr);

  EXPECT_EQ(g_alarms, 1);
  ASSERT_TRUE(st == TimerStatus::kOnTime || st == TimerStatus::kOverrun) << to_string(st);
  EXPECT_GE(returned, t.deadline_ns());
  if (st == TimerStatus::kOnTime) {
    EXPECT_EQ(t.deadline_ns(), anchor + kLongPeriodNs);
  }
}

TEST(DeadlineTimer, StatusNames) {
  std::set<std::string> names;
  for (TimerStatus s : {TimerStatus::kOnTime, TimerStatus::kOverrun, TimerStatus::kNotStarted,
                        TimerStatus::kClockError, TimerStatus::kBadPeriod})
    names.insert(to_string(s));
  EXPECT_EQ(names.size(), 5u);
  EXPECT_EQ(names.count("unknown"), 0u);
}

}  // namespace
}  // namespace hal
