#pragma once
// Input monitor of the control loop: detects bad inputs and faults each tick (non-finite
// readings, frozen or stale sensors, force spikes and out-of-range wrenches, lost or unexpected
// contacts, QP failures) so the loop can go to its safe behaviour and log why. Detection only:
// the monitor reports the first fault of a tick (fixed check order below) and counts every
// detection; latching and the reaction are the caller's.
//
// Per tick the loop calls, in any order:
//   monitor_readings(settings, state, readings, &event)        the HAL's readings
//   monitor_contacts(settings, state, expected, measured, t, &event)  contact forces
//   monitor_controller(settings, state, outcome, status, t, &event)   the QP's outcome
// Each returns MonitorFault::kNone or the first fault it found, with the event filled.
//
// Checks of monitor_readings, in this order (all of them run every tick, so the histories and
// counters stay consistent; only the first fault is returned):
//  1. joint count outside [0, kMaxJoints] or different from settings.joint_count (> 0);
//  2. non-finite values: joint positions, velocities, torques (when available), every valid
//     force-torque reading, the IMU when valid;
//  3. stale stamps: a device whose stamp does not advance for `stale_ticks` consecutive ticks,
//     or whose stamp is older than readings.time_ns by more than `max_stamp_age_ns`. Joints are
//     checked through their stamp only (a still joint may repeat a quantized encoder value);
//  4. a force-torque sensor or the IMU invalid for `invalid_ticks` consecutive ticks;
//  5. out of range: a force (torque) component of a valid FT reading beyond the sensor's
//     range, an IMU quaternion that is not unit, a gyro / accelerometer reading beyond range;
//  6. force spike: |F(t) - F(t - 1)| (3D force, consecutive valid finite samples) above the
//     sensor's per-tick threshold;
//  7. frozen: every value of a valid FT sensor (6) or of the IMU (10) bit-identical to the
//     previous tick's for `frozen_ticks` consecutive ticks (real sensors always show noise).
// A non-finite or invalid sample clears that sensor's history (no spike against a value from
// before the gap).
//
// monitor_contacts, per contact slot (rf, lf, rh, lh: the order of hal::ForceSensor and of
// firmware::ContactSlot): an expected contact whose measured normal force stays below
// `contact_lost_fraction` x its expected minimum for `contact_lost_ticks` consecutive ticks is
// lost; a contact not expected whose measured normal force stays above its
// `unexpected_contact_N` for `unexpected_contact_ticks` is unexpected; a non-finite measured
// force is kNanReading (device kContact).
//
// monitor_controller: `qp_failure_ticks` consecutive failed ticks give kQpFailure, and so do
// `qp_continued_ticks` consecutive ticks held by the QP's per-tick change budget (continued:
// the QP has given no command yet, its solve goes on next tick). A solved tick ends both runs; a
// failed tick ends a continued run (the working set is dropped).
//
// A condition that persists is reported every tick it holds. No allocation, no exceptions.
#include <array>
#include <cstdint>

#include "hal/types.hpp"

namespace firmware {

inline constexpr int kMonitorContactSlots = 4;  // rf, lf, rh, lh

enum class MonitorStatus : uint8_t {
  kOk,
  kBadSettings,  // a threshold non-finite / non-positive, a tick count < 1, fraction not in (0, 1)
};
[[nodiscard]] const char* to_string(MonitorStatus status);

enum class MonitorFault : uint8_t {
  kNone,
  kNotConfigured,      // a monitor_* call before a successful configure_monitor()
  kBadJointCount,      // readings.joints.count out of range or not the configured count
  kNanReading,         // a non-finite value (value: the offending value)
  kStaleStamp,         // a stamp that does not advance / is too old (value: ticks or age s)
  kSensorInvalid,      // a sensor flagged invalid for invalid_ticks ticks (value: ticks)
  kForceOutOfRange,    // an FT component beyond the sensor range (value: the component)
  kImuOutOfRange,      // non-unit quaternion, gyro or accel beyond range (value: the norm)
  kForceSpike,         // |dF| in one tick above the threshold (value: |dF| N)
  kFrozenSensor,       // values bit-identical for frozen_ticks ticks (value: ticks)
  kContactLost,        // expected contact below its force for the debounce (value: N)
  kUnexpectedContact,  // contact force where none is expected (value: N)
  kQpFailure,          // the whole-body QP failed (value: the controller's status code)
  kContactNotFound,    // not the monitor's: a guarded descent of the scenario found no
                       // surface (device kContact, the hand's slot; value: depth searched m)
};
inline constexpr int kMonitorFaultCount = 14;
[[nodiscard]] const char* to_string(MonitorFault fault);

enum class MonitorDevice : uint8_t { kNone, kJoint, kForceSensor, kImu, kContact, kController };
[[nodiscard]] const char* to_string(MonitorDevice device);

// What a detection says: which device (index: joint, hal::ForceSensor, contact slot; -1 when
// not applicable), when (the readings' time, or the caller's time), and the offending value.
struct MonitorEvent {
  MonitorFault fault = MonitorFault::kNone;
  MonitorDevice device = MonitorDevice::kNone;
  int index = -1;
  int64_t time_ns = 0;
  double value = 0.0;
};

// Defaults for HRP-4 (39 kg, 5 ms loop, ankle and wrist 6-axis FT sensors, a MEMS IMU). The
// closed-loop calibration (tests/firmware/test_input_monitor_sim.cpp) prints the margins of the
// healthy scenario-1 run against these.
struct MonitorSettings {
  // Joint count the readings must carry (0: any count in [0, hal::kMaxJoints]).
  int joint_count = 0;

