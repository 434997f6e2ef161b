#include "hal/types.hpp"

#include <cmath>

namespace hal {

const char* to_string(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured:
      return "unconfigured";
    case LifecycleState::kInactive:
      return "inactive";
    case LifecycleState::kActive:
      return "active";
    case LifecycleState::kFault:
      return "fault";
    case LifecycleState::kFinalized:
      return "finalized";
  }
  return "unknown";
}

const char* to_string(HalStatus status) {
  switch (status) {
    case HalStatus::kOk:
      return "ok";
    case HalStatus::kWrongState:
      return "not allowed in this lifecycle state";
    case HalStatus::kBadConfig:
      return "bad configuration";
    case HalStatus::kBadCommand:
      return "bad command (size, non-finite or out of range)";
    case HalStatus::kFault:
      return "backend in fault";
    case HalStatus::kDeadlineMiss:
      return "tick deadline already passed";
  }
  return "unknown";
}

const char* to_string(Device device) {
  switch (device) {
    case Device::kNone:
      return "none";
    case Device::kJoint:
      return "joint";
    case Device::kForceSensor:
      return "force-torque sensor";
    case Device::kImu:
      return "IMU";
    case Device::kBus:
      return "bus";
    case Device::kClock:
      return "clock";
    case Device::kBackend:
      return "backend";
  }
  return "unknown";
}

const char* to_string(FaultReason reason) {
  switch (reason) {
    case FaultReason::kNone:
      return "none";
    case FaultReason::kFeedbackLost:
      return "feedback lost";
    case FaultReason::kFeedbackLate:
      return "feedback late";
    case FaultReason::kHeartbeatLost:
      return "heartbeat lost";
    case FaultReason::kDriveFault:
      return "drive fault";
    case FaultReason::kBusError:
      return "bus error frames";
    case FaultReason::kBusOff:
      return "bus off";
    case FaultReason::kOutOfRange:
      return "value out of range";
    case FaultReason::kStale:
      return "stale value";
    case FaultReason::kDuplicate:
      return "duplicated frame";
    case FaultReason::kCorruptFrame:
      return "corrupt frame";
    case FaultReason::kNonFinite:
      return "non-finite value";
    case FaultReason::kFollowingError:
      return "following error";
    case FaultReason::kPhysicsError:
      return "physics error";
  }
  return "unknown";
}

HalStatus check_commands(const Commands& c, int joint_count, const double* position_min_rad,
                         const double* position_max_rad) {
  if (c.count != joint_count || joint_count < 0 || joint_count > kMaxJoints)
    return HalStatus::kBadCommand;
  for (int j = 0; j < joint_count; ++j) {
    const auto i = static_cast<std::size_t>(j);
    if (!std::isfinite(c.position_rad[i])) return HalStatus::kBadCommand;
    if (c.use_velocity_feedforward && !std::isfinite(c.velocity_radps[i]))
      return HalStatus::kBadCommand;
    if (c.use_torque_feedforward && !std::isfinite(c.torque_Nm[i])) return HalStatus::kBadCommand;
    if (position_min_rad && c.position_rad[i] < position_min_rad[j]) return HalStatus::kBadCommand;
    if (position_max_rad && c.position_rad[i] > position_max_rad[j]) return HalStatus::kBadCommand;
  }
  return HalStatus::kOk;
}

}  // namespace hal
