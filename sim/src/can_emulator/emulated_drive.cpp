#include "sim/can_emulator/emulated_drive.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace sim::canemu {

namespace hc = hal::can;

namespace {

int32_t limit_counts(double rad, int32_t if_none) {
  int32_t c = if_none;
  if (std::isfinite(rad) && hc::radians_to_counts(rad, c) == hc::ProtocolStatus::kOk) return c;
  return if_none;
}

int32_t to_counts_clamped(double value_rad) {
  int32_t c = 0;
  const hc::ProtocolStatus s = hc::radians_to_counts(value_rad, c);
  if (s == hc::ProtocolStatus::kOk) return c;
  if (s == hc::ProtocolStatus::kOutOfRange)
    return value_rad > 0 ? std::numeric_limits<int32_t>::max()
                         : std::numeric_limits<int32_t>::min() + 1;
  return 0;  // NaN: the TPDO still goes out; the physics fault path raises the drive fault
}

}  // namespace

void EmulatedDrive::configure(const DriveConfig& config, FrameQueue& out) {
  config_ = config;
  comm_ = NodeComm{};
  comm_.node_id = config.node_id;
  stats_ = DriveStats{};
  hold_rad_ = config.initial_position_rad;
  last_actual_counts_ = to_counts_clamped(config.initial_position_rad);
  on_nmt(hc::NmtCommand::kResetNode, out);
}

void EmulatedDrive::reset_application() {
  drive_ = hc::Cia402Drive{};
  drive_.quick_stop = hc::QuickStopBehaviour::kStayInQuickStop;
  (void)hc::on_initialisation_complete(drive_);  // 1: Not ready -> Switch on disabled
  const double effort_mNm = std::round(config_.effort_Nm * 1e3);
  rated_mNm_ = effort_mNm >= 1.0 && effort_mNm < 4.0e9 ? static_cast<uint32_t>(effort_mNm) : 1u;
  limit_min_counts_ = limit_counts(config_.lower_rad, std::numeric_limits<int32_t>::min() + 1);
  limit_max_counts_ = limit_counts(config_.upper_rad, std::numeric_limits<int32_t>::max());
  following_window_counts_ = kFollowingErrorOff;
  quick_stop_option_ = 6;
  mode_ = 0;
  error_code_ = 0;
  fault_cause_ = DriveFaultCause::kNone;
  have_received_ = {false, false};
  controlword_ = 0;
  target_counts_ = last_actual_counts_;
  velocity_offset_counts_per_s_ = 0;
  // The brake keeps whatever position the joint has: a reset does not drop the robot.
  if (tracking_) hold_rad_ = hc::counts_to_radians(last_actual_counts_);
  tracking_ = false;
}

void EmulatedDrive::on_nmt(hc::NmtCommand command, FrameQueue& out) {
  switch (command) {
    case hc::NmtCommand::kResetNode:
      reset_application();
      comm_reset(comm_, out);
      return;
    case hc::NmtCommand::kResetCommunication:
      comm_reset(comm_, out);
      return;
    default:
      comm_.state = hc::nmt_state_after(comm_.state, command);
      return;
  }
}

void EmulatedDrive::on_sdo_request(const CanFrame& frame, FrameQueue& out) {
  serve_sdo(*this, comm_, frame, out);
}

void EmulatedDrive::on_rpdo(const CanFrame& frame) {
  if (comm_.state != hc::NmtState::kOperational) return;  // PDOs only when operational
  hc::DriveRpdo1 pdo;
  if (hc::decode_drive_rpdo1(frame, comm_.node_id, hc::DriveLimits{}, pdo) !=
      hc::ProtocolStatus::kOk) {
    ++stats_.corrupt_rpdos;
    return;
  }
  std::size_t slot = 0;
  if (have_received_[0] && received_[0].sync_counter == pdo.sync_counter) {
    ++stats_.duplicate_rpdos;  // the last one wins
  } else if (have_received_[1] && received_[1].sync_counter == pdo.sync_counter) {
    ++stats_.duplicate_rpdos;
    slot = 1;
  } else if (have_received_[0]) {
    slot = have_received_[1] ? 0 : 1;  // a third counter: replace the older guess
  }
  received_[slot] = pdo;
  have_received_[slot] = true;
}

