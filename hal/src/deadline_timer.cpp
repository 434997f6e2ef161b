#include "hal/deadline_timer.hpp"

#include <cerrno>
#include <ctime>

namespace hal {
namespace {

constexpr int64_t kNsPerS = 1'000'000'000;

timespec to_timespec(int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

}  // namespace

const char* to_string(TimerStatus status) {
  switch (status) {
    case TimerStatus::kOnTime:
      return "on time";
    case TimerStatus::kOverrun:
      return "overrun";
    case TimerStatus::kNotStarted:
      return "not started";
    case TimerStatus::kClockError:
      return "clock error";
    case TimerStatus::kBadPeriod:
      return "bad period";
  }
  return "unknown";
}

bool DeadlineTimer::now_ns(int64_t* out) {
  timespec ts{};
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return false;
  *out = static_cast<int64_t>(ts.tv_sec) * kNsPerS + static_cast<int64_t>(ts.tv_nsec);
  return true;
}

TimerStatus DeadlineTimer::start(int64_t period_ns) {
  int64_t now = 0;
  if (period_ns > 0 && !now_ns(&now)) {
    started_ = false;
    return TimerStatus::kClockError;
  }
  return start_at(period_ns, now);
}

TimerStatus DeadlineTimer::start_at(int64_t period_ns, int64_t anchor_ns) {
  started_ = false;
  if (period_ns <= 0) return TimerStatus::kBadPeriod;
  period_ns_ = period_ns;
  deadline_ns_ = anchor_ns;
  last_wake_ns_ = anchor_ns;
  last_lateness_ns_ = 0;
  last_skipped_periods_ = 0;
  stats_ = TimerStats{};
  started_ = true;
  return TimerStatus::kOnTime;
}

TimerStatus DeadlineTimer::wait_next() {
  if (!started_) return TimerStatus::kNotStarted;
  const int64_t deadline = deadline_ns_ + period_ns_;
  int64_t now = 0;
  if (!now_ns(&now)) return TimerStatus::kClockError;
  if (now > deadline) {
    // Missed: run this tick now and give the next one a full period (no catch-up burst).
    const int64_t late = now - deadline;
    last_lateness_ns_ = late;
    last_skipped_periods_ = static_cast<uint64_t>(late / period_ns_);
    deadline_ns_ = now;
    last_wake_ns_ = now;
    ++stats_.ticks;
    ++stats_.overruns;
    stats_.skipped_periods += last_skipped_periods_;
    if (late > stats_.max_lateness_ns) stats_.max_lateness_ns = late;
    return TimerStatus::kOverrun;
  }
  const timespec ts = to_timespec(deadline);
  // An absolute sleep is simply restarted after a signal. The clock is re-read after waking,
  // and the sleep repeated if it is still short of the deadline: never return early.
  while (now < deadline) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc != 0 && rc != EINTR) return TimerStatus::kClockError;
    if (!now_ns(&now)) return TimerStatus::kClockError;
  }
  deadline_ns_ = deadline;
  last_wake_ns_ = now;
  last_lateness_ns_ = 0;
  last_skipped_periods_ = 0;
  ++stats_.ticks;
  if (now - deadline > stats_.max_wake_latency_ns) stats_.max_wake_latency_ns = now - deadline;
  return TimerStatus::kOnTime;
}

}  // namespace hal
