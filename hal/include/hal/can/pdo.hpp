#pragma once
// The process data objects of the HRP-4 CAN protocol (hal/can/PROTOCOL.md), pure encode /
// decode: the drives' RPDO1 (command) and TPDO1 (feedback), the force-torque sensors' TPDO1 and
// the IMU's TPDO1, all CAN FD frames with little-endian fields, and the conversions between SI
// units and the wire units. No heap, no exceptions.
//
// Two layers: the *wire* structs hold the integers of a frame (counts, per mille, mN, ...) and
// encode / decode check the frame (COB-ID, FD, exact length, reserved bytes, codes, ranges);
// the *conversion* functions map SI values to wire integers with rounding to nearest and refuse
// NaN / infinity and values the wire type cannot hold.
#include <array>
#include <cstdint>
#include <limits>

#include "hal/can/can_frame.hpp"
#include "hal/can/protocol_status.hpp"

namespace hal::can {

// ---- Units -----------------------------------------------------------------------------

inline constexpr int32_t kEncoderCountsPerRevolution = 1 << 18;
inline constexpr double kTwoPi = 6.283185307179586476925;
// One encoder count (position) in rad; velocities use the same unit per second.
inline constexpr double kRadiansPerCount = kTwoPi / kEncoderCountsPerRevolution;
inline constexpr double kNewtonsPerWireUnit = 1e-3;                // FT force: mN
inline constexpr double kNewtonMetresPerWireUnit = 1e-4;           // FT torque: 0.1 mN m
inline constexpr double kQuaternionPerWireUnit = 1.0 / (1 << 30);  // IMU orientation: 2^-30
inline constexpr double kRadiansPerSecondPerWireUnit = 1e-6;       // IMU angular velocity: urad/s
inline constexpr double kMetresPerSecond2PerWireUnit = 1e-5;       // IMU specific force: 10 um/s^2
inline constexpr double kPerMille = 1000.0;  // torques: 1/1000 of rated torque

// Rounds value / unit to the nearest integer (halves away from zero). kNonFinite for NaN or
// infinity, kOutOfRange when the result does not fit int32; `out` is untouched on failure.
[[nodiscard]] ProtocolStatus quantize_to_i32(double value, double unit, int32_t& out);

[[nodiscard]] ProtocolStatus radians_to_counts(double angle_rad, int32_t& counts);
[[nodiscard]] double counts_to_radians(int32_t counts);
[[nodiscard]] ProtocolStatus radps_to_counts_per_s(double velocity_radps, int32_t& counts_per_s);
[[nodiscard]] double counts_per_s_to_radps(int32_t counts_per_s);
// Torque in per mille of the rated torque (0x6076). Beyond the int16 range the value is
// clipped to +-32767 and kSaturated returned (the clipped value IS written); kNonFinite for
// NaN / infinity, kOutOfRange for a rated torque that is not finite and positive.
[[nodiscard]] ProtocolStatus torque_Nm_to_per_mille(double torque_Nm, double rated_torque_Nm,
                                                    int16_t& per_mille);
[[nodiscard]] double per_mille_to_torque_Nm(int16_t per_mille, double rated_torque_Nm);

// ---- Common -----------------------------------------------------------------------------

inline constexpr uint8_t kModeNone = 0;  // 0x6061 before a mode is selected
inline constexpr uint8_t kModeCyclicSynchronousPosition = 8;

inline constexpr uint8_t kFtSensorNodeId = 0x30;
inline constexpr uint8_t kImuNodeId = 0x38;

inline constexpr int kDrivePdoBytes = 16;
inline constexpr int kFtPdoBytes = 32;
inline constexpr int kImuPdoBytes = 48;

// Checks shared by all PDO decoders: an 11-bit CAN FD data frame with the expected COB-ID and
// exact length.
[[nodiscard]] ProtocolStatus check_pdo_frame(const CanFrame& frame, uint32_t cob_id, int length);

// ---- Drive RPDO1 (master -> drive, 0x200 + node id) --------------------------------------

struct DriveRpdo1 {
  uint8_t sync_counter = 1;                       // the SYNC (1..240) the command is for
  uint16_t controlword = 0;                       // 0x6040
  uint8_t mode = kModeCyclicSynchronousPosition;  // 0x6060: only CSP is accepted
  int32_t target_position_counts = 0;             // 0x607A
  int32_t velocity_offset_counts_per_s = 0;       // 0x60B1
  int16_t torque_offset_per_mille = 0;            // 0x60B2
};

// ---- Drive TPDO1 (drive -> master, 0x180 + node id) --------------------------------------

struct DriveTpdo1 {
  uint8_t sync_counter = 1;                               // the SYNC (1..240) this sample answers
  uint16_t statusword = 0;                                // 0x6041: must encode a CiA 402 state
  uint8_t mode_display = kModeCyclicSynchronousPosition;  // 0x6061: 0 (none) or 8 (CSP)
  int32_t position_actual_counts = 0;                     // 0x6064
  int32_t velocity_actual_counts_per_s = 0;               // 0x606C
  int16_t torque_actual_per_mille = 0;                    // 0x6077
  uint16_t error_code = 0;                                // 0x603F
};

// Value ranges a drive PDO must satisfy to be used (both directions). The defaults accept every
// value the wire can carry except the asymmetric minimum of the signed types.
struct DriveLimits {
  int32_t position_min_counts = std::numeric_limits<int32_t>::min();
  int32_t position_max_counts = std::numeric_limits<int32_t>::max();
  int32_t velocity_max_counts_per_s = std::numeric_limits<int32_t>::max();  // |v| <= this
  int16_t torque_max_per_mille = std::numeric_limits<int16_t>::max();       // |tau| <= this
};

// Limits from the joint's SI limits: [lower - margin, upper + margin], |v| <= velocity max,
// |tau| <= torque max (per mille of rated). kNonFinite / kOutOfRange for bad inputs (lower >
// upper, negative margin or maxima, values the wire cannot hold); `limits` untouched then.
[[nodiscard]] ProtocolStatus make_drive_limits(double position_lower_rad, double position_upper_rad,
                                               double position_margin_rad,
                                               double velocity_max_radps,
                                               int16_t torque_max_per_mille, DriveLimits& limits);

[[nodiscard]] ProtocolStatus encode_drive_rpdo1(uint8_t node_id, const DriveRpdo1& pdo,
                                                CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_drive_rpdo1(const CanFrame& frame, uint8_t node_id,
                                                const DriveLimits& limits, DriveRpdo1& pdo);
[[nodiscard]] ProtocolStatus encode_drive_tpdo1(uint8_t node_id, const DriveTpdo1& pdo,
                                                CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_drive_tpdo1(const CanFrame& frame, uint8_t node_id,
                                                const DriveLimits& limits, DriveTpdo1& pdo);

// SI -> wire for the numeric fields of a command (counter, controlword and mode untouched);
// the first failing field's status, `pdo` untouched on failure (kSaturated is a failure here:
// a torque offset is never sent clipped).
[[nodiscard]] ProtocolStatus set_drive_command_si(double position_rad, double velocity_radps,
                                                  double torque_Nm, double rated_torque_Nm,
                                                  DriveRpdo1& pdo);
// Likewise for the drive's feedback sample (the emulator's side). Saturated torque is reported
// as kSaturated with the clipped value written (a measured torque beyond the wire range).
[[nodiscard]] ProtocolStatus set_drive_feedback_si(double position_rad, double velocity_radps,
                                                   double torque_Nm, double rated_torque_Nm,
                                                   DriveTpdo1& pdo);

// ---- Force-torque sensor TPDO1 (0x180 + 0x30, 32 bytes) -----------------------------------

enum FtStatusBits : uint8_t { kFtStatusValid = 1u << 0 };  // bits 1..7 reserved

struct FtTpdo1 {
  uint8_t sync_counter = 1;
  bool valid = false;
  std::array<int32_t, 3> force_mN{};       // sensor axes
  std::array<int32_t, 3> torque_100uNm{};  // 0.1 mN m, about the sensor origin
};

struct FtSensorRange {
  int32_t force_max_mN = 5'000'000;       // |f_i| <= 5 kN
  int32_t torque_max_100uNm = 5'000'000;  // |tau_i| <= 500 N m
};

[[nodiscard]] ProtocolStatus encode_ft_tpdo1(const FtTpdo1& pdo, CanFrame& frame);
// Range checks apply to a valid sample only (an invalid one is decoded but never used).
[[nodiscard]] ProtocolStatus decode_ft_tpdo1(const CanFrame& frame, const FtSensorRange& range,
                                             FtTpdo1& pdo);
[[nodiscard]] ProtocolStatus set_ft_si(const std::array<double, 3>& force_N,
                                       const std::array<double, 3>& torque_Nm, FtTpdo1& pdo);
void get_ft_si(const FtTpdo1& pdo, std::array<double, 3>& force_N,
               std::array<double, 3>& torque_Nm);

// ---- IMU TPDO1 (0x180 + 0x38, 48 bytes) -----------------------------------------------------

enum ImuStatusBits : uint8_t { kImuStatusValid = 1u << 0 };  // bits 1..7 reserved

inline constexpr double kQuaternionNormTolerance = 1e-3;  // | |q| - 1 | accepted

struct ImuTpdo1 {
  uint8_t sync_counter = 1;
  bool valid = false;
  std::array<int32_t, 4> orientation_q30{1 << 30, 0, 0, 0};  // w, x, y, z (sensor -> world)
  std::array<int32_t, 3> angular_velocity_uradps{};          // sensor axes
  std::array<int32_t, 3> specific_force_10umps2{};           // sensor axes
};

struct ImuRange {
  int32_t angular_velocity_max_uradps = 34'906'585;  // 2000 deg/s
  int32_t specific_force_max_10umps2 = 15'690'640;   // 16 g
};

[[nodiscard]] ProtocolStatus encode_imu_tpdo1(const ImuTpdo1& pdo, CanFrame& frame);
// Range checks (quaternion norm, rates, specific force) apply to a valid sample only.
[[nodiscard]] ProtocolStatus decode_imu_tpdo1(const CanFrame& frame, const ImuRange& range,
                                              ImuTpdo1& pdo);
// kOutOfRange when | |q| - 1 | > kQuaternionNormTolerance (the quaternion is not normalised).
[[nodiscard]] ProtocolStatus set_imu_si(const std::array<double, 4>& orientation_wxyz,
                                        const std::array<double, 3>& angular_velocity_radps,
                                        const std::array<double, 3>& specific_force_mps2,
                                        ImuTpdo1& pdo);
void get_imu_si(const ImuTpdo1& pdo, std::array<double, 4>& orientation_wxyz,
                std::array<double, 3>& angular_velocity_radps,
                std::array<double, 3>& specific_force_mps2);

}  // namespace hal::can
