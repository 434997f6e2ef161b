#pragma once
// Heartbeat consumer of the CAN master (CiA 301 0x1016 on the master's side): a node is lost
// when its last heartbeat is older than the consumer time. Pure: the caller gives the time
// (the master's clock: cycles x period in lock-step, CLOCK_MONOTONIC in real time), so 250 ms
// is 50 cycles of 5 ms in lock-step. Fixed capacity.
#include <array>
#include <cstdint>

#include "hal/can/canopen.hpp"
#include "hal/can/feedback_tracker.hpp"

namespace hal::can {

class HeartbeatMonitor {
 public:
  // slot_count nodes (clamped to 0..kMaxTrackedNodes); not monitoring until start().
  void reset(int slot_count, int64_t consumer_timeout_ns);
  // Starts monitoring: every node counts as heard at now_ns (the NMT start).
  void start(int64_t now_ns);
  void stop() { started_ = false; }
  void on_heartbeat(int slot, NmtState state, int64_t now_ns);

  // The first node (slot order) unheard for more than the timeout at now_ns, -1 when none (or
  // not started). Strictly more: a heartbeat exactly one timeout old is still in time.
  [[nodiscard]] int first_lost(int64_t now_ns) const;
  [[nodiscard]] bool lost(int slot, int64_t now_ns) const;
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] int64_t last_heard_ns(int slot) const;
  [[nodiscard]] NmtState last_state(int slot) const;
  [[nodiscard]] uint64_t heartbeats(int slot) const;

 private:
  int slot_count_ = 0;
  int64_t timeout_ns_ = 0;
  bool started_ = false;
  std::array<int64_t, kMaxTrackedNodes> last_ns_{};
  std::array<NmtState, kMaxTrackedNodes> state_{};
  std::array<uint64_t, kMaxTrackedNodes> count_{};
};

}  // namespace hal::can
