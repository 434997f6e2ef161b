#pragma once
// The CAN master's pure conversions between the HAL's SI values and the drives' wire values:
// a joint's configuration (rated torque, software limits, feedback ranges), its command
// (RPDO1 fields) and its feedback (TPDO1 -> rad, rad/s, N m). No socket, no heap.
#include <cstdint>

#include "hal/can/can_master_config.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "hal/can/sdo_client.hpp"

namespace hal::can {

// What the master knows about one drive after configuration.
struct DriveChannel {
  uint8_t node_id = 0;
  double rated_torque_Nm = 0.0;  // exactly what the drive was given (mN m / 1000)
  DriveLimits feedback_limits{};
  DriveSdoParams sdo{};
};

// From the joint's SI limits and the master's configuration. kOutOfRange / kNonFinite for
// limits that are not finite, lower > upper, a non-positive effort or one beyond u32 mN m.
[[nodiscard]] ProtocolStatus make_drive_channel(uint8_t node_id, const CanJointSpec& joint,
                                                const CanMasterConfig& config,
                                                DriveChannel& channel);

// A command's numeric RPDO1 fields from SI values: position always; velocity / torque offsets
// only when their flag is set (else 0). `pdo` untouched on failure (also for a torque offset
// beyond the int16 per mille range: never sent clipped).
[[nodiscard]] ProtocolStatus command_to_wire(double position_rad, double velocity_radps,
                                             double torque_Nm, bool use_velocity, bool use_torque,
                                             double rated_torque_Nm, DriveRpdo1& pdo);

// The RPDO1 of cycle `counter` with `controlword` and the targets of `targets` (mode CSP).
[[nodiscard]] ProtocolStatus encode_drive_command(uint8_t node_id, uint8_t counter,
                                                  uint16_t controlword, const DriveRpdo1& targets,
                                                  CanFrame& frame);

struct DriveFeedbackSi {
  double position_rad = 0.0;
  double velocity_radps = 0.0;
  double torque_Nm = 0.0;
};
[[nodiscard]] DriveFeedbackSi drive_feedback_si(const DriveTpdo1& pdo, double rated_torque_Nm);

// Operation enabled and no fault / following error bit: the drive follows its target.
[[nodiscard]] bool statusword_follows(uint16_t statusword);
// The CiA 402 state of a statusword, kFault for a pattern in no state.
[[nodiscard]] Cia402State statusword_state(uint16_t statusword);

}  // namespace hal::can
