#pragma once
// Hardware cycle and instruction counters of the calling thread (Linux perf_event_open), for
// benchmarks and the controller's run summary beside wall-clock times.
//
// open() at configure time (the only place that may fail); read() in the loop is one read(2)
// of the counter group: no allocation, no exception, no lock. Many machines give no counters
// (virtual machines without a virtual PMU, perf_event_paranoid above 2, containers without
// the syscall): open() then says which, reason() gives a sentence for the user, and read()
// returns false; callers print "no hardware counters: <reason>" rather than zeros.
// Counts are of user space only (exclude_kernel), which perf_event_paranoid <= 2 allows.
//
// Hooking it into a loop (e.g. the firmware's summary): one PerfCounters member opened in
// configure(); in tick(), read(before) at the start and read(after) at the end, accumulate
// after - before into per-tick statistics kept in preallocated storage (like the tick times).
#include <linux/perf_event.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace hal {

enum class PerfStatus : uint8_t {
  kOk,
  kNotOpen,       // open() not called (or closed)
  kUnsupported,   // the machine has no such counters (ENOENT / EOPNOTSUPP: typical of a VM)
  kNoPermission,  // EACCES / EPERM: see /proc/sys/kernel/perf_event_paranoid
  kUnavailable,   // the syscall failed otherwise (ENOSYS in a container, EMFILE, ...)
};

struct PerfSample {
  uint64_t cycles = 0;
  uint64_t instructions = 0;
};

[[nodiscard]] inline PerfSample operator-(const PerfSample& a, const PerfSample& b) {
  return {a.cycles - b.cycles, a.instructions - b.instructions};
}

class PerfCounters {
 public:
  PerfCounters() = default;
  ~PerfCounters() { close(); }
  PerfCounters(const PerfCounters&) = delete;
  PerfCounters& operator=(const PerfCounters&) = delete;

  // Opens cycles (group leader) and instructions for the calling thread, counting from now.
  [[nodiscard]] PerfStatus open() {
    close();
    leader_ = open_one(PERF_COUNT_HW_CPU_CYCLES, -1);
    if (leader_ >= 0) member_ = open_one(PERF_COUNT_HW_INSTRUCTIONS, leader_);
    if (leader_ < 0 || member_ < 0) {
      const int err = errno;
      close();
      status_ = err == ENOENT || err == EOPNOTSUPP || err == ENODEV ? PerfStatus::kUnsupported
                : err == EACCES || err == EPERM                     ? PerfStatus::kNoPermission
                                                                    : PerfStatus::kUnavailable;
      errno_ = err;
      return status_;
    }
    status_ = PerfStatus::kOk;
    return status_;
  }

  [[nodiscard]] bool available() const { return status_ == PerfStatus::kOk; }
  [[nodiscard]] PerfStatus status() const { return status_; }
  [[nodiscard]] int error_number() const { return errno_; }  // of the failed open (0: none)

  [[nodiscard]] const char* reason() const {
    switch (status_) {
      case PerfStatus::kOk:
        return "hardware counters available";
      case PerfStatus::kNotOpen:
        return "hardware counters not opened";
      case PerfStatus::kUnsupported:
        return "this machine exposes no hardware cycle/instruction counters (a virtual "
               "machine without a virtual PMU?)";
      case PerfStatus::kNoPermission:
        return "perf_event_open not permitted (kernel.perf_event_paranoid)";
      case PerfStatus::kUnavailable:
        return "perf_event_open failed (no such syscall in this container?)";
    }
    return "unknown";
  }

  // Counts since open(); false (out untouched) without counters or on a short read.
  [[nodiscard]] bool read(PerfSample& out) const {
    if (status_ != PerfStatus::kOk) return false;
    struct {
      uint64_t nr;
      uint64_t values[2];
    } group{};
    if (::read(leader_, &group, sizeof group) != static_cast<ssize_t>(sizeof group) ||
        group.nr != 2)
      return false;
    out.cycles = group.values[0];
    out.instructions = group.values[1];
    return true;
  }

  void close() {
    if (member_ >= 0) ::close(member_);
    if (leader_ >= 0) ::close(leader_);
    member_ = leader_ = -1;
    status_ = PerfStatus::kNotOpen;
  }

 private:
  static int open_one(uint64_t config, int group_fd) {
    perf_event_attr attr;
    std::memset(&attr, 0, sizeof attr);
    attr.type = PERF_TYPE_HARDWARE;
    attr.size = sizeof attr;
    attr.config = config;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    attr.read_format = PERF_FORMAT_GROUP;
    return static_cast<int>(syscall(SYS_perf_event_open, &attr, 0, -1, group_fd, 0UL));
  }

  int leader_ = -1, member_ = -1;
  int errno_ = 0;
  PerfStatus status_ = PerfStatus::kNotOpen;
};

}  // namespace hal
