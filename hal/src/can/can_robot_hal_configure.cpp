// CanRobotHal's configuration (configure()): the controller's joint names onto the bus layout,
// the expected nodes, the buses opened, NMT boot-up, the SDO plans, NMT start. Configure time
// only; the cycle is can_robot_hal.cpp.
#include <linux/can/error.h>

#include <algorithm>

#include "can_robot_hal_wait.hpp"
#include "hal/can/can_robot_hal.hpp"

namespace hal::can {

namespace {

// What the master consumes (function codes, any node): EMCY (0x081..0x0FF; SYNC 0x080 is ours
// and not received), TPDO1, SDO answers, heartbeats. Frames of unexpected nodes are counted and
// ignored.
BusConfig master_bus_config() {
  BusConfig c;
  (void)c.add_filter(0x080, 0x780);
  (void)c.add_filter(0x180, 0x780);
  (void)c.add_filter(0x580, 0x780);
  (void)c.add_filter(0x700, 0x780);
  c.error_mask = CAN_ERR_MASK & kDefaultErrorMask;
  return c;
}

}  // namespace

const char* to_string(ConfigureStep step) {
  switch (step) {
    case ConfigureStep::kNone:
      return "none";
    case ConfigureStep::kNames:
      return "joint names";
    case ConfigureStep::kLimits:
      return "joint limits";
    case ConfigureStep::kOpenBus:
      return "open bus";
    case ConfigureStep::kBootUp:
      return "boot-up";
    case ConfigureStep::kSdo:
      return "SDO configuration";
    case ConfigureStep::kSend:
      return "send";
  }
  return "?";
}

hal::HalStatus CanRobotHal::configure(const hal::HalConfig& config, const CanMasterConfig& master) {
  if (lifecycle_.state() != hal::LifecycleState::kUnconfigured) return hal::HalStatus::kWrongState;
  config_ = master;
  return configure(config);
}

hal::HalStatus CanRobotHal::fail_configure(hal::HalStatus status) {
  close_buses();
  phase_ = Phase::kUnconfigured;
  in_cycle_ = false;
  return status;
}

hal::HalStatus CanRobotHal::configure(const hal::HalConfig& config) {
  if (lifecycle_.state() != hal::LifecycleState::kUnconfigured) return hal::HalStatus::kWrongState;
  configure_error_ = ConfigureError{};
  configure_fault_ = hal::Fault{};
  const hal::HalStatus s = configure_impl(config);
  if (s != hal::HalStatus::kOk) return fail_configure(s);
  return lifecycle_.on_configured();
}

// The controller's joint order onto the layout: controller_of_layout[k] is the controller index
// of layout node k (-1: not named).
hal::HalStatus CanRobotHal::map_joint_names(
    const hal::HalConfig& config, std::array<int, kLayoutNodeCount>& controller_of_layout) {
  ConfigureError& err = configure_error_;
  // The drives' interpolation period (0x60C2) is a whole number of ms, 1..255.
  constexpr int64_t kNsPerMs = 1'000'000;
  if (config.period_ns <= 0 || config.period_ns % kNsPerMs != 0 ||
      config.period_ns > 255 * kNsPerMs || config.joint_count < 1 ||
      config.joint_count > std::min(hal::kMaxJoints, kLayoutJointCount)) {
    err.step = ConfigureStep::kNames;
    return hal::HalStatus::kBadConfig;
  }
  for (auto& row : slot_of_) row.fill(-1);
  controller_of_layout.fill(-1);
  const std::span<const NodeEntry> layout = bus_layout();
  for (int i = 0; i < config.joint_count; ++i) {
    const char* name = config.joint_names[idx(i)];
    NodeEntry e;
    bool ok = name != nullptr && find_node(name, e) == ProtocolStatus::kOk &&
              e.kind == NodeKind::kDrive && config_.find_joint(e.name) != nullptr;
    int layout_index = -1;
    for (std::size_t k = 0; ok && k < layout.size(); ++k) {
      if (layout[k].name == e.name) layout_index = static_cast<int>(k);
    }
    ok = ok && layout_index >= 0 && controller_of_layout[idx(layout_index)] < 0;
    if (!ok) {
      err.step = ConfigureStep::kNames;
      err.joint_index = i;
      return hal::HalStatus::kBadConfig;
    }
    controller_of_layout[idx(layout_index)] = i;
  }
  return hal::HalStatus::kOk;
}

// The expected nodes (named drives, fitted sensors) into slots; the cycle state reset.
hal::HalStatus CanRobotHal::build_node_slots(
    const hal::HalConfig& config, const std::array<int, kLayoutNodeCount>& controller_of_layout) {
  ConfigureError& err = configure_error_;
  const std::span<const NodeEntry> layout = bus_layout();
  slot_count_ = 0;
  ft_slot_.fill(-1);
  imu_slot_ = -1;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const NodeEntry& e = layout[k];
    const int ctrl = controller_of_layout[k];
    if (e.kind == NodeKind::kDrive && ctrl < 0 && !config_.expect_unnamed_drives) continue;
    if (e.kind == NodeKind::kForceTorqueSensor &&
        (e.force_sensor_index < 0 || e.force_sensor_index >= hal::kForceSensorCount ||
         config.force_sensor_frames[idx(e.force_sensor_index)] == nullptr)) {
      continue;  // not fitted
    }
    if (e.kind == NodeKind::kImu && config.imu_frame == nullptr) continue;
    NodeSlot s;
    s.kind = e.kind;
    s.bus = e.bus;
    s.node_id = e.node_id;
    s.controller_index = ctrl;
    s.ft_index = e.force_sensor_index;
    if (e.kind == NodeKind::kDrive) {
      const CanJointSpec* spec = config_.find_joint(e.name);
      if (spec == nullptr ||
          make_drive_channel(e.node_id, *spec, config_, s.drive) != ProtocolStatus::kOk) {
        err.step = spec == nullptr ? ConfigureStep::kNames : ConfigureStep::kLimits;
        err.bus = e.bus;
        err.node_id = e.node_id;
        err.joint_index = ctrl;
        return hal::HalStatus::kBadConfig;
      }
      s.drive.sdo.interpolation_period_ms = static_cast<uint8_t>(config.period_ns / 1'000'000);
      if (ctrl >= 0) {
        controller_slot_[idx(ctrl)] = slot_count_;
        position_min_rad_[idx(ctrl)] = spec->lower_rad;
        position_max_rad_[idx(ctrl)] = spec->upper_rad;
      }
    } else if (e.kind == NodeKind::kForceTorqueSensor) {
      ft_slot_[idx(e.force_sensor_index)] = slot_count_;
    } else {
      imu_slot_ = slot_count_;
    }
    slot_of_[e.bus][e.node_id] = static_cast<int8_t>(slot_count_);
    slots_[idx(slot_count_++)] = s;
  }
  joint_count_ = config.joint_count;
  period_ns_ = config.period_ns;
  tracker_.reset(slot_count_);
  heartbeats_.reset(slot_count_, config_.heartbeat_consumer_ns);
  stats_ = CanMasterStats{};
  lockstep_clock_ns_ = 0;
  counter_ = 0;
  have_sample_ = false;
  phase_ = Phase::kConfiguring;
  return hal::HalStatus::kOk;
}

