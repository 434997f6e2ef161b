#pragma once
// Absolute-deadline periodic timer on CLOCK_MONOTONIC, for the hardware loop and for pacing the
// simulation to the wall clock.
//
// start() records the anchor (the deadline of tick 0, "now" unless given); each wait_next()
// advances the deadline by exactly one period and sleeps until it with
// clock_nanosleep(TIMER_ABSTIME) (absolute: sleep jitter does not accumulate into drift).
// If the advanced deadline has already passed when wait_next() is called, the tick overran:
// it returns kOverrun at once, records how late it is and how many whole periods were lost,
// and re-anchors the deadline at the current time, so the next tick gets a full period and
// the loop does not burst through catch-up ticks.
//
// wait_next() never returns before its deadline (it re-sleeps if the clock says otherwise).
// No allocation, no exceptions: real-time safe after start().
#include <cstdint>

namespace hal {

enum class TimerStatus : uint8_t {
  kOnTime,      // slept until the deadline
  kOverrun,     // the deadline had passed: re-anchored, see last_lateness_ns()
  kNotStarted,  // wait_next() before a successful start()
  kClockError,  // clock_gettime / clock_nanosleep failed (other than EINTR)
  kBadPeriod,   // start(): period <= 0
};
[[nodiscard]] const char* to_string(TimerStatus status);

struct TimerStats {
  uint64_t ticks = 0;     // successful wait_next() calls (on time or overrun)
  uint64_t overruns = 0;  // kOverrun returns
  uint64_t skipped_periods = 0;
  int64_t max_lateness_ns = 0;      // the worst overrun: clock - deadline
  int64_t max_wake_latency_ns = 0;  // on-time ticks: wake-up time - deadline (measured)
};

class DeadlineTimer {
 public:
  // Reads CLOCK_MONOTONIC; the anchor is now.
  [[nodiscard]] TimerStatus start(int64_t period_ns);
  // The anchor is given (CLOCK_MONOTONIC ns), e.g. to align with another clock reading.
  [[nodiscard]] TimerStatus start_at(int64_t period_ns, int64_t anchor_ns);
  [[nodiscard]] TimerStatus wait_next();
  void stop() { started_ = false; }

  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] int64_t period_ns() const { return period_ns_; }
  // The deadline of the last tick: what wait_next() slept until, or after an overrun the
  // re-anchored time (the moment the overrun was detected).
  [[nodiscard]] int64_t deadline_ns() const { return deadline_ns_; }
  // What the next wait_next() will sleep until.
  [[nodiscard]] int64_t next_deadline_ns() const { return deadline_ns_ + period_ns_; }
  // Clock reading when the last wait_next() returned (woke up, or detected the overrun).
  [[nodiscard]] int64_t last_wake_ns() const { return last_wake_ns_; }
  // Last overrun only (0 after an on-time tick): how late, and whole periods lost beyond
  // the missed deadline (floor(lateness / period)).
  [[nodiscard]] int64_t last_lateness_ns() const { return last_lateness_ns_; }
  [[nodiscard]] uint64_t last_skipped_periods() const { return last_skipped_periods_; }
  [[nodiscard]] const TimerStats& stats() const { return stats_; }

  // CLOCK_MONOTONIC in ns; false if the clock cannot be read.
  [[nodiscard]] static bool now_ns(int64_t* out);

 private:
  bool started_ = false;
  int64_t period_ns_ = 0;
  int64_t deadline_ns_ = 0;
  int64_t last_wake_ns_ = 0;
  int64_t last_lateness_ns_ = 0;
  uint64_t last_skipped_periods_ = 0;
  TimerStats stats_;
};

}  // namespace hal
