#pragma once
// Floating-base state estimator of the controller: from what the robot's sensors give
// (hal::Readings: encoders, joint velocities, four force-torque sensors, an IMU) to the model's
// configuration q and velocity v, the feet's contact state and the measured contact wrenches.
// Never sees the simulator's ground truth.
//
// Method (one call of estimate() per control tick):
//  * joints: q_j and qd_j from the encoders and the drives' velocities as they are;
//  * base orientation: R_world_base = R_world_imu * R_base_imu^T (IMU frame placement from the
//    model at the current joint positions, so the IMU may sit on any body);
//  * base angular velocity (base frame): omega_b = R_base_imu * gyro;
//  * contact: a foot is in contact when the vertical (world) component of its contact force
//    (ankle FT reading in world axes minus the weight of the part of the foot beyond the
//    sensor) exceeds `contact_on_N`, and stops being when it drops below `contact_off_N`
//    (hysteresis); ContactHints can veto a foot (the scenario says it cannot touch);
//  * base position: a foot that comes into contact is anchored (its sole frame's world
//    position at that tick); each tick the base position is the force-weighted least-squares
//    fit of the anchored soles: p_base = sum_i w_i (anchor_i - R s_i) / sum_i w_i, s_i the sole
//    in the base frame from the joint kinematics, w_i the foot's normal force;
//  * base linear velocity (base frame): the feet in contact do not move, J_sole,i v = 0
//    (linear rows), solved in least squares over the feet for the base linear velocity given
//    the joint velocities and omega_b, then a first-order low-pass filter;
//  * CoM position and velocity from the estimated (q, v) (wbc::compute_com).
//
// Initial convention: at the first call both soles are anchored so that their midpoint is at
// the world origin (z = 0 for flat feet: the world of sim::PhysicsWorld::reset), unless the
// caller gave the anchors with set_initial_anchors().
//
// Weight beyond a sensor: the FT sensors measure the wrench the far side (foot / hand)
// applies on the near side; the contact force is the reading minus m_beyond * g (static: the
// acceleration of the far part is neglected). m_beyond comes from
// EstimatorSettings::mass_beyond_sensor_kg, or (negative setting) from the model: the part of
// the sensor body's equivalent uniform box (same mass and rotational inertia) beyond the
// sensor's xy plane (the side away from the body's joint) plus every child body whose joint
// lies beyond that plane (e.g. the fingers). This is the physical split of sim::PhysicsWorld.
//
// Model / Data split as wbc: Model and EstimatorSettings are const, EstimatorState is the
// workspace. configure_estimator() is configure time; estimate() allocates nothing and never
// throws.
#include <array>
#include <cstdint>

#include "firmware/contact_slots.hpp"  // kFootCount, kHandCount
#include "hal/types.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"

