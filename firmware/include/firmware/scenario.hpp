#pragma once
// The paper's experiments (section V) as a fixed-size finite-state machine that edits the
// controller's task set each tick: which contacts exist, their ramped normal-force bounds, the
// force targets of the regulated hand contacts, and the frame tasks that move the palms. The
// phase sequence, its durations and every setting come from a scenario file read at configure
// time (scenario_file.hpp); the shipped ones (firmware/scenarios/) are:
//
//  force-regulation: stand 1 s; right palm 8 cm above the table at (0.40, -0.30) facing down,
//    a guarded descent until the wrist sensor feels the table, contact added (normal axis free, force bound 0 -> max and target
//    0 -> 50 N over 1 s), hold, cosine 50 -> 17 -> 50 N, ramp to 0 N, contact removed (a frame
//    task holds the palm), the palm leaves upwards.
//  push-box (12.5 kg box): the right palm on the table regulated to 37.5 N; the left palm on
//    the box side (0.40 ahead, 0.30 left, 0.85 high) regulated to 26 N; the box pushed 15 cm
//    forward; the CoM brought back over the feet (the reach and the push leave it ahead of the
//    toes, held by the hands); left then right contacts ramped to 0 N and removed.
//  push-light-box: the same with a 7.5 kg box, the left palm regulated to 15.6 N (26 N scaled
//    by the box weight: the paper's 26 N is above this box's sliding friction, see box_force_N).
//
// Pushing: the left contact's normal (surface z = -x world) becomes a constrained axis whose
// reference velocity (world +x) follows a smooth-step of 15 cm; the admittance task on that
// contact is removed for the push (a force task on a constrained axis is rejected by the
// controller) and restarts from rest afterwards (ScenarioEvents::force_task_restarted). The
// force during the push is whatever the box's friction needs; the right hand stays regulated.
//
// The CoM has no position target outside the recentring (a damping-only ComTask): the balance
// region bounds it and the paper's CoM
// admittance task (section IV-B) moves it where the force of the regulated hand of the current
// phase needs it (the right hand during the push). While a contact's force bound ramps out the
// region is recomputed with a bound a little ahead of the ramp, so the region shrinks
// continuously and the CoM admittance (target force falling) and the planes bring the CoM back
// over the remaining contacts before the contact is gone.
//
// The push follows the measured palm (encoders): its reference velocity adds a feedback on the
// palm's measured advance, so that the servo compliance under the box's friction does not
// shorten the 15 cm. update() allocates nothing.
#include <array>
#include <cstdint>
#include <string_view>

#include "balance/fixed_vector.hpp"
#include "wbc/controller.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"
#include "wbc/surfaces.hpp"