hal::HalStatus CanRobotHal::open_buses() {
  ConfigureError& err = configure_error_;
  const BusConfig bus_config = master_bus_config();
  for (int b = 0; b < kBusCount; ++b) {
    const char* name = config_.interfaces[idx(b)];
    const CanStatus st =
        name == nullptr ? CanStatus::kBadName : buses_[idx(b)].open(name, bus_config);
    if (st != CanStatus::kOk) {
      err.step = ConfigureStep::kOpenBus;
      err.bus = b;
      err.bus_status = st;
      return hal::HalStatus::kBadConfig;
    }
  }
  drain(nullptr);  // whatever was there before us is not an answer to us
  return hal::HalStatus::kOk;
}

// NMT reset communication, then the boot-up of every expected node.
hal::HalStatus CanRobotHal::boot_nodes() {
  ConfigureError& err = configure_error_;
  for (int b = 0; b < kBusCount; ++b) {
    CanFrame f;
    (void)encode_nmt(NmtMessage{NmtCommand::kResetCommunication, kNmtAllNodes}, f);
    if (!send_on(b, &f, 1)) {
      err.step = ConfigureStep::kSend;
      err.bus = b;
      return hal::HalStatus::kFault;
    }
  }
  const bool booted = wait_until(config_.boot_timeout_ns, -1, [this] {
    for (int s = 0; s < slot_count_; ++s) {
      if (!slots_[idx(s)].booted) return false;
    }
    return true;
  });
  if (!booted) {
    for (int s = 0; s < slot_count_; ++s) {
      if (slots_[idx(s)].booted) continue;
      err.step = ConfigureStep::kBootUp;
      err.bus = slots_[idx(s)].bus;
      err.node_id = slots_[idx(s)].node_id;
      configure_fault_ = slot_fault(s, hal::FaultReason::kHeartbeatLost, 0);
      break;
    }
    return hal::HalStatus::kFault;
  }
  return hal::HalStatus::kOk;
}

