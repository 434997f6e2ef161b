#include "hal/can/heartbeat_monitor.hpp"

#include <algorithm>

namespace hal::can {

namespace {
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

void HeartbeatMonitor::reset(int slot_count, int64_t consumer_timeout_ns) {
  slot_count_ = std::clamp(slot_count, 0, kMaxTrackedNodes);
  timeout_ns_ = consumer_timeout_ns;
  started_ = false;
  last_ns_.fill(0);
  state_.fill(NmtState::kBootUp);
  count_.fill(0);
}

void HeartbeatMonitor::start(int64_t now_ns) {
  started_ = true;
  last_ns_.fill(now_ns);
}

void HeartbeatMonitor::on_heartbeat(int slot, NmtState state, int64_t now_ns) {
  if (slot < 0 || slot >= slot_count_) return;
  last_ns_[idx(slot)] = now_ns;
  state_[idx(slot)] = state;
  ++count_[idx(slot)];
}

bool HeartbeatMonitor::lost(int slot, int64_t now_ns) const {
  if (!started_ || slot < 0 || slot >= slot_count_) return false;
  return now_ns - last_ns_[idx(slot)] > timeout_ns_;
}

int HeartbeatMonitor::first_lost(int64_t now_ns) const {
  for (int s = 0; s < slot_count_; ++s) {
    if (lost(s, now_ns)) return s;
  }
  return -1;
}

int64_t HeartbeatMonitor::last_heard_ns(int slot) const {
  return slot >= 0 && slot < slot_count_ ? last_ns_[idx(slot)] : 0;
}
NmtState HeartbeatMonitor::last_state(int slot) const {
  return slot >= 0 && slot < slot_count_ ? state_[idx(slot)] : NmtState::kBootUp;
}
uint64_t HeartbeatMonitor::heartbeats(int slot) const {
  return slot >= 0 && slot < slot_count_ ? count_[idx(slot)] : 0;
}

}  // namespace hal::can