namespace firmware {

enum class Phase : uint8_t {
  kStand,
  kRightApproach,  // frame task to approach_offset_m above the table
  kRightDescend,   // guarded descent: down until the wrist sensor feels the table
  kRightRampIn,    // contact added, bound and target ramp up
  kRightHold,      // target constant
  kRightCosine,    // scenario 1: target follows a cosine 50 -> 17 -> 50 N
  kLeftApproach,
  kLeftDescend,  // guarded: towards the box side until the wrist sensor feels it
  kLeftRampIn,
  kLeftHold,
  kPush,      // left normal constrained, reference velocity +x
  kRecentre,  // both hands regulated, a CoM task brings the CoM back over the feet
  kLeftRampOut,
  kLeftLeave,  // contact removed, frame task backs off
  kRightRampOut,
  kRightLeave,  // contact removed, frame task lifts the palm
  kDone,
  // Safe behaviour after a detected fault (enter_safe_mode): the script has stopped.
  kSafeRecentre,  // hands held where they are (normal constrained), CoM over the feet
  kSafeRelease,   // the hands' force bounds ramp to 0
  kSafeHold,      // hand contacts removed, palms and posture held
};
inline constexpr int kPhaseCount = 20;
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames = {
    "stand",        "right_approach", "right_descend", "right_ramp_in", "right_hold",
    "right_cosine", "left_approach",  "left_descend",  "left_ramp_in",  "left_hold",
    "push",         "recentre",       "left_ramp_out", "left_leave",    "right_ramp_out",
    "right_leave",  "done",           "safe_recentre", "safe_release",  "safe_hold"};
[[nodiscard]] const char* to_string(Phase phase);

// Hand indices (0 right, 1 left), as EstimatorState / Estimate::hand_contact_force_N.
// Every value comes from the scenario file (scenario_file.hpp: one JSON key per field, all
// required); the zeros here are only what a default-constructed struct holds.
struct ScenarioSettings {
  double table_height_m = 0.0;
  double right_x_m = 0.0, right_y_m = 0.0;  // palm target on the table
  double box_side_x_m = 0.0, box_y_m = 0.0, box_z_m = 0.0;
  double approach_offset_m = 0.0;  // above the table / before the box side
  double box_standoff_m = 0.0;     // where the left descend's nominal path meets the box side
                                   // (its search goes on past it, descend_overtravel_m)
  // Guarded descent (kRightDescend, kLeftDescend): the palm moves along the contact normal at
  // descend_speed_mps from where the approach left it, at descend_contact_speed_mps from
  // descend_slow_band_m before the nominal contact on, until the hand's force along the normal
  // (tared at the descent's start) exceeds contact_detect_N; it stops there and the phase ends
  // (the ramp-in starts from the sensed contact). The search goes at most descend_overtravel_m
  // past the nominal contact; no contact by then, or by the phase's end (its duration is the
  // timeout), is a detected fault (MonitorFault::kContactNotFound) and the safe behaviour.
  double descend_speed_mps = 0.0;
  double descend_contact_speed_mps = 0.0;
  double descend_slow_band_m = 0.0;
  double descend_overtravel_m = 0.0;
  double contact_detect_N = 0.0;
  double right_hand_force_N = 0.0;  // the right hand's regulated force (on the table)
  double cosine_min_force_N = 0.0;  // kRightCosine: target cosine right_hand_force_N -> this
  double cosine_period_s = 0.0;
  // The left hand's regulated force (on the box). push-light-box.json: 15.6, 26 N scaled by
  // the box weight (7.5 / 12.5), the same ratio to the box's sliding friction as push-box's
  // (the simulator's mu 0.24: 17.7 N for 7.5 kg). The paper keeps 26 N there, which the light
  // box cannot resist (it slides away, the force stays at its friction); set 26 to run that.
  double box_force_N = 0.0;
  double push_distance_m = 0.0;
  double push_duration_s = 0.0;
  double bound_factor = 0.0;  // max normal-force bound = factor x the largest target
  double friction = 0.0;      // palm contacts (the simulator's robot-table / robot-box mu)
  double foot_friction = 0.0;
  // Admittance of the regulated contacts (see wbc::ForceAdmittanceTask).
  double admittance_mps_per_N = 0.0;
  // The paper's CoM admittance task (wbc::ComAdmittanceTask) on the current regulated hand.
  // com_admittance is not in the file: it is LoopConfig::com_admittance.
  bool com_admittance = true;
  double com_admittance_gain = 0.0;  // k_ad
  // Push: feedback on the measured palm advance (1/s) and its velocity clamp (m/s).
  double push_feedback_per_s = 0.0;
  double push_max_velocity_mps = 0.0;
  // Region of a ramp-out: force bound this far ahead of the ramp (covers the recompute period
  // and the worker's latency).
  double ramp_out_region_lead_s = 0.0;
  // Recentring before the hands leave (box scenarios): the CoM goes from where the push left it
  // (well ahead of the toes, held by the hands) to above the feet centre, plus this offset
  // forward, in recentre_duration_s, then stays there.
  double recentre_duration_s = 0.0;
  double recentre_forward_offset_m = 0.0;
  double recentre_stiffness = 0.0, recentre_damping = 0.0, recentre_weight = 0.0;
  // Safe mode: recentring and release durations.
  double safe_recentre_s = 0.0, safe_release_s = 0.0;
  // ... and during the release the palms back off along their normal this far (position only:
  // the force sensors may be what failed).
  double safe_retreat_m = 0.0;
  // ... and the hold lasts this long before the scenario reports done (the loop: kSafeStop).
  double safe_hold_s = 0.0;
  // Damping-only CoM task when neither the recentring nor the CoM admittance runs.
  double com_damping_per_s = 0.0, com_damping_weight = 0.0;
  // Frame tasks moving the palms.
  double frame_stiffness = 0.0, frame_damping = 0.0;
  double leave_distance_m = 0.0;
};

// One phase of the script and how long it lasts.
struct ScenarioStep {
  Phase phase = Phase::kDone;
  double duration_s = 0.0;
};
inline constexpr int kScenarioStepCapacity = 32;
inline constexpr std::size_t kScenarioNameCapacity = 48;
// A palm move (approach, descend, leave) ends this long before its phase, so those phases last
// longer than this (the scenario reader checks it).
inline constexpr double kMoveSettle_s = 0.5;

// The simulated world the scenario is written for (the simulation backend builds it; the
// controller never reads it).
struct ScenarioWorld {
  double box_mass_kg = 0.0;
};

// A whole scenario, as read from its file at configure time (scenario_file.hpp): the phase
// sequence (ending with kDone, which the reader appends), the settings and the world.
struct ScenarioScript {
  std::array<char, kScenarioNameCapacity> name{};   // the file's "name" (push-box), for logs
  std::array<char, kScenarioNameCapacity> title{};  // the log header and summary title
  balance::FixedVector<ScenarioStep, kScenarioStepCapacity> steps;
  ScenarioSettings settings;
  ScenarioWorld world;
};

// What changed this tick (the loop schedules the region and the logs from it).
struct ScenarioEvents {
  bool contact_set_changed = false;  // a contact was added or removed (or its axes changed)
  bool ramping = false;  // a contact's force bound or position changes: recompute the region
  bool force_task_restarted = false;  // a force task of the same contact frame came back
  // A guarded descent ended without contact (hand 0 right, 1 left; the depth searched past
  // the nominal contact in contact_not_found_depth_m): the step latches kContactNotFound.
  bool contact_not_found = false;
  int contact_not_found_hand = -1;
  double contact_not_found_depth_m = 0.0;
  bool done = false;
};

struct ScenarioState {
  // Configure-time constants.
  balance::FixedVector<ScenarioStep, kScenarioStepCapacity> steps;  // ends with kDone
  ScenarioSettings settings;
  std::array<int, 4> surface_frames{-1, -1, -1, -1};  // ContactSlot order: rf, lf, rh, lh
  // Run state.
  int step = 0;  // index in the phase sequence
  double phase_start_s = 0.0;
  bool entered = false;
  wbc::Isometry3 move_start = wbc::Isometry3::Identity();
  wbc::Isometry3 move_target = wbc::Isometry3::Identity();
  double move_duration_s = 1.0;
  int move_frame = -1;
  double push_start_x_m = 0.0;
  // A phase that ends on an event (a guarded descent's contact): its end time, < 0 when none.
  double phase_end_s = -1.0;
  // Guarded descent: the normal-force tare (mean of the first ticks), its sample count, the
  // consecutive ticks above the detection threshold, and where the nominal contact is along
  // the search (m from the descent's start).
  double descend_tare_N = 0.0;
  int descend_tare_samples = 0;
  int descend_contact_ticks = 0;
  double descend_nominal_m = 0.0;
  double descend_distance_m = 0.0;  // the whole search, to descend_overtravel_m past it
  // The table height the right palm sensed minus the plan's (0 before it did): the box on the
  // table is as much higher, and so is the left palm's target on its side.
  double sensed_table_dz_m = 0.0;
  // Per hand (0 right, 1 left): the force target and whether it is regulated outside its own
  // ramps (the summary's force error and the contact monitor count these ticks).
  std::array<double, 2> target_force_N{};
  std::array<bool, 2> regulated{};
  // Hands whose force bound ramps out: the max normal-force bound their region uses (the
  // ramp's bound ramp_out_region_lead_s ahead); kNoBound (1e300) when no ramp-out.
  std::array<double, 2> hand_region_bound_N{kNoBound, kNoBound};
  static constexpr double kNoBound = 1e300;
  // Safe mode (enter_safe_mode): the time it started and the hands' bounds when it did.
  bool safe = false;
  Phase safe_phase = Phase::kSafeRecentre;
  double safe_start_s = 0.0;
  std::array<double, 2> safe_bound_N{};
  // Push: the measured palm x at its start.
  double push_measured_start_x_m = 0.0;
  // Recentring (box scenarios, from kRecentre to the end): the CoM task's start and goal.
  bool recentring = false;
  double recentre_start_s = 0.0;
  wbc::Vector3 recentre_from_m = wbc::Vector3::Zero();
  wbc::Vector3 recentre_to_m = wbc::Vector3::Zero();
};

// What the scenario reads from the sensors (through the estimate), hand order 0 right, 1 left:
// the measured palm positions and the environment's force on each hand (world axes).
struct ScenarioMeasurements {
  std::array<wbc::Vector3, 2> palm_m{wbc::Vector3::Zero(), wbc::Vector3::Zero()};
  std::array<wbc::Vector3, 2> hand_force_N{wbc::Vector3::Zero(), wbc::Vector3::Zero()};
  // Not a measurement: the CoM of the command state (the last controller output), where a
  // recentring CoM task starts from.
  wbc::Vector3 command_com_m = wbc::Vector3::Zero();
};

// Surface indices in the SurfaceSet (RightFoot, LeftFoot, RightHand, LeftHand).
struct ScenarioSurfaces {
  std::array<int, 4> index{-1, -1, -1, -1};
};

// Configure time: copies the script's steps and settings and resolves the surfaces.
// False when a surface is missing or the script has no kDone at its end.
[[nodiscard]] bool configure_scenario(const ScenarioScript& script, const wbc::SurfaceSet& surfaces,
                                      ScenarioState& state, ScenarioSurfaces& surface_index);
void start_scenario(const wbc::SurfaceSet& surfaces, const ScenarioSurfaces& si,
                    ScenarioState& state, wbc::ControllerInput& input);

// One tick at controller time `t_s`. `data` holds forward_kinematics of the command state
// (input.q, input.v). Edits input.contacts / force_tasks / frame_tasks / com_admittance.
[[nodiscard]] ScenarioEvents update_scenario(const wbc::Model& model, const wbc::Data& data,
                                             const wbc::SurfaceSet& surfaces,
                                             const ScenarioSurfaces& si,
                                             const ScenarioMeasurements& measured, double t_s,
                                             ScenarioState& state, wbc::ControllerInput& input);

// After a detected fault: the script stops and the safe behaviour starts at `t_s` (see
// Phase::kSafe*): regulated hands stop regulating and keep their place, the CoM goes over the
// feet (safe_recentre_s), then the hands' force bounds ramp to 0 (safe_release_s) and the
// hand contacts are removed, the palms held by frame tasks. A palm that was moving free (a
// frame task, no contact) is held where the encoders put it, safe_retreat_m higher. Idempotent.
void enter_safe_mode(const wbc::Model& model, const wbc::Data& data,
                     const ScenarioMeasurements& measured, double t_s, ScenarioState& state,
                     wbc::ControllerInput& input);

[[nodiscard]] Phase current_phase(const ScenarioState& state);
// Total scripted duration (s).
[[nodiscard]] double scenario_duration_s(const ScenarioScript& script);

// Smooth 0 -> 1 over [0, 1] (C1 smooth-step), clamped.
[[nodiscard]] double smooth_step(double u);

}  // namespace firmware
