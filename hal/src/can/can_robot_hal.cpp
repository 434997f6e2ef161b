#include "hal/can/can_robot_hal.hpp"

#include <linux/can/error.h>
#include <time.h>

#include <algorithm>
#include <cerrno>

#include "can_robot_hal_wait.hpp"

namespace hal::can {

namespace {

hal::Device device_of(NodeKind kind) {
  switch (kind) {
    case NodeKind::kDrive:
      return hal::Device::kJoint;
    case NodeKind::kForceTorqueSensor:
      return hal::Device::kForceSensor;
    case NodeKind::kImu:
      return hal::Device::kImu;
  }
  return hal::Device::kBackend;
}

hal::FaultReason reason_of(SlotResult r) {
  switch (r) {
    case SlotResult::kMissing:
      return hal::FaultReason::kFeedbackLost;
    case SlotResult::kLate:
      return hal::FaultReason::kFeedbackLate;
    case SlotResult::kDuplicate:
      return hal::FaultReason::kDuplicate;
    case SlotResult::kOutOfRange:
      return hal::FaultReason::kOutOfRange;
    case SlotResult::kCorrupt:
      return hal::FaultReason::kCorruptFrame;
    case SlotResult::kFresh:
      break;
  }
  return hal::FaultReason::kNone;
}

}  // namespace

CanRobotHal::CanRobotHal(const CanMasterConfig& config) : config_(config) {
  for (int b = 0; b < kBusCount; ++b) bus_ptrs_[idx(b)] = &buses_[idx(b)];
}

CanRobotHal::~CanRobotHal() { close_buses(); }

void CanRobotHal::close_buses() {
  for (SocketCanBus& b : buses_) b.close();
}

hal::Fault CanRobotHal::fault() const {
  if (lifecycle_.state() == hal::LifecycleState::kUnconfigured) return configure_fault_;
  return lifecycle_.fault();
}

int64_t CanRobotHal::clock_ns() {
  if (config_.mode == CycleMode::kLockStep) return lockstep_clock_ns_;
  ++own_syscalls_;
  last_clock_ns_ = monotonic_ns();
  return last_clock_ns_;
}

int64_t CanRobotHal::now_ns() const {
  return config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : monotonic_ns();
}

int CanRobotHal::node_slot(int bus, uint8_t node_id) const {
  if (bus < 0 || bus >= kBusCount || node_id > 127) return -1;
  return slot_of_[idx(bus)][node_id];
}

SlotResult CanRobotHal::last_result(int bus, uint8_t node_id) const {
  return tracker_.result(node_slot(bus, node_id));
}

bool CanRobotHal::heartbeat_lost(int bus, uint8_t node_id) const {
  return heartbeats_.lost(node_slot(bus, node_id), now_ns());
}

bool CanRobotHal::send_on(int bus, const CanFrame* frames, int count) {
  const int sent = io_.send(buses_[idx(bus)].fd(), frames, count);
  if (sent < count) stats_.tx_dropped += static_cast<uint64_t>(count - sent);
  return sent == count;
}

void CanRobotHal::drain(const bool* only) {
  const int64_t stamp = config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : last_clock_ns_;
  for (int b = 0; b < kBusCount; ++b) {
    if (only != nullptr && !only[b]) continue;
    if (!buses_[idx(b)].is_open()) continue;
    bool drained = false;
    // Bounded: a bus flooding us cannot hold the cycle forever.
    for (int round = 0; round < 8 && !drained; ++round) {
      const int n =
          io_.receive(buses_[idx(b)].fd(), rx_.data(), BatchIo::kMaxBatch, stamp, drained);
      if (n < 0) break;
      for (int i = 0; i < n; ++i) process_frame(b, rx_[idx(i)]);
    }
  }
}

void CanRobotHal::process_frame(int bus, const CanFrame& frame) {
  if (frame.is_error()) {
    ++stats_.error_frames;
    if (!in_cycle_) return;
    const CanErrorInfo info = decode_error(frame);
    const uint32_t benign = (1u << static_cast<unsigned>(CanErrorReason::kBackToActive)) |
                            (1u << static_cast<unsigned>(CanErrorReason::kRestarted));
    if ((info.reasons & ~benign) == 0 || bus_fault_.set) return;
    bus_fault_.set = true;
    bus_fault_.fault.device = hal::Device::kBus;
    bus_fault_.fault.index = bus;
    bus_fault_.fault.reason =
        info.has(CanErrorReason::kBusOff) ? hal::FaultReason::kBusOff : hal::FaultReason::kBusError;
    bus_fault_.fault.detail = info.reasons;
    bus_fault_.where = FaultLocation{bus, 0};
    return;
  }
  if ((frame.flags & (CanFrame::kExtended | CanFrame::kRemote)) != 0) {
    ++stats_.ignored_frames;
    return;
  }
  const CobIdClass cls = classify_cob_id(frame.id);
  const int slot = node_slot(bus, cls.node_id);
  if (slot < 0) {
    ++stats_.ignored_frames;
    return;
  }
  NodeSlot& n = slots_[idx(slot)];
  switch (cls.kind) {
    case CobIdKind::kTpdo1: {
      if (!in_cycle_) {
        ++stats_.ignored_frames;
        return;
      }
      ProtocolStatus st = ProtocolStatus::kOk;
      if (n.kind == NodeKind::kDrive) {
        DriveTpdo1 p;
        st = decode_drive_tpdo1(frame, n.node_id, n.drive.feedback_limits, p);
        if (st == ProtocolStatus::kOk && tracker_.on_decoded(slot, p.sync_counter))
          n.pend_drive = p;
      } else if (n.kind == NodeKind::kForceTorqueSensor) {
        FtTpdo1 p;
        st = decode_ft_tpdo1(frame, FtSensorRange{}, p);
        if (st == ProtocolStatus::kOk && tracker_.on_decoded(slot, p.sync_counter)) n.pend_ft = p;
      } else {
        ImuTpdo1 p;
        st = decode_imu_tpdo1(frame, ImuRange{}, p);
        if (st == ProtocolStatus::kOk && tracker_.on_decoded(slot, p.sync_counter)) n.pend_imu = p;
      }
      if (st != ProtocolStatus::kOk) tracker_.on_decode_failure(slot, st);
      return;
    }
    case CobIdKind::kEmcy: {
      Emcy e;
      if (decode_emcy(frame, e) != ProtocolStatus::kOk) {
        ++stats_.ignored_frames;
        return;
      }
      ++stats_.emcy;
      if (e.error_code == kEmcyErrorResetOrNoError || emcy_fault_.set || !in_cycle_) return;
      emcy_fault_.set = true;
      emcy_fault_.fault = slot_fault(slot, hal::FaultReason::kDriveFault, e.error_code);
      emcy_fault_.where = FaultLocation{bus, n.node_id};
      return;
    }
    case CobIdKind::kHeartbeat: {
      Heartbeat h;
      if (decode_heartbeat(frame, h) != ProtocolStatus::kOk) {
        ++stats_.ignored_frames;
        return;
      }
      heartbeats_.on_heartbeat(slot, h.state, frame.stamp_ns);  // the drain's clock
      if (phase_ == Phase::kConfiguring && h.state == NmtState::kBootUp) n.booted = true;
      // An operating node reporting anything else (a reset, a stop) no longer runs the cycle.
      if (in_cycle_ && phase_ == Phase::kActive && h.state != NmtState::kOperational &&
          !nmt_fault_.set) {
        nmt_fault_.set = true;
        nmt_fault_.fault =
            slot_fault(slot, hal::FaultReason::kHeartbeatLost, static_cast<uint32_t>(h.state));
        nmt_fault_.where = FaultLocation{bus, n.node_id};
      }
      return;
    }
    case CobIdKind::kSdoTx:
      (void)sdo_.on_frame(frame);
      return;
    default:
      ++stats_.ignored_frames;
      return;
  }
}

hal::Fault CanRobotHal::slot_fault(int slot, hal::FaultReason reason, uint32_t detail) const {
  const NodeSlot& n = slots_[idx(slot)];
  hal::Fault f;
  f.device = device_of(n.kind);
  f.index = n.kind == NodeKind::kDrive               ? n.controller_index
            : n.kind == NodeKind::kForceTorqueSensor ? n.ft_index
                                                     : 0;
  f.reason = reason;
  f.time_ns = config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : last_clock_ns_;
  f.detail = detail;
  return f;
}

void CanRobotHal::raise(const hal::Fault& fault, FaultLocation where) {
  const hal::LifecycleState before = lifecycle_.state();
  lifecycle_.raise(fault);
  if (before != hal::LifecycleState::kFault && lifecycle_.state() == hal::LifecycleState::kFault) {
    fault_location_ = where;
  }
}

uint16_t CanRobotHal::cycle_controlword(const NodeSlot& s) const {
  if (lifecycle_.state() == hal::LifecycleState::kFault) return kControlwordQuickStop;
  switch (phase_) {
    case Phase::kActive:
      return kControlwordEnableOperation;
    case Phase::kActivating:
      return controlword_towards_operation_enabled(
          s.sample_valid ? statusword_state(s.drive_fb.statusword) : Cia402State::kSwitchOnDisabled,
          s.controlword, QuickStopBehaviour::kStayInQuickStop);
    default:
      return kControlwordDisableOperation;
  }
}

hal::HalStatus CanRobotHal::run_cycle(int64_t deadline_ns) {
  const uint64_t sys0 = io_.syscalls() + own_syscalls_;
  ++own_syscalls_;
  const int64_t wall0 = monotonic_ns();
  counter_ = next_sync_counter(counter_);
  tracker_.begin_cycle(counter_);
  bus_fault_ = PendingFault{};
  emcy_fault_ = PendingFault{};
  nmt_fault_ = PendingFault{};
  in_cycle_ = true;

  const int64_t before = config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : last_clock_ns_;
  const bool heartbeat_due = before - last_master_heartbeat_ns_ >= config_.heartbeat_producer_ns;
  if (heartbeat_due) last_master_heartbeat_ns_ = before;
  for (int b = 0; b < kBusCount; ++b) {
    int n = 0;
    for (int s = 0; s < slot_count_; ++s) {
      NodeSlot& slot = slots_[idx(s)];
      if (slot.bus != b || slot.kind != NodeKind::kDrive || !slot.has_target) continue;
      const uint16_t cw = cycle_controlword(slot);
      if (encode_drive_command(slot.node_id, counter_, cw, slot.target, tx_[idx(n)]) ==
          ProtocolStatus::kOk) {
        slot.controlword = cw;
        ++n;
      }
    }
    // SYNC last: the targets are in the drives before they latch them.
    (void)encode_sync(counter_, tx_[idx(n++)]);
    if (heartbeat_due) {
      (void)encode_heartbeat(Heartbeat{kMasterNodeId, NmtState::kOperational}, tx_[idx(n++)]);
      ++stats_.heartbeats_sent;
    }
    (void)send_on(b, tx_.data(), n);
  }

  hal::HalStatus result = hal::HalStatus::kOk;
  int64_t stamp = 0;
  if (config_.mode == CycleMode::kLockStep) {
    (void)wait_until(
        config_.lockstep_timeout_ns, -1, [this] { return cycle_feedback_complete(); },
        std::min<int64_t>(config_.lockstep_settle_ns, 999'999'999));
    lockstep_clock_ns_ += period_ns_;
    stamp = lockstep_clock_ns_;
  } else {
    stamp = clock_ns();  // the SYNC just left: the drives sample now
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
    if (deadline_ns < stamp) {
      result = hal::HalStatus::kDeadlineMiss;
      (void)wait_until(config_.realtime_overrun_wait_ns, -1,
                       [this] { return cycle_feedback_complete(); });
    } else {
      int r = 0;
      do {
        ++own_syscalls_;
        r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      } while (r == EINTR);
    }
    (void)clock_ns();
    drain(nullptr);
  }
  close_cycle(stamp);
  in_cycle_ = false;

  ++own_syscalls_;
  const int64_t wall = monotonic_ns() - wall0;
  const auto sys = static_cast<int>(io_.syscalls() + own_syscalls_ - sys0);
  ++stats_.cycles;
  stats_.syscalls_total += static_cast<uint64_t>(sys);
  stats_.syscalls_last_cycle = sys;
  stats_.syscalls_max_cycle = std::max(stats_.syscalls_max_cycle, sys);
  stats_.cycle_wall_ns_last = wall;
  stats_.cycle_wall_ns_max = std::max(stats_.cycle_wall_ns_max, wall);
  if (lifecycle_.state() == hal::LifecycleState::kFault) return hal::HalStatus::kFault;
  return result;
}

bool CanRobotHal::cycle_feedback_complete() const {
  if (tracker_.complete()) return true;
  if (lifecycle_.state() != hal::LifecycleState::kFault) return false;
  for (int s = 0; s < slot_count_; ++s) {
    if (!slots_[idx(s)].presumed_dead && tracker_.result(s) == SlotResult::kMissing) return false;
  }
  return true;
}

void CanRobotHal::close_cycle(int64_t stamp_ns) {
  tracker_.end_cycle();
  for (int s = 0; s < slot_count_; ++s) {
    NodeSlot& n = slots_[idx(s)];
    n.sample_valid = tracker_.result(s) == SlotResult::kFresh;
    if (!n.sample_valid) continue;
    n.drive_fb = n.pend_drive;
    n.ft = n.pend_ft;
    n.imu = n.pend_imu;
  }
  sample_stamp_ns_ = stamp_ns;
  have_sample_ = true;

  // Events seen while receiving carry the cycle's time like the others.
  const int64_t now = config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : last_clock_ns_;
  const int64_t t = now;
  bus_fault_.fault.time_ns = t;
  emcy_fault_.fault.time_ns = t;
  nmt_fault_.fault.time_ns = t;
  // The most general cause first: a bus error explains the lost frames that follow it.
  if (bus_fault_.set) raise(bus_fault_.fault, bus_fault_.where);
  if (emcy_fault_.set) raise(emcy_fault_.fault, emcy_fault_.where);
  if (const int p = tracker_.first_problem(); p >= 0) {
    const NodeSlot& n = slots_[idx(p)];
    raise(slot_fault(p, reason_of(tracker_.result(p)), uint32_t{n.bus} << 8 | n.node_id),
          FaultLocation{n.bus, n.node_id});
  }
  for (int s = 0; s < slot_count_; ++s) {
    const NodeSlot& n = slots_[idx(s)];
    if (n.kind != NodeKind::kDrive || !n.sample_valid) continue;
    const uint16_t sw = n.drive_fb.statusword;
    // While activating the enable sequence resets faults; otherwise a fault bit is a fault, and
    // while active anything but "operation enabled, following" is.
    const bool bad = phase_ == Phase::kActive       ? !statusword_follows(sw)
                     : phase_ == Phase::kActivating ? false
                                                    : (sw & kSwFault) != 0;
    if (bad) {
      raise(slot_fault(s, hal::FaultReason::kDriveFault, sw), FaultLocation{n.bus, n.node_id});
      break;
    }
  }
  if (nmt_fault_.set) raise(nmt_fault_.fault, nmt_fault_.where);
  if (const int lost = heartbeats_.first_lost(now); lost >= 0) {
    const NodeSlot& n = slots_[idx(lost)];
    raise(slot_fault(lost, hal::FaultReason::kHeartbeatLost, uint32_t{n.bus} << 8 | n.node_id),
          FaultLocation{n.bus, n.node_id});
  }
  const bool faulted = lifecycle_.state() == hal::LifecycleState::kFault;
  for (int s = 0; s < slot_count_; ++s) {
    slots_[idx(s)].presumed_dead = faulted && tracker_.result(s) == SlotResult::kMissing;
  }
}

hal::HalStatus CanRobotHal::activate() {
  if (lifecycle_.state() != hal::LifecycleState::kInactive) return lifecycle_.on_activated();
  phase_ = Phase::kActivating;
  int64_t deadline = now_ns();
  for (int cycle = 0; cycle < config_.activation_max_cycles; ++cycle) {
    // Every drive's target is its measured position; without one yet it gets no RPDO (it keeps
    // its own hold until the next cycle).
    for (int s = 0; s < slot_count_; ++s) {
      NodeSlot& n = slots_[idx(s)];
      if (n.kind != NodeKind::kDrive || !n.sample_valid) continue;
      n.target = DriveRpdo1{};
      n.target.target_position_counts = n.drive_fb.position_actual_counts;
      n.has_target = true;
    }
    deadline = (config_.mode == CycleMode::kLockStep ? lockstep_clock_ns_ : now_ns()) + period_ns_;
    if (run_cycle(deadline) == hal::HalStatus::kFault) {
      phase_ = Phase::kIdle;
      return hal::HalStatus::kFault;
    }
    bool all = true;
    for (int s = 0; s < slot_count_ && all; ++s) {
      const NodeSlot& n = slots_[idx(s)];
      if (n.kind == NodeKind::kDrive)
        all = n.sample_valid && statusword_follows(n.drive_fb.statusword);
    }
    if (all) {
      for (int s = 0; s < slot_count_; ++s) {
        NodeSlot& n = slots_[idx(s)];
        if (n.kind != NodeKind::kDrive) continue;
        n.target = DriveRpdo1{};
        n.target.target_position_counts = n.drive_fb.position_actual_counts;
        n.has_target = true;
      }
      phase_ = Phase::kActive;
      return lifecycle_.on_activated();
    }
  }
  // Not enabled in time: name the first drive that is not.
  for (int s = 0; s < slot_count_; ++s) {
    const NodeSlot& n = slots_[idx(s)];
    if (n.kind != NodeKind::kDrive || (n.sample_valid && statusword_follows(n.drive_fb.statusword)))
      continue;
    raise(slot_fault(s, hal::FaultReason::kDriveFault, n.sample_valid ? n.drive_fb.statusword : 0u),
          FaultLocation{n.bus, n.node_id});
    break;
  }
  phase_ = Phase::kIdle;
  return hal::HalStatus::kFault;
}

hal::HalStatus CanRobotHal::read(hal::Readings& r) {
  if (const hal::HalStatus s = lifecycle_.require_readable(); s != hal::HalStatus::kOk) return s;
  r.time_ns = have_sample_ ? sample_stamp_ns_ : now_ns();
  const int64_t stamp = sample_stamp_ns_;
  r.joints.count = have_sample_ ? joint_count_ : 0;
  r.joints.torque_available = have_sample_;
  r.joints.stamp_ns = stamp;
  if (have_sample_) {
    for (int i = 0; i < joint_count_; ++i) {
      const NodeSlot& n = slots_[idx(controller_slot_[idx(i)])];
      const DriveFeedbackSi si = drive_feedback_si(n.drive_fb, n.drive.rated_torque_Nm);
      r.joints.position_rad[idx(i)] = si.position_rad;
      r.joints.velocity_radps[idx(i)] = si.velocity_radps;
      r.joints.torque_Nm[idx(i)] = si.torque_Nm;
    }
  }
  for (int f = 0; f < hal::kForceSensorCount; ++f) {
    hal::ForceTorqueReading& out = r.force_torque[idx(f)];
    out = hal::ForceTorqueReading{};
    const int s = ft_slot_[idx(f)];
    if (s < 0 || !have_sample_) continue;
    const NodeSlot& n = slots_[idx(s)];
    out.stamp_ns = stamp;
    out.valid = n.sample_valid && n.ft.valid;
    if (!out.valid) continue;
    std::array<double, 3> force{};
    std::array<double, 3> torque{};
    get_ft_si(n.ft, force, torque);
    out.force_N = Vector3(force[0], force[1], force[2]);
    out.torque_Nm = Vector3(torque[0], torque[1], torque[2]);
  }
  r.imu = hal::ImuReading{};
  if (imu_slot_ >= 0 && have_sample_) {
    const NodeSlot& n = slots_[idx(imu_slot_)];
    r.imu.stamp_ns = stamp;
    r.imu.valid = n.sample_valid && n.imu.valid;
    if (r.imu.valid) {
      std::array<double, 4> q{};
      std::array<double, 3> w{};
      std::array<double, 3> a{};
      get_imu_si(n.imu, q, w, a);
      // The wire's 2^-30 quantisation leaves |q| within 1e-9 of 1: renormalise for the user.
      r.imu.orientation = Quaternion(q[0], q[1], q[2], q[3]).normalized();
      r.imu.angular_velocity_radps = Vector3(w[0], w[1], w[2]);
      r.imu.linear_acceleration_mps2 = Vector3(a[0], a[1], a[2]);
    }
  }
  return hal::HalStatus::kOk;
}

hal::HalStatus CanRobotHal::write(const hal::Commands& c) {
  if (const hal::HalStatus s = lifecycle_.require_active(); s != hal::HalStatus::kOk) return s;
  if (hal::check_commands(c, joint_count_, position_min_rad_.data(), position_max_rad_.data()) !=
      hal::HalStatus::kOk) {
    return hal::HalStatus::kBadCommand;
  }
  // Built aside: nothing changes unless every joint converts.
  std::array<DriveRpdo1, hal::kMaxJoints> next{};
  for (int i = 0; i < joint_count_; ++i) {
    const NodeSlot& n = slots_[idx(controller_slot_[idx(i)])];
    next[idx(i)] = n.target;
    if (command_to_wire(c.position_rad[idx(i)], c.velocity_radps[idx(i)], c.torque_Nm[idx(i)],
                        c.use_velocity_feedforward, c.use_torque_feedforward,
                        n.drive.rated_torque_Nm, next[idx(i)]) != ProtocolStatus::kOk) {
      return hal::HalStatus::kBadCommand;
    }
  }
  for (int i = 0; i < joint_count_; ++i)
    slots_[idx(controller_slot_[idx(i)])].target = next[idx(i)];
  return hal::HalStatus::kOk;
}

hal::HalStatus CanRobotHal::wait_for_tick(int64_t deadline_ns) {
  const hal::LifecycleState st = lifecycle_.state();
  if (st == hal::LifecycleState::kUnconfigured || st == hal::LifecycleState::kFinalized)
    return hal::HalStatus::kWrongState;
  if (config_.mode == CycleMode::kRealTime) return run_cycle(deadline_ns);
  if (deadline_ns < lockstep_clock_ns_)
    return st == hal::LifecycleState::kFault ? hal::HalStatus::kFault
                                             : hal::HalStatus::kDeadlineMiss;
  // Lock-step: cycles until the first period boundary at or after the deadline.
  hal::HalStatus result = hal::HalStatus::kOk;
  while (lockstep_clock_ns_ < deadline_ns) result = run_cycle(deadline_ns);
  if (lifecycle_.state() == hal::LifecycleState::kFault) return hal::HalStatus::kFault;
  return result;
}

hal::HalStatus CanRobotHal::deactivate() {
  const hal::HalStatus s = lifecycle_.on_deactivated();
  if (s == hal::HalStatus::kOk) {
    phase_ = Phase::kHolding;
    // Hold: the targets stay, the offsets go.
    for (int i = 0; i < slot_count_; ++i) {
      slots_[idx(i)].target.velocity_offset_counts_per_s = 0;
      slots_[idx(i)].target.torque_offset_per_mille = 0;
    }
  }
  return s;
}

hal::HalStatus CanRobotHal::clear_fault() {
  if (lifecycle_.state() != hal::LifecycleState::kFault) return hal::HalStatus::kWrongState;
  // The cause must be gone: the last cycle fresh from every node, no bus or heartbeat problem.
  if (!have_sample_ || !tracker_.all_fresh() || bus_fault_.set || emcy_fault_.set ||
      nmt_fault_.set || heartbeats_.first_lost(now_ns()) >= 0) {
    return hal::HalStatus::kFault;
  }
  bool any_target = false;
  for (int s = 0; s < slot_count_; ++s) any_target = any_target || slots_[idx(s)].has_target;
  phase_ = any_target ? Phase::kHolding : Phase::kIdle;
  fault_location_ = FaultLocation{};
  return lifecycle_.on_fault_cleared();
}

void CanRobotHal::finalize() {
  close_buses();
  phase_ = Phase::kUnconfigured;
  lifecycle_.on_finalized();
}

}  // namespace hal::can