// SDO configuration, one download answered before the next.
hal::HalStatus CanRobotHal::configure_nodes() {
  ConfigureError& err = configure_error_;
  const auto hb_ms = static_cast<uint16_t>(config_.heartbeat_producer_ns / 1'000'000);
  for (int s = 0; s < slot_count_; ++s) {
    const NodeSlot& n = slots_[idx(s)];
    std::array<SdoRequest, kDriveSdoPlanLength> plan{};
    const int count = n.kind == NodeKind::kDrive ? drive_sdo_plan(n.drive.sdo, plan)
                                                 : sensor_sdo_plan(n.node_id, hb_ms, plan);
    for (int r = 0; r < count; ++r) {
      CanFrame f;
      const SdoRequest& q = plan[idx(r)];
      const bool sent = sdo_.start(q, f) == ProtocolStatus::kOk && send_on(n.bus, &f, 1);
      const bool answered =
          sent && wait_until(config_.sdo_timeout_ns, n.bus, [this] { return !sdo_.pending(); });
      if (!answered) sdo_.on_timeout();
      if (!sent || sdo_.outcome() != SdoOutcome::kConfirmed) {
        err.step = sent ? ConfigureStep::kSdo : ConfigureStep::kSend;
        err.bus = n.bus;
        err.node_id = n.node_id;
        err.sdo_index = q.index;
        err.sdo_subindex = q.subindex;
        err.sdo_outcome = sdo_.outcome();
        err.abort_code = sdo_.abort_code();
        const bool aborted = sdo_.outcome() == SdoOutcome::kAborted;
        configure_fault_ =
            slot_fault(s, aborted ? hal::FaultReason::kDriveFault : hal::FaultReason::kFeedbackLost,
                       aborted ? sdo_.abort_code() : (uint32_t{q.index} << 8 | q.subindex));
        sdo_ = SdoClient{};
        return hal::HalStatus::kFault;
      }
    }
  }
  return hal::HalStatus::kOk;
}

// NMT start, the master's heartbeat.
hal::HalStatus CanRobotHal::start_nodes() {
  ConfigureError& err = configure_error_;
  for (int b = 0; b < kBusCount; ++b) {
    std::array<CanFrame, 2> f{};
    (void)encode_nmt(NmtMessage{NmtCommand::kStartRemoteNode, kNmtAllNodes}, f[0]);
    (void)encode_heartbeat(Heartbeat{kMasterNodeId, NmtState::kOperational}, f[1]);
    if (!send_on(b, f.data(), 2)) {
      err.step = ConfigureStep::kSend;
      err.bus = b;
      return hal::HalStatus::kFault;
    }
  }
  stats_.heartbeats_sent += kBusCount;
  const int64_t now = clock_ns();
  last_master_heartbeat_ns_ = now;
  heartbeats_.start(now);
  phase_ = Phase::kIdle;
  return hal::HalStatus::kOk;
}

hal::HalStatus CanRobotHal::configure_impl(const hal::HalConfig& config) {
  std::array<int, kLayoutNodeCount> controller_of_layout{};
  if (const hal::HalStatus s = map_joint_names(config, controller_of_layout);
      s != hal::HalStatus::kOk)
    return s;
  if (const hal::HalStatus s = build_node_slots(config, controller_of_layout);
      s != hal::HalStatus::kOk)
    return s;
  if (const hal::HalStatus s = open_buses(); s != hal::HalStatus::kOk) return s;
  if (const hal::HalStatus s = boot_nodes(); s != hal::HalStatus::kOk) return s;
  if (const hal::HalStatus s = configure_nodes(); s != hal::HalStatus::kOk) return s;
  return start_nodes();
}

}  // namespace hal::can