  // Stale: 4 ticks = 20 ms without a new stamp. The estimator already holds its estimate on a
  // single stale reading; one or two late bus frames are normal on a CAN / EtherCAT bus, four
  // in a row mean the device stopped, and 20 ms of open loop move a joint at 1 rad/s by only
  // 0.02 rad. The age bound is the same 20 ms (a device that advances but lags).
  int stale_ticks = 4;
  int64_t max_stamp_age_ns = 20'000'000;

  // Invalid: 4 ticks (20 ms), as stale. The simulation's FT readings are invalid at the very
  // first tick only (no constraint force before the first physics step).
  int invalid_ticks = 4;

  // Frozen: 20 ticks (100 ms) of bit-identical FT (all 6 values) or IMU (all 10) readings.
  // A live strain-gauge or MEMS channel changes in its last bits every sample; 100 ms is long
  // enough that an accidental repeat of all channels at once is impossible in practice, and
  // short against the 0.2 s contact debounce. Joints are not checked by value (a still joint
  // repeats its quantized encoder value legitimately): their stamp is.
  int frozen_ticks = 20;

  // Spike: |dF| of the 3D force between two consecutive ticks (5 ms). Ankles 300 N: the whole
  // body weight (383 N) moving from one foot to the other takes hundreds of ms in this
  // controller (no walking, no jumps); 300 N in 5 ms is 60 kN/s, beyond any commanded motion,
  // and above the sensor noise by orders of magnitude. Wrists 150 N: the hand force targets are
  // <= 50 N with bounds <= 100 N (2 x target), so even a hand landing on its full bound in one
  // tick stays below; a larger jump is a sensor glitch or an impact.
  std::array<double, hal::kForceSensorCount> spike_N{300.0, 300.0, 150.0, 150.0};

  // Range: per force component, ankles 1500 N (about 4 x body weight, within the rating of
  // ankle-class FT sensors), wrists 400 N (the ATI Mini45 class rates 290-580 N). Torque
  // components: ankles 150 N m (the whole weight at 0.4 m from the sensor, well off the
  // sole), wrists 30 N m (100 N at 0.3 m).
  std::array<double, hal::kForceSensorCount> force_range_N{1500.0, 1500.0, 400.0, 400.0};
  std::array<double, hal::kForceSensorCount> torque_range_Nm{150.0, 150.0, 30.0, 30.0};

  // IMU: the quaternion's norm within 1e-3 of 1 (the estimator uses it as a rotation); gyro
  // and accelerometer within the full scale of a common MEMS unit (2000 deg/s, 16 g).
  double quaternion_norm_tolerance = 1e-3;
  double gyro_range_radps = 34.9;
  double accel_range_mps2 = 157.0;

  // Contact lost: measured normal force below 20% of the expected minimum for 40 ticks
  // (0.2 s). A regulated hand (target >= 10 N) then measures < 2 N: the palm has left the
  // surface, not a tracking error (the regulation error is a few N rms). 0.2 s rides over
  // admittance transients and a bounce at touch-down, and is well below the ~1 s the balance
  // takes to be lost when the CoM is held by a hand that is gone.
  double contact_lost_fraction = 0.2;
  int contact_lost_ticks = 40;

  // Unexpected contact (slot order rf, lf, rh, lh): a foot not expected on the ground above the
  // estimator's contact threshold (30 N); a hand not expected in contact above 35 N. A free
  // hand is not at 0 N: in the healthy scenario-1 run the estimated contact force of the free
  // right hand reaches 17.7 N (norm) during the fast approach with no true contact (the
  // estimator's static weight compensation), the left one 11.9 N; 35 N is 2x that. Debounced
  // 40 ticks (0.2 s) as contact lost: a palm that touches the table at the end of its
  // descent, just before the contact is declared, is not a fault.
  std::array<double, kMonitorContactSlots> unexpected_contact_N{30.0, 30.0, 35.0, 35.0};
  int unexpected_contact_ticks = 40;

