#include "hal/can/pdo.hpp"

#include <cmath>
#include <cstdlib>

#include "byte_order.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"

namespace hal::can {

using detail::all_zero;
using detail::get_i16;
using detail::get_i32;
using detail::get_u16;
using detail::put_i16;
using detail::put_i32;
using detail::put_u16;

// ---- Units ----

ProtocolStatus quantize_to_i32(double value, double unit, int32_t& out) {
  if (!std::isfinite(value)) return ProtocolStatus::kNonFinite;
  const double q = value / unit;
  // llround's result is representable in int32 exactly when q lies in this half-open range.
  if (!(q > -2147483648.5 && q < 2147483647.5)) return ProtocolStatus::kOutOfRange;
  out = static_cast<int32_t>(std::llround(q));
  return ProtocolStatus::kOk;
}

ProtocolStatus radians_to_counts(double angle_rad, int32_t& counts) {
  return quantize_to_i32(angle_rad, kRadiansPerCount, counts);
}
double counts_to_radians(int32_t counts) { return counts * kRadiansPerCount; }
ProtocolStatus radps_to_counts_per_s(double velocity_radps, int32_t& counts_per_s) {
  return quantize_to_i32(velocity_radps, kRadiansPerCount, counts_per_s);
}
double counts_per_s_to_radps(int32_t counts_per_s) { return counts_per_s * kRadiansPerCount; }

ProtocolStatus torque_Nm_to_per_mille(double torque_Nm, double rated_torque_Nm,
                                      int16_t& per_mille) {
  if (!std::isfinite(torque_Nm)) return ProtocolStatus::kNonFinite;
  if (!std::isfinite(rated_torque_Nm) || !(rated_torque_Nm > 0.0))
    return ProtocolStatus::kOutOfRange;
  const double q = torque_Nm / rated_torque_Nm * kPerMille;
  constexpr double kMax = std::numeric_limits<int16_t>::max();
  if (q >= kMax + 0.5 || q <= -kMax - 0.5) {
    per_mille = static_cast<int16_t>(q > 0 ? kMax : -kMax);
    return ProtocolStatus::kSaturated;
  }
  per_mille = static_cast<int16_t>(std::lround(q));
  return ProtocolStatus::kOk;
}

double per_mille_to_torque_Nm(int16_t per_mille, double rated_torque_Nm) {
  return per_mille * rated_torque_Nm / kPerMille;
}

// ---- Common ----

namespace {

constexpr uint8_t kFrameFormatFlags = CanFrame::kExtended | CanFrame::kRemote | CanFrame::kError;

void start_fd_frame(CanFrame& frame, uint32_t cob_id, int length) {
  frame = CanFrame{};
  frame.id = cob_id;
  frame.len = static_cast<uint8_t>(length);
  frame.flags = CanFrame::kFd | CanFrame::kBrs;
}

bool within_abs(int64_t value, int64_t max_abs) { return value >= -max_abs && value <= max_abs; }

bool is_accepted_mode_display(uint8_t mode) {
  return mode == kModeNone || mode == kModeCyclicSynchronousPosition;
}

ProtocolStatus check_drive_ranges(int32_t position, int32_t velocity, int16_t torque,
                                  const DriveLimits& limits) {
  if (position < limits.position_min_counts || position > limits.position_max_counts ||
      !within_abs(velocity, limits.velocity_max_counts_per_s) ||
      !within_abs(torque, limits.torque_max_per_mille)) {
    return ProtocolStatus::kOutOfRange;
  }
  return ProtocolStatus::kOk;
}

}  // namespace

ProtocolStatus check_pdo_frame(const CanFrame& frame, uint32_t cob_id, int length) {
  if ((frame.flags & kFrameFormatFlags) != 0 || frame.id > 0x7FF) {
    return ProtocolStatus::kBadFrameFormat;
  }
  if (frame.id != cob_id) return ProtocolStatus::kWrongId;
  if (!frame.is_fd()) return ProtocolStatus::kNotFd;
  if (frame.len != length) return ProtocolStatus::kWrongLength;
  return ProtocolStatus::kOk;
}

ProtocolStatus make_drive_limits(double position_lower_rad, double position_upper_rad,
                                 double position_margin_rad, double velocity_max_radps,
                                 int16_t torque_max_per_mille, DriveLimits& limits) {
  if (!std::isfinite(position_lower_rad) || !std::isfinite(position_upper_rad) ||
      !std::isfinite(position_margin_rad) || !std::isfinite(velocity_max_radps)) {
    return ProtocolStatus::kNonFinite;
  }
  if (position_lower_rad > position_upper_rad || position_margin_rad < 0.0 ||
      velocity_max_radps < 0.0 || torque_max_per_mille < 0) {
    return ProtocolStatus::kOutOfRange;
  }
  DriveLimits out;
  out.torque_max_per_mille = torque_max_per_mille;
  if (const ProtocolStatus s =
          radians_to_counts(position_lower_rad - position_margin_rad, out.position_min_counts);
      s != ProtocolStatus::kOk) {
    return s;
  }
  if (const ProtocolStatus s =
          radians_to_counts(position_upper_rad + position_margin_rad, out.position_max_counts);
      s != ProtocolStatus::kOk) {
    return s;
  }
  if (const ProtocolStatus s =
          radps_to_counts_per_s(velocity_max_radps, out.velocity_max_counts_per_s);
      s != ProtocolStatus::kOk) {
    return s;
  }
  limits = out;
  return ProtocolStatus::kOk;
}

// ---- Drive RPDO1 ----

ProtocolStatus encode_drive_rpdo1(uint8_t node_id, const DriveRpdo1& pdo, CanFrame& frame) {
  if (!is_valid_node_id(node_id)) return ProtocolStatus::kBadNodeId;
  if (!is_valid_sync_counter(pdo.sync_counter)) return ProtocolStatus::kOutOfRange;
  if (pdo.mode != kModeCyclicSynchronousPosition) return ProtocolStatus::kBadEnum;
  start_fd_frame(frame, cob_id_rpdo1(node_id), kDrivePdoBytes);
  uint8_t* d = frame.data.data();
  d[0] = pdo.sync_counter;
  put_u16(d + 1, pdo.controlword);
  d[3] = pdo.mode;
  put_i32(d + 4, pdo.target_position_counts);
  put_i32(d + 8, pdo.velocity_offset_counts_per_s);
  put_i16(d + 12, pdo.torque_offset_per_mille);
  // d[14..15] reserved, 0
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_drive_rpdo1(const CanFrame& frame, uint8_t node_id, const DriveLimits& limits,
                                  DriveRpdo1& pdo) {
  if (!is_valid_node_id(node_id)) return ProtocolStatus::kBadNodeId;
  if (const ProtocolStatus s = check_pdo_frame(frame, cob_id_rpdo1(node_id), kDrivePdoBytes);
      s != ProtocolStatus::kOk) {
    return s;
  }
  const uint8_t* d = frame.data.data();
  if (!all_zero(d + 14, 2)) return ProtocolStatus::kReservedNonZero;
  DriveRpdo1 out;
  out.sync_counter = d[0];
  out.controlword = get_u16(d + 1);
  out.mode = d[3];
  out.target_position_counts = get_i32(d + 4);
  out.velocity_offset_counts_per_s = get_i32(d + 8);
  out.torque_offset_per_mille = get_i16(d + 12);
  if (!is_valid_sync_counter(out.sync_counter)) return ProtocolStatus::kOutOfRange;
  if (out.mode != kModeCyclicSynchronousPosition) return ProtocolStatus::kBadEnum;
  if (const ProtocolStatus s =
          check_drive_ranges(out.target_position_counts, out.velocity_offset_counts_per_s,
                             out.torque_offset_per_mille, limits);
      s != ProtocolStatus::kOk) {
    return s;
  }
  pdo = out;
  return ProtocolStatus::kOk;
}

// ---- Drive TPDO1 ----

ProtocolStatus encode_drive_tpdo1(uint8_t node_id, const DriveTpdo1& pdo, CanFrame& frame) {
  if (!is_valid_node_id(node_id)) return ProtocolStatus::kBadNodeId;
  if (!is_valid_sync_counter(pdo.sync_counter)) return ProtocolStatus::kOutOfRange;
  Cia402State state;
  if (decode_statusword(pdo.statusword, state) != ProtocolStatus::kOk)
    return ProtocolStatus::kBadEnum;
  if (!is_accepted_mode_display(pdo.mode_display)) return ProtocolStatus::kBadEnum;
  start_fd_frame(frame, cob_id_tpdo1(node_id), kDrivePdoBytes);
  uint8_t* d = frame.data.data();
  d[0] = pdo.sync_counter;
  put_u16(d + 1, pdo.statusword);
  d[3] = pdo.mode_display;
  put_i32(d + 4, pdo.position_actual_counts);
  put_i32(d + 8, pdo.velocity_actual_counts_per_s);
  put_i16(d + 12, pdo.torque_actual_per_mille);
  put_u16(d + 14, pdo.error_code);
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_drive_tpdo1(const CanFrame& frame, uint8_t node_id, const DriveLimits& limits,
                                  DriveTpdo1& pdo) {
  if (!is_valid_node_id(node_id)) return ProtocolStatus::kBadNodeId;
  if (const ProtocolStatus s = check_pdo_frame(frame, cob_id_tpdo1(node_id), kDrivePdoBytes);
      s != ProtocolStatus::kOk) {
    return s;
  }
  const uint8_t* d = frame.data.data();
  DriveTpdo1 out;
  out.sync_counter = d[0];
  out.statusword = get_u16(d + 1);
  out.mode_display = d[3];
  out.position_actual_counts = get_i32(d + 4);
  out.velocity_actual_counts_per_s = get_i32(d + 8);
  out.torque_actual_per_mille = get_i16(d + 12);
  out.error_code = get_u16(d + 14);
  if (!is_valid_sync_counter(out.sync_counter)) return ProtocolStatus::kOutOfRange;
  Cia402State state;
  if (decode_statusword(out.statusword, state) != ProtocolStatus::kOk)
    return ProtocolStatus::kBadEnum;
  if (!is_accepted_mode_display(out.mode_display)) return ProtocolStatus::kBadEnum;
  if (const ProtocolStatus s =
          check_drive_ranges(out.position_actual_counts, out.velocity_actual_counts_per_s,
                             out.torque_actual_per_mille, limits);
      s != ProtocolStatus::kOk) {
    return s;
  }
  pdo = out;
  return ProtocolStatus::kOk;
}

namespace {

ProtocolStatus set_drive_numbers(double position_rad, double velocity_radps, double torque_Nm,
                                 double rated_torque_Nm, int32_t& position, int32_t& velocity,
                                 int16_t& torque, bool allow_saturation) {
  int32_t p = 0;
  int32_t v = 0;
  int16_t t = 0;
  if (const ProtocolStatus s = radians_to_counts(position_rad, p); s != ProtocolStatus::kOk)
    return s;
  if (const ProtocolStatus s = radps_to_counts_per_s(velocity_radps, v); s != ProtocolStatus::kOk)
    return s;
  const ProtocolStatus torque_status = torque_Nm_to_per_mille(torque_Nm, rated_torque_Nm, t);
  if (torque_status != ProtocolStatus::kOk &&
      !(allow_saturation && torque_status == ProtocolStatus::kSaturated)) {
    return torque_status;
  }
  position = p;
  velocity = v;
  torque = t;
  return torque_status;
}

}  // namespace

ProtocolStatus set_drive_command_si(double position_rad, double velocity_radps, double torque_Nm,
                                    double rated_torque_Nm, DriveRpdo1& pdo) {
  return set_drive_numbers(position_rad, velocity_radps, torque_Nm, rated_torque_Nm,
                           pdo.target_position_counts, pdo.velocity_offset_counts_per_s,
                           pdo.torque_offset_per_mille, false);
}

ProtocolStatus set_drive_feedback_si(double position_rad, double velocity_radps, double torque_Nm,
                                     double rated_torque_Nm, DriveTpdo1& pdo) {
  return set_drive_numbers(position_rad, velocity_radps, torque_Nm, rated_torque_Nm,
                           pdo.position_actual_counts, pdo.velocity_actual_counts_per_s,
                           pdo.torque_actual_per_mille, true);
}

// ---- Force-torque sensor TPDO1 ----

ProtocolStatus encode_ft_tpdo1(const FtTpdo1& pdo, CanFrame& frame) {
  if (!is_valid_sync_counter(pdo.sync_counter)) return ProtocolStatus::kOutOfRange;
  start_fd_frame(frame, cob_id_tpdo1(kFtSensorNodeId), kFtPdoBytes);
  uint8_t* d = frame.data.data();
  d[0] = pdo.sync_counter;
  d[1] = pdo.valid ? kFtStatusValid : 0;
  for (int i = 0; i < 3; ++i) {
    put_i32(d + 4 + 4 * i, pdo.force_mN[i]);
    put_i32(d + 16 + 4 * i, pdo.torque_100uNm[i]);
  }
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_ft_tpdo1(const CanFrame& frame, const FtSensorRange& range, FtTpdo1& pdo) {
  if (const ProtocolStatus s = check_pdo_frame(frame, cob_id_tpdo1(kFtSensorNodeId), kFtPdoBytes);
      s != ProtocolStatus::kOk) {
    return s;
  }
  const uint8_t* d = frame.data.data();
  if ((d[1] & ~kFtStatusValid) != 0 || !all_zero(d + 2, 2) || !all_zero(d + 28, 4)) {
    return ProtocolStatus::kReservedNonZero;
  }
  FtTpdo1 out;
  out.sync_counter = d[0];
  out.valid = (d[1] & kFtStatusValid) != 0;
  for (int i = 0; i < 3; ++i) {
    out.force_mN[i] = get_i32(d + 4 + 4 * i);
    out.torque_100uNm[i] = get_i32(d + 16 + 4 * i);
  }
  if (!is_valid_sync_counter(out.sync_counter)) return ProtocolStatus::kOutOfRange;
  if (out.valid) {
    for (int i = 0; i < 3; ++i) {
      if (!within_abs(out.force_mN[i], range.force_max_mN) ||
          !within_abs(out.torque_100uNm[i], range.torque_max_100uNm)) {
        return ProtocolStatus::kOutOfRange;
      }
    }
  }
  pdo = out;
  return ProtocolStatus::kOk;
}

ProtocolStatus set_ft_si(const std::array<double, 3>& force_N,
                         const std::array<double, 3>& torque_Nm, FtTpdo1& pdo) {
  std::array<int32_t, 3> f{};
  std::array<int32_t, 3> t{};
  for (int i = 0; i < 3; ++i) {
    if (const ProtocolStatus s = quantize_to_i32(force_N[i], kNewtonsPerWireUnit, f[i]);
        s != ProtocolStatus::kOk) {
      return s;
    }
    if (const ProtocolStatus s = quantize_to_i32(torque_Nm[i], kNewtonMetresPerWireUnit, t[i]);
        s != ProtocolStatus::kOk) {
      return s;
    }
  }
  pdo.force_mN = f;
  pdo.torque_100uNm = t;
  return ProtocolStatus::kOk;
}

void get_ft_si(const FtTpdo1& pdo, std::array<double, 3>& force_N,
               std::array<double, 3>& torque_Nm) {
  for (int i = 0; i < 3; ++i) {
    force_N[i] = pdo.force_mN[i] * kNewtonsPerWireUnit;
    torque_Nm[i] = pdo.torque_100uNm[i] * kNewtonMetresPerWireUnit;
  }
}

// ---- IMU TPDO1 ----

namespace {

bool is_unit_quaternion(const std::array<int32_t, 4>& q30) {
  double norm2 = 0.0;
  for (const int32_t c : q30) {
    const double x = c * kQuaternionPerWireUnit;
    norm2 += x * x;
  }
  return std::fabs(std::sqrt(norm2) - 1.0) <= kQuaternionNormTolerance;
}

}  // namespace

ProtocolStatus encode_imu_tpdo1(const ImuTpdo1& pdo, CanFrame& frame) {
  if (!is_valid_sync_counter(pdo.sync_counter)) return ProtocolStatus::kOutOfRange;
  if (pdo.valid && !is_unit_quaternion(pdo.orientation_q30)) return ProtocolStatus::kOutOfRange;
  start_fd_frame(frame, cob_id_tpdo1(kImuNodeId), kImuPdoBytes);
  uint8_t* d = frame.data.data();
  d[0] = pdo.sync_counter;
  d[1] = pdo.valid ? kImuStatusValid : 0;
  for (int i = 0; i < 4; ++i) put_i32(d + 4 + 4 * i, pdo.orientation_q30[i]);
  for (int i = 0; i < 3; ++i) {
    put_i32(d + 20 + 4 * i, pdo.angular_velocity_uradps[i]);
    put_i32(d + 32 + 4 * i, pdo.specific_force_10umps2[i]);
  }
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_imu_tpdo1(const CanFrame& frame, const ImuRange& range, ImuTpdo1& pdo) {
  if (const ProtocolStatus s = check_pdo_frame(frame, cob_id_tpdo1(kImuNodeId), kImuPdoBytes);
      s != ProtocolStatus::kOk) {
    return s;
  }
  const uint8_t* d = frame.data.data();
  if ((d[1] & ~kImuStatusValid) != 0 || !all_zero(d + 2, 2) || !all_zero(d + 44, 4)) {
    return ProtocolStatus::kReservedNonZero;
  }
  ImuTpdo1 out;
  out.sync_counter = d[0];
  out.valid = (d[1] & kImuStatusValid) != 0;
  for (int i = 0; i < 4; ++i) out.orientation_q30[i] = get_i32(d + 4 + 4 * i);
  for (int i = 0; i < 3; ++i) {
    out.angular_velocity_uradps[i] = get_i32(d + 20 + 4 * i);
    out.specific_force_10umps2[i] = get_i32(d + 32 + 4 * i);
  }
  if (!is_valid_sync_counter(out.sync_counter)) return ProtocolStatus::kOutOfRange;
  if (out.valid) {
    if (!is_unit_quaternion(out.orientation_q30)) return ProtocolStatus::kOutOfRange;
    for (int i = 0; i < 3; ++i) {
      if (!within_abs(out.angular_velocity_uradps[i], range.angular_velocity_max_uradps) ||
          !within_abs(out.specific_force_10umps2[i], range.specific_force_max_10umps2)) {
        return ProtocolStatus::kOutOfRange;
      }
    }
  }
  pdo = out;
  return ProtocolStatus::kOk;
}

ProtocolStatus set_imu_si(const std::array<double, 4>& orientation_wxyz,
                          const std::array<double, 3>& angular_velocity_radps,
                          const std::array<double, 3>& specific_force_mps2, ImuTpdo1& pdo) {
  std::array<int32_t, 4> q{};
  std::array<int32_t, 3> w{};
  std::array<int32_t, 3> a{};
  for (int i = 0; i < 4; ++i) {
    if (const ProtocolStatus s = quantize_to_i32(orientation_wxyz[i], kQuaternionPerWireUnit, q[i]);
        s != ProtocolStatus::kOk) {
      return s;
    }
  }
  if (!is_unit_quaternion(q)) return ProtocolStatus::kOutOfRange;
  for (int i = 0; i < 3; ++i) {
    if (const ProtocolStatus s =
            quantize_to_i32(angular_velocity_radps[i], kRadiansPerSecondPerWireUnit, w[i]);
        s != ProtocolStatus::kOk) {
      return s;
    }
    if (const ProtocolStatus s =
            quantize_to_i32(specific_force_mps2[i], kMetresPerSecond2PerWireUnit, a[i]);
        s != ProtocolStatus::kOk) {
      return s;
    }
  }
  pdo.orientation_q30 = q;
  pdo.angular_velocity_uradps = w;
  pdo.specific_force_10umps2 = a;
  return ProtocolStatus::kOk;
}

void get_imu_si(const ImuTpdo1& pdo, std::array<double, 4>& orientation_wxyz,
                std::array<double, 3>& angular_velocity_radps,
                std::array<double, 3>& specific_force_mps2) {
  for (int i = 0; i < 4; ++i) orientation_wxyz[i] = pdo.orientation_q30[i] * kQuaternionPerWireUnit;
  for (int i = 0; i < 3; ++i) {
    angular_velocity_radps[i] = pdo.angular_velocity_uradps[i] * kRadiansPerSecondPerWireUnit;
    specific_force_mps2[i] = pdo.specific_force_10umps2[i] * kMetresPerSecond2PerWireUnit;
  }
}

}  // namespace hal::can