uint16_t EmulatedDrive::statusword() const {
  hc::StatuswordFlags flags;
  flags.voltage_enabled = true;
  flags.remote = true;
  flags.follows_command = drive_.state == hc::Cia402State::kOperationEnabled;
  flags.following_error = fault_cause_ == DriveFaultCause::kFollowingError;
  return hc::statusword_for(drive_.state, flags);
}

void EmulatedDrive::send_emcy(uint16_t code, int32_t value, FrameQueue& out) {
  hc::Emcy e;
  e.node_id = comm_.node_id;
  e.error_code = code;
  e.error_register = comm_.error_register;
  const auto u = static_cast<uint32_t>(value);
  for (int i = 0; i < 4; ++i)
    e.manufacturer[static_cast<std::size_t>(i)] = static_cast<uint8_t>(u >> (8 * i));
  CanFrame f;
  if (hc::encode_emcy(e, f) == hc::ProtocolStatus::kOk) push(comm_, f, out);
}

void EmulatedDrive::enter_fault(DriveFaultCause cause, uint16_t code, int32_t value,
                                int32_t actual_counts, FrameQueue& out) {
  // The first error stays the reported one until a fault reset.
  if (drive_.state == hc::Cia402State::kFault ||
      drive_.state == hc::Cia402State::kFaultReactionActive)
    return;
  if (tracking_) hold_rad_ = hc::counts_to_radians(actual_counts);
  tracking_ = false;
  (void)hc::on_fault(drive_);  // 13
  ++stats_.faults;
  fault_cause_ = cause;
  error_code_ = code;
  uint8_t reg = hc::kErrorRegisterGeneric;
  if (cause == DriveFaultCause::kPositionLimit || cause == DriveFaultCause::kFollowingError)
    reg = static_cast<uint8_t>(reg | hc::kErrorRegisterDeviceProfile);
  if (cause == DriveFaultCause::kHeartbeatLost)
    reg = static_cast<uint8_t>(reg | hc::kErrorRegisterCommunication);
  comm_.error_register = reg;
  send_emcy(code, value, out);
  // The reaction of an emulated drive is immediate: brake on, 14.
  (void)hc::on_fault_reaction_complete(drive_);
}

void EmulatedDrive::raise_fault(DriveFaultCause cause, uint16_t code, int32_t value,
                                FrameQueue& out) {
  enter_fault(cause, code, value, last_actual_counts_, out);
}

void EmulatedDrive::on_sync(uint8_t counter, int32_t actual_counts, FrameQueue& out) {
  last_actual_counts_ = actual_counts;
  if (comm_.state != hc::NmtState::kOperational) {
    have_received_ = {false, false};
    return;
  }
  // The master's heartbeat, counted in cycles (lock-step time).
  const uint32_t consumer_ms = comm_.heartbeat_consumer & 0xFFFFu;
  if (consumer_ms != 0 && ((comm_.heartbeat_consumer >> 16) & 0xFFu) != 0) {
    ++comm_.cycles_since_master_heartbeat;
    if (comm_.cycles_since_master_heartbeat * kCyclePeriod_ms > consumer_ms &&
        (comm_.cycles_since_master_heartbeat - 1) * kCyclePeriod_ms <= consumer_ms)
      enter_fault(DriveFaultCause::kHeartbeatLost, hc::kEmcyHeartbeatError, 0, actual_counts, out);
  }

  bool latched = false;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!have_received_[i]) continue;
    const hc::DriveRpdo1& r = received_[i];
    if (r.sync_counter == counter && !latched) {
      latched = true;
      controlword_ = r.controlword;
      target_counts_ = r.target_position_counts;
      velocity_offset_counts_per_s_ = r.velocity_offset_counts_per_s;
      mode_ = static_cast<int8_t>(r.mode);
      have_received_[i] = false;
    } else if (r.sync_counter != hc::next_sync_counter(counter)) {
      have_received_[i] = false;  // for another cycle: never latched
    }
  }
  if (!latched) ++stats_.missed_commands;
  if (!latched) return;  // no new controlword: the state and the target stay

  const hc::Cia402State before = drive_.state;
  const hc::Cia402Transition t = hc::apply_controlword(drive_, controlword_);
  if (drive_.quick_stop == hc::QuickStopBehaviour::kDisableWhenStopped &&
      drive_.state == hc::Cia402State::kQuickStopActive)
    (void)hc::on_quick_stop_complete(drive_);  // the emulated stop is immediate
  if (t == hc::Cia402Transition::kTransition15) {
    error_code_ = 0;
    fault_cause_ = DriveFaultCause::kNone;
    comm_.error_register = 0;
    send_emcy(hc::kEmcyErrorResetOrNoError, 0, out);
  }
  const bool enabled = drive_.state == hc::Cia402State::kOperationEnabled;
  if (before == hc::Cia402State::kOperationEnabled && !enabled) {
    hold_rad_ = hc::counts_to_radians(actual_counts);  // the brake: hold where it is
    tracking_ = false;
  }
  if (!enabled) return;
  if (target_counts_ < limit_min_counts_ || target_counts_ > limit_max_counts_) {
    // The position the drive holds is the present one, never the bad target.
    tracking_ = true;
    enter_fault(DriveFaultCause::kPositionLimit, kEmcyPositionLimit, target_counts_, actual_counts,
                out);
    return;
  }
  const int64_t error =
      std::llabs(static_cast<int64_t>(target_counts_) - static_cast<int64_t>(actual_counts));
  if (following_window_counts_ != kFollowingErrorOff &&
      error > static_cast<int64_t>(following_window_counts_)) {
    tracking_ = true;
    enter_fault(DriveFaultCause::kFollowingError, hc::kEmcyFollowingError,
                static_cast<int32_t>(std::min<int64_t>(error, 0x7FFFFFFF)), actual_counts, out);
    return;
  }
  tracking_ = true;
}