namespace firmware {

enum class EstimatorStatus : uint8_t {
  kOk,
  kNoFootContact,  // no foot in contact: base position held, linear velocity decays to 0
  kNanInput,       // a non-finite reading (nothing updated)
  kBadReadings,    // joint count differs from the model, IMU or ankle FT invalid, bad quaternion
  kStale,          // readings' stamp not newer than the last accepted one (nothing updated)
  kNotConfigured,  // estimate() before a successful configure_estimator()
  kBadModel,       // a frame of the settings is absent from the model
  kBadSettings,    // thresholds (off > on, negative), filter cutoff, masses
};

[[nodiscard]] const char* to_string(EstimatorStatus status);

struct EstimatorSettings {
  // Contact hysteresis on the foot's vertical contact force (world z, N).
  double contact_on_N = 30.0;
  double contact_off_N = 15.0;
  // Low-pass of the base linear velocity: first order, cutoff in Hz (<= 0: no filtering).
  double velocity_cutoff_Hz = 30.0;
  // A gap between two accepted readings longer than this restarts the filter (s).
  double max_gap_s = 0.1;
  // Mass beyond each sensor (hal::ForceSensor order), kg; negative: from the model (see top).
  std::array<double, hal::kForceSensorCount> mass_beyond_sensor_kg{-1.0, -1.0, -1.0, -1.0};
  // Model frames (hal::ForceSensor order for the sensors; right foot first for the soles).
  const char* imu_frame = "IMU";
  std::array<const char*, kFootCount> sole_frames{"R_SOLE", "L_SOLE"};
  std::array<const char*, hal::kForceSensorCount> ft_frames{"R_ANKLE_FT", "L_ANKLE_FT",
                                                            "R_WRIST_FT", "L_WRIST_FT"};
};

// What the scenario expects: a foot whose flag is false is never declared in contact
// (e.g. a swing foot brushing the floor).
struct ContactHints {
  std::array<bool, kFootCount> foot_may_touch{true, true};
};

struct Estimate {
  int64_t time_ns = 0;  // stamp of the readings this estimate comes from
  wbc::Configuration q;
  wbc::VectorV v;  // size nv; base linear and angular velocity in the base frame
  std::array<bool, kFootCount> foot_contact{};
  std::array<double, kFootCount> foot_normal_force_N{};         // world z of the foot contact force
  std::array<wbc::Vector3, kFootCount> foot_contact_force_N{};  // on the robot, world axes
  // Measured wrench [force; torque] of each sensor (hal::ForceSensor order), world axes, about
  // the sensor origin (the far side on the near side, as the reading). Zero when invalid.
  std::array<wbc::Vector6, hal::kForceSensorCount> sensor_wrench_world{};
  std::array<bool, hal::kForceSensorCount> sensor_valid{};
  // Contact force of the environment on each hand (world axes), weight beyond the wrist
  // sensor removed. Zero when the wrist sensor is invalid.
  std::array<wbc::Vector3, kHandCount> hand_contact_force_N{};
  wbc::Vector3 com_m = wbc::Vector3::Zero();
  wbc::Vector3 com_velocity_mps = wbc::Vector3::Zero();
  bool position_held = false;  // no foot in contact: the base position is the last one
};

struct EstimatorState {
  // Configure-time constants.
  bool configured = false;
  int imu_frame = -1;
  std::array<int, kFootCount> sole_frames{-1, -1};
  std::array<int, hal::kForceSensorCount> ft_frames{-1, -1, -1, -1};
  std::array<double, hal::kForceSensorCount> mass_beyond_sensor_kg{};  // used values
  // Run state.
  bool initialized = false;  // a first reading was accepted
  bool initial_anchors_given = false;
  int64_t last_time_ns = 0;
  std::array<bool, kFootCount> contact{};
  std::array<bool, kFootCount> anchored{};
  std::array<wbc::Vector3, kFootCount> anchor_m{};  // sole origins in the world
  wbc::Vector3 base_position_m = wbc::Vector3::Zero();
  wbc::Vector3 filtered_velocity_world_mps = wbc::Vector3::Zero();  // base origin, world axes
  uint32_t stale_count = 0;  // readings rejected as stale since configure
  uint32_t no_contact_ticks = 0;
  // Workspace.
  wbc::Data data;
  wbc::Configuration q;
  wbc::VectorV v;
  wbc::Matrix6V jacobian;
};

// Configure time: resolves the frames, computes the masses beyond the sensors, sizes the
// workspace. Resets the run state.
[[nodiscard]] EstimatorStatus configure_estimator(const wbc::Model& model,
                                                  const EstimatorSettings& settings,
                                                  EstimatorState& state);

// Restarts the run (the next call is a first call again: initial anchors).
void reset_estimator(EstimatorState& state);

// The anchors (world positions of the sole frames, right first) the next first call uses
// instead of the centred convention.
void set_initial_anchors(EstimatorState& state,
                         const std::array<wbc::Vector3, kFootCount>& sole_positions_m);

// One tick. On kOk and kNoFootContact `out` holds the new estimate; on any other status
// neither `out` nor the run state changed (kStale increments stale_count).
[[nodiscard]] EstimatorStatus estimate(const wbc::Model& model, const EstimatorSettings& settings,
                                       EstimatorState& state, const hal::Readings& readings,
                                       const ContactHints& hints, Estimate& out);

}  // namespace firmware