  // QP: the loop holds its command on a failed tick already; one failure is reported (the
  // caller decides whether one is enough to enter the safe behaviour).
  int qp_failure_ticks = 1;
  // Ticks held by the QP's per-tick change budget, in a row, that are a fault (the loop sets it
  // from LoopConfig::qp_continued_ticks_limit).
  int qp_continued_ticks = 4;
};

// What the controller's QP gave this tick: a command, no command yet (its per-tick change
// budget was reached; the solve continues next tick) or a failure.
enum class QpOutcome : uint8_t { kSolved, kContinued, kFailed };

// What the controller expects of a contact slot this tick: expected = the controller has the
// contact and needs its force (e.g. a foot in support, a regulated hand with a target >= 10 N);
// min_normal_force_N = the smallest normal force it expects there (> 0 when expected).
struct ContactExpectation {
  bool expected = false;
  double min_normal_force_N = 0.0;
};

// Measured extremes since configure (for logs and for calibrating the settings).
struct MonitorStats {
  uint64_t reading_ticks = 0;
  uint64_t contact_ticks = 0;
  uint64_t controller_ticks = 0;
  // Every detection (first of the tick or not), by MonitorFault.
  std::array<uint32_t, kMonitorFaultCount> detections{};
  std::array<double, hal::kForceSensorCount> max_force_step_N{};   // |dF| per tick
  std::array<double, hal::kForceSensorCount> max_force_abs_N{};    // max |F_k|
  std::array<double, hal::kForceSensorCount> max_torque_abs_Nm{};  // max |T_k|
  std::array<int, hal::kForceSensorCount> max_ft_repeat_ticks{};   // identical run length
  int max_imu_repeat_ticks = 0;
  double max_quaternion_norm_error = 0.0;
  double max_gyro_radps = 0.0;
  double max_accel_mps2 = 0.0;
  int max_joint_stale_ticks = 0;
  std::array<int, hal::kForceSensorCount> max_ft_stale_ticks{};
  int max_imu_stale_ticks = 0;
  int64_t max_stamp_age_ns = 0;
  // Contacts: the smallest measured / expected ratio over expected ticks (1e9: never expected),
  // the longest run below the lost fraction, the largest force where none was expected.
  std::array<double, kMonitorContactSlots> min_contact_ratio{};
  std::array<int, kMonitorContactSlots> max_contact_low_ticks{};
  std::array<double, kMonitorContactSlots> max_unexpected_force_N{};
  std::array<int, kMonitorContactSlots> max_unexpected_ticks{};
  int max_qp_failure_ticks = 0;
  int max_qp_continued_ticks = 0;
};

struct MonitorState {
  bool configured = false;
  bool have_previous = false;  // a previous readings tick exists (stamps to compare with)
  // Joints.
  int64_t joint_stamp_ns = 0;
  int joint_stale_ticks = 0;
  // Force-torque sensors (hal::ForceSensor order).
  std::array<bool, hal::kForceSensorCount> ft_have_sample{};  // a previous valid finite sample
  std::array<hal::ForceTorqueReading, hal::kForceSensorCount> ft_previous{};
  std::array<int64_t, hal::kForceSensorCount> ft_stamp_ns{};
  std::array<bool, hal::kForceSensorCount> ft_have_stamp{};
  std::array<int, hal::kForceSensorCount> ft_stale_ticks{};
  std::array<int, hal::kForceSensorCount> ft_invalid_ticks{};
  std::array<int, hal::kForceSensorCount> ft_repeat_ticks{};
  // IMU.
  bool imu_have_sample = false;
  hal::ImuReading imu_previous;
  int64_t imu_stamp_ns = 0;
  bool imu_have_stamp = false;
  int imu_stale_ticks = 0;
  int imu_invalid_ticks = 0;
  int imu_repeat_ticks = 0;
  // Contacts.
  std::array<int, kMonitorContactSlots> contact_low_ticks{};
  std::array<int, kMonitorContactSlots> unexpected_ticks{};
  // Controller.
  int qp_failure_ticks = 0;
  int qp_continued_ticks = 0;
  MonitorStats stats;
};

// Checks the settings and resets the state (histories, counters, statistics).
[[nodiscard]] MonitorStatus configure_monitor(const MonitorSettings& settings, MonitorState& state);
// Restarts the histories and counters, keeps the configuration (e.g. after a HAL reset).
void reset_monitor(MonitorState& state);

// One tick of readings. `event` may be null.
[[nodiscard]] MonitorFault monitor_readings(const MonitorSettings& settings, MonitorState& state,
                                            const hal::Readings& readings, MonitorEvent* event);

// One tick of contact forces: measured normal force of each slot (N, >= 0 pushing on the robot).
[[nodiscard]] MonitorFault monitor_contacts(
    const MonitorSettings& settings, MonitorState& state,
    const std::array<ContactExpectation, kMonitorContactSlots>& expected,
    const std::array<double, kMonitorContactSlots>& measured_normal_force_N, int64_t time_ns,
    MonitorEvent* event);

// One tick of the controller: the QP's outcome; status_code goes to the event.
[[nodiscard]] MonitorFault monitor_controller(const MonitorSettings& settings, MonitorState& state,
                                              QpOutcome outcome, uint8_t status_code,
                                              int64_t time_ns, MonitorEvent* event);

}  // namespace firmware