double EmulatedDrive::servo_target_rad() const {
  return tracking_ ? hc::counts_to_radians(target_counts_) : hold_rad_;
}

double EmulatedDrive::servo_velocity_ff_radps() const {
  return tracking_ ? hc::counts_per_s_to_radps(velocity_offset_counts_per_s_) : 0.0;
}

void EmulatedDrive::send_tpdo(uint8_t counter, double position_rad, double velocity_radps,
                              double torque_Nm, FrameQueue& out) {
  hc::DriveTpdo1 pdo;
  pdo.sync_counter = counter;
  pdo.position_actual_counts = to_counts_clamped(position_rad);
  int32_t v = 0;
  if (hc::radps_to_counts_per_s(velocity_radps, v) != hc::ProtocolStatus::kOk) v = 0;
  pdo.velocity_actual_counts_per_s = v;
  int16_t tau = 0;
  const hc::ProtocolStatus ts = hc::torque_Nm_to_per_mille(torque_Nm, rated_torque_Nm(), tau);
  if (ts != hc::ProtocolStatus::kOk && ts != hc::ProtocolStatus::kSaturated) tau = 0;
  pdo.torque_actual_per_mille = tau;
  last_actual_counts_ = pdo.position_actual_counts;
  last_velocity_counts_per_s_ = v;
  last_torque_per_mille_ = tau;
  if (comm_.state != hc::NmtState::kOperational) return;
  pdo.statusword = statusword();
  pdo.mode_display = static_cast<uint8_t>(mode_);
  pdo.error_code = error_code_;
  CanFrame f;
  if (hc::encode_drive_tpdo1(comm_.node_id, pdo, f) == hc::ProtocolStatus::kOk) push(comm_, f, out);
}

void EmulatedDrive::send_heartbeat_if_due(int64_t cycle, FrameQueue& out) {
  if (heartbeat_due(comm_, cycle)) push_heartbeat(comm_, out);
}

uint32_t EmulatedDrive::sdo_upload(uint16_t index, uint8_t subindex, uint32_t& value,
                                   ObjectType& type) {
  const auto u = [&](ObjectType t, int64_t v) -> uint32_t {
    if (subindex != 0) return hc::kSdoAbortNoSubindex;
    type = t;
    value = static_cast<uint32_t>(v);
    return 0;
  };
  switch (index) {
    case 0x1000:
      return u(ObjectType::kU32, kDriveDeviceType);
    case 0x1019:
      return u(ObjectType::kU8, hc::kSyncCounterOverflow);
    case 0x603F:
      return u(ObjectType::kU16, error_code_);
    case 0x6040:
      return u(ObjectType::kU16, controlword_);
    case 0x6041:
      return u(ObjectType::kU16, statusword());
    case 0x605A:
      return u(ObjectType::kI16, quick_stop_option_);
    case 0x6060:
      return u(ObjectType::kI8, mode_);
    case 0x6061:
      return u(ObjectType::kI8, mode_);
    case 0x6064:
      return u(ObjectType::kI32, last_actual_counts_);
    case 0x6065:
      return u(ObjectType::kU32, following_window_counts_);
    case 0x606C:
      return u(ObjectType::kI32, last_velocity_counts_per_s_);
    case 0x6076:
      return u(ObjectType::kU32, rated_mNm_);
    case 0x6077:
      return u(ObjectType::kI16, last_torque_per_mille_);
    case 0x607A:
      return u(ObjectType::kI32, target_counts_);
    case 0x607D:
      type = subindex == 0 ? ObjectType::kU8 : ObjectType::kI32;
      if (subindex == 0)
        value = 2;
      else if (subindex == 1)
        value = static_cast<uint32_t>(limit_min_counts_);
      else if (subindex == 2)
        value = static_cast<uint32_t>(limit_max_counts_);
      else
        return hc::kSdoAbortNoSubindex;
      return 0;
    case 0x60C2:
      type = subindex == 2 ? ObjectType::kI8 : ObjectType::kU8;
      if (subindex == 0)
        value = 2;
      else if (subindex == 1)
        value = 5;
      else if (subindex == 2)
        value = static_cast<uint32_t>(static_cast<int8_t>(-3)) & 0xFFu;
      else
        return hc::kSdoAbortNoSubindex;
      return 0;
    default:
      return comm_upload(comm_, index, subindex, value, type);
  }
}

