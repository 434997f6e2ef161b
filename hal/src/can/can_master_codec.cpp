#include "hal/can/can_master_codec.hpp"

#include <cmath>

namespace hal::can {

ProtocolStatus make_drive_channel(uint8_t node_id, const CanJointSpec& j,
                                  const CanMasterConfig& config, DriveChannel& channel) {
  if (!is_valid_node_id(node_id)) return ProtocolStatus::kBadNodeId;
  if (!std::isfinite(j.effort_max_Nm) || !std::isfinite(j.velocity_max_radps) ||
      !std::isfinite(config.following_error_window_rad)) {
    return ProtocolStatus::kNonFinite;
  }
  // u32 mN m: at most ~4.29e6 N m.
  if (j.effort_max_Nm <= 0.0 || j.effort_max_Nm * 1e3 > 4.0e9 || j.velocity_max_radps < 0.0 ||
      config.following_error_window_rad <= 0.0) {
    return ProtocolStatus::kOutOfRange;
  }
  DriveChannel out;
  out.node_id = node_id;
  const auto rated_mNm = static_cast<uint32_t>(std::llround(j.effort_max_Nm * 1e3));
  if (rated_mNm == 0) return ProtocolStatus::kOutOfRange;
  out.rated_torque_Nm = static_cast<double>(rated_mNm) * 1e-3;
  if (const ProtocolStatus s =
          make_drive_limits(j.lower_rad, j.upper_rad, config.position_margin_rad,
                            j.velocity_max_radps * config.velocity_feedback_factor,
                            config.torque_feedback_max_per_mille, out.feedback_limits);
      s != ProtocolStatus::kOk) {
    return s;
  }
  DriveSdoParams& p = out.sdo;
  p.node_id = node_id;
  p.rated_torque_mNm = rated_mNm;
  if (const ProtocolStatus s = radians_to_counts(j.lower_rad, p.position_min_counts);
      s != ProtocolStatus::kOk) {
    return s;
  }
  if (const ProtocolStatus s = radians_to_counts(j.upper_rad, p.position_max_counts);
      s != ProtocolStatus::kOk) {
    return s;
  }
  int32_t window = 0;
  if (const ProtocolStatus s = radians_to_counts(config.following_error_window_rad, window);
      s != ProtocolStatus::kOk) {
    return s;
  }
  p.following_error_window_counts = static_cast<uint32_t>(window);
  p.producer_heartbeat_ms = static_cast<uint16_t>(config.heartbeat_producer_ns / 1'000'000);
  p.consumer_node_id = kMasterNodeId;
  p.consumer_heartbeat_ms = static_cast<uint16_t>(config.heartbeat_consumer_ns / 1'000'000);
  channel = out;
  return ProtocolStatus::kOk;
}

ProtocolStatus command_to_wire(double position_rad, double velocity_radps, double torque_Nm,
                               bool use_velocity, bool use_torque, double rated_torque_Nm,
                               DriveRpdo1& pdo) {
  DriveRpdo1 out = pdo;
  if (const ProtocolStatus s =
          set_drive_command_si(position_rad, use_velocity ? velocity_radps : 0.0,
                               use_torque ? torque_Nm : 0.0, rated_torque_Nm, out);
      s != ProtocolStatus::kOk) {
    return s;
  }
  pdo = out;
  return ProtocolStatus::kOk;
}

ProtocolStatus encode_drive_command(uint8_t node_id, uint8_t counter, uint16_t controlword,
                                    const DriveRpdo1& targets, CanFrame& frame) {
  DriveRpdo1 p = targets;
  p.sync_counter = counter;
  p.controlword = controlword;
  p.mode = kModeCyclicSynchronousPosition;
  return encode_drive_rpdo1(node_id, p, frame);
}

DriveFeedbackSi drive_feedback_si(const DriveTpdo1& pdo, double rated_torque_Nm) {
  DriveFeedbackSi out;
  out.position_rad = counts_to_radians(pdo.position_actual_counts);
  out.velocity_radps = counts_per_s_to_radps(pdo.velocity_actual_counts_per_s);
  out.torque_Nm = per_mille_to_torque_Nm(pdo.torque_actual_per_mille, rated_torque_Nm);
  return out;
}

Cia402State statusword_state(uint16_t statusword) {
  Cia402State s = Cia402State::kFault;
  if (decode_statusword(statusword, s) != ProtocolStatus::kOk) return Cia402State::kFault;
  return s;
}

bool statusword_follows(uint16_t statusword) {
  return statusword_state(statusword) == Cia402State::kOperationEnabled &&
         (statusword & (kSwFault | kSwFollowingError)) == 0;
}

}  // namespace hal::can