uint32_t EmulatedDrive::sdo_download(uint16_t index, uint8_t subindex, uint32_t raw, uint8_t size) {
  // Read-only objects of the drive (index known, subindex 0).
  switch (index) {
    case 0x1000:
    case 0x603F:
    case 0x6040:  // written by RPDO1 only
    case 0x6041:
    case 0x6061:
    case 0x6064:
    case 0x606C:
    case 0x6077:
    case 0x607A:
      return subindex != 0 ? hc::kSdoAbortNoSubindex : hc::kSdoAbortReadOnly;
    default:
      break;
  }
  const auto sized = [&](ObjectType t, int64_t& v) -> uint32_t {
    if (const uint32_t a = check_size(t, size); a != 0) return a;
    v = object_value(t, raw);
    return 0;
  };
  int64_t v = 0;
  switch (index) {
    case 0x1019:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kU8, v); a != 0) return a;
      return v == hc::kSyncCounterOverflow ? 0u : hc::kSdoAbortInvalidValue;
    case 0x605A:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kI16, v); a != 0) return a;
      if (v < 1) return hc::kSdoAbortValueTooLow;
      if (v > 8) return hc::kSdoAbortValueTooHigh;
      quick_stop_option_ = static_cast<int16_t>(v);
      drive_.quick_stop = v <= 4 ? hc::QuickStopBehaviour::kDisableWhenStopped
                                 : hc::QuickStopBehaviour::kStayInQuickStop;
      return 0;
    case 0x6060:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kI8, v); a != 0) return a;
      if (v != hc::kModeCyclicSynchronousPosition) return hc::kSdoAbortInvalidValue;
      mode_ = static_cast<int8_t>(v);
      return 0;
    case 0x6065:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kU32, v); a != 0) return a;
      following_window_counts_ = static_cast<uint32_t>(v);
      return 0;
    case 0x6076:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kU32, v); a != 0) return a;
      if (v < 1) return hc::kSdoAbortValueTooLow;
      rated_mNm_ = static_cast<uint32_t>(v);
      return 0;
    case 0x607D:
      if (subindex == 0) return hc::kSdoAbortReadOnly;
      if (subindex > 2) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = sized(ObjectType::kI32, v); a != 0) return a;
      if (subindex == 1) {
        if (v > limit_max_counts_) return hc::kSdoAbortValueTooHigh;
        limit_min_counts_ = static_cast<int32_t>(v);
      } else {
        if (v < limit_min_counts_) return hc::kSdoAbortValueTooLow;
        limit_max_counts_ = static_cast<int32_t>(v);
      }
      return 0;
    case 0x60C2:
      if (subindex == 0) return hc::kSdoAbortReadOnly;
      if (subindex > 2) return hc::kSdoAbortNoSubindex;
      if (subindex == 1) {
        if (const uint32_t a = sized(ObjectType::kU8, v); a != 0) return a;
        return v == 5 ? 0u : hc::kSdoAbortInvalidValue;
      }
      if (const uint32_t a = sized(ObjectType::kI8, v); a != 0) return a;
      return v == -3 ? 0u : hc::kSdoAbortInvalidValue;
    default:
      return comm_download(comm_, index, subindex, raw, size);
  }
}

}  // namespace sim::canemu
