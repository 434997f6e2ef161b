#include "firmware/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/contact_slots.hpp"
#include "firmware/loop_config.hpp"
#include "hrp4/hrp4.hpp"
#include "scenario_com.hpp"
#include "scenario_safe.hpp"
#include "task_set.hpp"

namespace firmware {
namespace {

constexpr double kRampIn_s = 1.0;  // bound and target ramps
// Guarded descent: the speed ramps up over this time (no step in the palm's velocity); the
// normal force is tared over the first ticks and a contact is this many ticks above the
// threshold (one noisy sample is not a contact); the search ends this long after its travel.
constexpr double kDescendAccel_s = 0.2;
constexpr int kDescendTareTicks = 10;
constexpr int kDescendContactTicks = 2;
constexpr double kDescendSettle_s = 0.25;

using detail::contact_of;
using detail::find_contact;
using detail::find_force_task;
using detail::find_frame_task;
using detail::remove_contact;
using detail::remove_force_task;
using detail::remove_frame_task;

constexpr int kRight = 0, kLeft = 1;

// What a phase of the script does, and to which hand.
enum class HandAction : uint8_t {
  kNone,
  kApproach,
  kDescend,
  kRampIn,
  kHold,
  kCosine,
  kRecentre,
  kPush,
  kRampOut,
  kLeave,
};
struct PhaseRole {
  int hand = kRight;
  HandAction action = HandAction::kNone;
};

PhaseRole role_of(Phase p) {
  switch (p) {
    case Phase::kRightApproach:
      return {kRight, HandAction::kApproach};
    case Phase::kRightDescend:
      return {kRight, HandAction::kDescend};
    case Phase::kRightRampIn:
      return {kRight, HandAction::kRampIn};
    case Phase::kRightHold:
      return {kRight, HandAction::kHold};
    case Phase::kRightCosine:
      return {kRight, HandAction::kCosine};
    case Phase::kRightRampOut:
      return {kRight, HandAction::kRampOut};
    case Phase::kRightLeave:
      return {kRight, HandAction::kLeave};
    case Phase::kLeftApproach:
      return {kLeft, HandAction::kApproach};
    case Phase::kLeftDescend:
      return {kLeft, HandAction::kDescend};
    case Phase::kLeftRampIn:
      return {kLeft, HandAction::kRampIn};
    case Phase::kLeftHold:
      return {kLeft, HandAction::kHold};
    case Phase::kPush:
      return {kLeft, HandAction::kPush};
    case Phase::kRecentre:
      return {kLeft, HandAction::kRecentre};
    case Phase::kLeftRampOut:
      return {kLeft, HandAction::kRampOut};
    case Phase::kLeftLeave:
      return {kLeft, HandAction::kLeave};
    case Phase::kStand:
    case Phase::kDone:
    case Phase::kSafeRecentre:  // not in the script (update_safe)
    case Phase::kSafeRelease:
    case Phase::kSafeHold:
      break;
  }
  return {};
}

// Palm poses of the script (surface frames: z is the force on the robot), `offset_m` off the
// contact.
wbc::Isometry3 right_on_table(const ScenarioState& st, double lift_m) {
  const ScenarioSettings& s = st.settings;
  wbc::Isometry3 p = wbc::Isometry3::Identity();
  // Facing down (surface z up): Rz(+90 deg) of the world, surface y (fingers) towards the robot.
  p.linear() = Eigen::AngleAxisd(M_PI / 2, wbc::Vector3::UnitZ()).toRotationMatrix();
  p.translation() = wbc::Vector3(s.right_x_m, s.right_y_m, s.table_height_m + lift_m);
  return p;
}

// On the box side at the plan's height plus the table height the right palm sensed (the box
// stands on the table).
wbc::Isometry3 left_on_box(const ScenarioState& st, double back_m) {
  const ScenarioSettings& s = st.settings;
  wbc::Isometry3 p = wbc::Isometry3::Identity();
  // Facing the box (surface z = -x), fingers (surface y) down, x = +y: the wrist is 9 cm above
  // the palm, within reach of the shoulder (fingers up would need a 20 cm lean).
  p.linear() << 0, 0, -1,  //
      1, 0, 0,             //
      0, -1, 0;
  p.translation() =
      wbc::Vector3(s.box_side_x_m - back_m, s.box_y_m, s.box_z_m + st.sensed_table_dz_m);
  return p;
}

// The two hands' parts of the script: where the palm makes contact, where its descent ends, and
// the world axis and direction along which it leaves.
struct HandScript {
  wbc::Isometry3 (*contact_pose)(const ScenarioState&, double offset_m);
  double (*descend_offset_m)(const ScenarioSettings&);
  int leave_axis;
  double leave_sign;
  bool turn_first;   // the approach's orientation leads with its height (follow_move)
  double rise_lead;  // the approach reaches its height at 1/rise_lead of the move (follow_move)
};
constexpr HandScript kHandScripts[kHandCount] = {
    // Right: on the table, lifts off upwards.
    // It rises within the first 40 % of its move, before it turns over the table.
    {right_on_table, [](const ScenarioSettings&) { return 0.0; }, 2, 1.0, true, 2.5},
    // Left: on the box side (the descent may end before it), backs off along -x.
    // It rises within the first 2/3 of its move, still at its full height where it passes over
    // the table's edge (x 0.25 m; 98 % of the rise at 0.22 m, the table moved 3 cm). A rise as
    // fast as the right hand's (0.45 m/s, 2.3 m/s^2) lifted the base 3 cm in 0.4 s and swung
    // the regulated right palm's force 37.5 -> 47 N.
    {left_on_box, [](const ScenarioSettings& s) { return s.box_standoff_m; }, 0, -1.0, false, 1.5},
};

double hand_force(const ScenarioState& st, int hand) {
  return hand == kLeft ? st.settings.box_force_N : st.settings.right_hand_force_N;
}

// One tick of the current phase, as the hand actions see it.
struct PhaseTick {
  Phase phase = Phase::kStand;
  PhaseRole role;
  double duration_s = 0.0;
  std::size_t hs = 0;  // role.hand as an index
  int frame = -1;      // the hand's surface frame
  const wbc::Surface* surface = nullptr;
  double force_N = 0.0;  // the hand's force target
  double bound_N = 0.0;  // its max normal-force bound
  bool entering = false;
  double tau_s = 0.0;  // time in the phase
};

// The script's inputs of a hand action.
struct ActionContext {
  const wbc::Model& model;
  const wbc::Data& data;
  const ScenarioMeasurements& measured;
  double t_s;
  const PhaseTick& p;
  ScenarioState& st;
  wbc::ControllerInput& in;
  ScenarioEvents& ev;
};

// A frame task moves the palm from where the command has it to `target` in `move_s`.
void start_move(ActionContext& a, const wbc::Isometry3& target, double move_s) {
  a.st.move_start = wbc::frame_placement(a.model, a.data, a.p.frame);
  a.st.move_target = target;
  a.st.move_duration_s = move_s;
  a.st.move_frame = a.p.frame;
  if (find_frame_task(a.in, a.p.frame) < 0) {
    wbc::FrameTask task;
    task.frame = a.p.frame;
    task.stiffness = a.st.settings.frame_stiffness;
    task.damping = a.st.settings.frame_damping;
    (void)a.in.frame_tasks.push_back(task);
  }
}

// Approach: to approach_offset_m off the contact.
void approach(ActionContext& a) {
  if (!a.p.entering) return;
  const HandScript& script = kHandScripts[a.p.hs];
  start_move(a, script.contact_pose(a.st, a.st.settings.approach_offset_m),
             a.p.duration_s - kMoveSettle_s);
}

// The distance a guarded descent has travelled after `tau_s`: its speed ramps up linearly over
// kDescendAccel_s to descend_speed_mps, drops to descend_contact_speed_mps
// descend_slow_band_m before the nominal contact (a gentler impact where the contact is
// likeliest) and stays there; clamped at the whole search.
double descend_travel_m(const ScenarioState& st, double tau_s) {
  const ScenarioSettings& s = st.settings;
  const double v = s.descend_speed_mps, v_slow = s.descend_contact_speed_mps;
  const double accel_m = 0.5 * v * kDescendAccel_s;
  const double fast_m = std::max(accel_m, st.descend_nominal_m - s.descend_slow_band_m);
  const double fast_end_s = kDescendAccel_s + (fast_m - accel_m) / v;
  double d = 0.0;
  if (tau_s < kDescendAccel_s)
    d = 0.5 * v * tau_s * tau_s / kDescendAccel_s;
  else if (tau_s < fast_end_s)
    d = accel_m + v * (tau_s - kDescendAccel_s);
  else
    d = fast_m + v_slow * (tau_s - fast_end_s);
  return std::min(d, st.descend_distance_m);
}

// How long descend_travel_m takes to the search's end.
double descend_time_s(const ScenarioState& st) {
  const ScenarioSettings& s = st.settings;
  const double v = s.descend_speed_mps;
  const double accel_m = 0.5 * v * kDescendAccel_s;
  const double fast_m = std::max(accel_m, st.descend_nominal_m - s.descend_slow_band_m);
  return kDescendAccel_s + (fast_m - accel_m) / v +
         std::max(0.0, st.descend_distance_m - fast_m) / s.descend_contact_speed_mps;
}

// Guarded descent: from where the approach left the palm along the contact normal, past the
// nominal contact by descend_overtravel_m at most, until the hand's force along the normal
// rises contact_detect_N above its tare (the sensor's bias and the hand's weight error are in
// the tare). On contact the palm stops where the command has it and the phase ends: the ramp-in
// starts from the sensed surface, whatever its true place. No contact by the search's end or
// the phase's: ScenarioEvents::contact_not_found.
void guarded_descend(ActionContext& a) {
  const ScenarioSettings& s = a.st.settings;
  ScenarioState& st = a.st;
  const HandScript& script = kHandScripts[a.p.hs];
  const wbc::Isometry3 nominal = script.contact_pose(st, script.descend_offset_m(s));
  const wbc::Vector3 n = nominal.linear().col(2);  // the surface's normal: its force on the hand
  if (a.p.entering) {
    wbc::Isometry3 deepest = nominal;
    deepest.translation() -= s.descend_overtravel_m * n;
    start_move(a, deepest, 0.0);
    st.descend_nominal_m = n.dot(st.move_start.translation() - nominal.translation());
    st.descend_distance_m = std::max(0.0, st.descend_nominal_m + s.descend_overtravel_m);
    st.move_duration_s = descend_time_s(st);
    st.descend_tare_N = 0.0;
    st.descend_tare_samples = 0;
    st.descend_contact_ticks = 0;
  }
  if (st.phase_end_s >= 0.0) return;  // the contact is found, the phase ends next tick
  const double fn = n.dot(a.measured.hand_force_N[a.p.hs]);
  if (st.descend_tare_samples < kDescendTareTicks) {
    ++st.descend_tare_samples;
    st.descend_tare_N += (fn - st.descend_tare_N) / st.descend_tare_samples;
    return;
  }
  st.descend_contact_ticks =
      fn - st.descend_tare_N > s.contact_detect_N ? st.descend_contact_ticks + 1 : 0;
  if (st.descend_contact_ticks >= kDescendContactTicks) {
    // Stop where the command is; the ramp-in adds the contact there.
    st.move_start = wbc::frame_placement(a.model, a.data, a.p.frame);
    st.move_target = st.move_start;
    st.phase_end_s = a.t_s;
    if (a.p.role.hand == kRight)
      st.sensed_table_dz_m = a.measured.palm_m[a.p.hs].z() - s.table_height_m;
    return;
  }
  const bool searched = a.p.tau_s >= st.move_duration_s + kDescendSettle_s;
  const bool timed_out = a.p.tau_s >= a.p.duration_s - 1.5 * kPeriodS;
  if (searched || timed_out) {
    a.ev.contact_not_found = true;
    a.ev.contact_not_found_hand = a.p.role.hand;
    a.ev.contact_not_found_depth_m = descend_travel_m(st, a.p.tau_s) - st.descend_nominal_m;
  }
}

// The contact added with its normal free (the admittance task's), bound and target ramped up.
void ramp_in(ActionContext& a) {
  const ScenarioSettings& s = a.st.settings;
  if (a.p.entering) {
    remove_frame_task(a.in, a.p.frame);
    a.st.move_frame = -1;
    wbc::ContactConstraint c = contact_of(*a.p.surface, s.friction);
    c.constrained_axes[2] = false;  // the normal is the admittance task's
    c.max_normal_force_N = 0.0;
    (void)a.in.contacts.push_back(c);
    wbc::ForceAdmittanceTask f;
    f.contact = a.in.contacts.size() - 1;
    f.admittance_mps_per_N = s.admittance_mps_per_N;
    (void)a.in.force_tasks.push_back(f);
    a.ev.contact_set_changed = true;
  }
  const double u = smooth_step(a.p.tau_s / kRampIn_s);
  const int c = find_contact(a.in, a.p.frame);
  if (c >= 0) a.in.contacts[c].max_normal_force_N = a.p.bound_N * u;
  a.st.target_force_N[a.p.hs] = a.p.force_N * u;
  a.ev.ramping = a.p.tau_s <= kRampIn_s + 1e-9;
  a.st.regulated[a.p.hs] = a.p.tau_s > kRampIn_s + 1e-9;  // from the ramp's end
}

void hold(ActionContext& a) {
  const int c = find_contact(a.in, a.p.frame);
  if (a.p.entering && c >= 0 && find_force_task(a.in, c) < 0) {
    // Back from a push: the normal is free again, the admittance restarts from rest.
    a.in.contacts[c].constrained_axes[2] = false;
    a.in.contacts[c].reference_velocity.setZero();
    a.in.contacts[c].reference_acceleration.setZero();
    wbc::ForceAdmittanceTask f;
    f.contact = c;
    f.admittance_mps_per_N = a.st.settings.admittance_mps_per_N;
    (void)a.in.force_tasks.push_back(f);
    a.ev.contact_set_changed = true;
    a.ev.force_task_restarted = true;
  }
  a.st.target_force_N[a.p.hs] = a.p.force_N;
  a.st.regulated[a.p.hs] = true;
}

void cosine(ActionContext& a) {
  const ScenarioSettings& s = a.st.settings;
  const double mid = 0.5 * (a.p.force_N + s.cosine_min_force_N);
  const double amp = 0.5 * (a.p.force_N - s.cosine_min_force_N);
  a.st.target_force_N[a.p.hs] = mid + amp * std::cos(2.0 * M_PI * a.p.tau_s / s.cosine_period_s);
  a.st.regulated[a.p.hs] = true;
}

void recentre(ActionContext& a) {
  if (a.p.entering) detail::start_recentring(a.model, a.data, a.measured, a.t_s, a.st);
  // Both forces stay regulated while the CoM goes back.
  a.st.target_force_N[a.p.hs] = a.p.force_N;
  a.st.regulated = {true, true};
}

// The hand's normal becomes a constrained axis whose reference velocity (world +x) follows a
// smooth-step plan of the advance, plus feedback on the measured advance (the servos yield
// under the box's friction).
void push(ActionContext& a) {
  const ScenarioSettings& s = a.st.settings;
  const int c = find_contact(a.in, a.p.frame);
  if (c < 0) return;
  const double palm_x = a.measured.palm_m[a.p.hs].x();
  if (a.p.entering) {
    remove_force_task(a.in, c);
    a.in.contacts[c].constrained_axes[2] = true;
    a.st.regulated[a.p.hs] = false;
    a.st.push_measured_start_x_m = palm_x;
    a.ev.contact_set_changed = true;
  }
  const double tau = a.p.tau_s;
  const double T = s.push_duration_s;
  const double u = std::clamp(tau / T, 0.0, 1.0);
  const double planned = s.push_distance_m * smooth_step(u);
  const double advanced = palm_x - a.st.push_measured_start_x_m;
  const double v_plan = s.push_distance_m / T * 6.0 * u * (1.0 - u);
  const double acc = tau < T ? s.push_distance_m / (T * T) * 6.0 * (1.0 - 2.0 * u) : 0.0;
  const double v = std::clamp(v_plan + s.push_feedback_per_s * (planned - advanced),
                              -s.push_max_velocity_mps, s.push_max_velocity_mps);
  a.in.contacts[c].reference_velocity.setZero();
  a.in.contacts[c].reference_acceleration.setZero();
  a.in.contacts[c].reference_velocity(0) = v;
  a.in.contacts[c].reference_acceleration(0) = acc;
  a.ev.ramping = true;  // the contact moves: the region follows it
}

// Bound and target ramp to 0; the region uses the bound ramp_out_region_lead_s ahead. The
// other hand, if it is still in contact, holds its force meanwhile.
void ramp_out(ActionContext& a) {
  const ScenarioSettings& s = a.st.settings;
  const double tau = a.p.tau_s, duration = a.p.duration_s;
  const double u = 1.0 - smooth_step(tau / duration);
  const int c = find_contact(a.in, a.p.frame);
  if (c >= 0) a.in.contacts[c].max_normal_force_N = a.p.bound_N * u;
  a.st.target_force_N[a.p.hs] = a.p.force_N * u;
  a.st.regulated[a.p.hs] = false;
  a.st.regulated[1 - a.p.hs] = true;
  a.st.hand_region_bound_N[a.p.hs] =
      a.p.bound_N * (1.0 - smooth_step((tau + s.ramp_out_region_lead_s) / duration));
  a.ev.ramping = true;
}

// The contact removed; a frame task takes the palm leave_distance_m away from it.
void leave(ActionContext& a) {
  a.st.regulated[1 - a.p.hs] = true;
  if (!a.p.entering) return;
  remove_contact(a.in, a.p.frame);
  a.st.hand_region_bound_N[a.p.hs] = ScenarioState::kNoBound;
  a.st.target_force_N[a.p.hs] = 0.0;
  a.ev.contact_set_changed = true;
  const HandScript& script = kHandScripts[a.p.hs];
  wbc::Isometry3 target = wbc::frame_placement(a.model, a.data, a.p.frame);
  target.translation()(script.leave_axis) += script.leave_sign * a.st.settings.leave_distance_m;
  start_move(a, target, a.p.duration_s - kMoveSettle_s);
}

void run_hand_action(ActionContext& a) {
  switch (a.p.role.action) {
    case HandAction::kNone:
      break;
    case HandAction::kApproach:
      approach(a);
      break;
    case HandAction::kDescend:
      guarded_descend(a);
      break;
    case HandAction::kRampIn:
      ramp_in(a);
      break;
    case HandAction::kHold:
      hold(a);
      break;
    case HandAction::kCosine:
      cosine(a);
      break;
    case HandAction::kRecentre:
      recentre(a);
      break;
    case HandAction::kPush:
      push(a);
      break;
    case HandAction::kRampOut:
      ramp_out(a);
      break;
    case HandAction::kLeave:
      leave(a);
      break;
  }
}

// The palm's frame task follows its move: smooth position, slerped orientation. Approaches rise
// first (the height leads), and the right palm turns palm-down first too: a straight line from
// the hanging hand to above the table, turning on the way, would catch the fingers on the
// table's edge (the left hand keeps its fingers down: turning it early only shakes the right
// hand's regulation). A guarded descent goes at its constant speed (descend_travel_m).
void follow_move(const PhaseTick& p, const ScenarioState& st, wbc::ControllerInput& in) {
  if (st.move_frame < 0) return;
  const int i = find_frame_task(in, st.move_frame);
  if (i < 0) return;
  const HandAction action = p.role.action;
  const bool moving = action == HandAction::kApproach || action == HandAction::kDescend ||
                      action == HandAction::kLeave;
  const double tau = p.tau_s;
  double u = moving ? smooth_step(tau / st.move_duration_s) : 1.0;
  if (action == HandAction::kDescend)
    u = st.descend_distance_m > 0.0 ? descend_travel_m(st, tau) / st.descend_distance_m : 1.0;
  const double uz =
      action == HandAction::kApproach
          ? smooth_step(std::min(1.0, kHandScripts[p.hs].rise_lead * tau / st.move_duration_s))
          : u;
  const Eigen::Quaterniond q0(st.move_start.linear()), q1(st.move_target.linear());
  wbc::Isometry3 pose = wbc::Isometry3::Identity();
  pose.translation() = (1 - u) * st.move_start.translation() + u * st.move_target.translation();
  pose.translation().z() =
      (1 - uz) * st.move_start.translation().z() + uz * st.move_target.translation().z();
  const bool turn_first = action == HandAction::kApproach && kHandScripts[p.hs].turn_first;
  pose.linear() = q0.slerp(turn_first ? uz : u, q1).toRotationMatrix();
  in.frame_tasks[i].target = pose;
}

// The regulated hands' targets into their force tasks; a hand without a contact is not
// regulated.
void set_force_targets(ScenarioState& st, wbc::ControllerInput& in) {
  for (int h = 0; h < kHandCount; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    const int c = find_contact(in, st.surface_frames[hand_slot(h)]);
    if (c < 0) {
      st.regulated[hs] = false;
      continue;
    }
    const int f = find_force_task(in, c);
    if (f >= 0) in.force_tasks[f].target_normal_force_N = st.target_force_N[hs];
  }
}

// Moves on through finished phases (the entry actions run once per phase) and describes the
// current one.
PhaseTick advance_phase(const wbc::SurfaceSet& surfaces, const ScenarioSurfaces& si, double t_s,
                        ScenarioState& st) {
  const auto& seq = st.steps;
  if (!st.entered) {
    st.phase_start_s = t_s;
  } else if (st.phase_end_s >= 0.0 && t_s > st.phase_end_s) {  // ended on its event
    st.phase_start_s = t_s;
    st.phase_end_s = -1.0;
    ++st.step;
    st.entered = false;
  } else if (seq[st.step].phase != Phase::kDone &&
             t_s >= st.phase_start_s + seq[st.step].duration_s - 1e-9) {
    st.phase_start_s += seq[st.step].duration_s;
    ++st.step;
    st.entered = false;
  }
  PhaseTick p;
  p.phase = seq[st.step].phase;
  p.role = role_of(p.phase);
  p.duration_s = seq[st.step].duration_s;
  p.hs = static_cast<std::size_t>(p.role.hand);
  const std::size_t slot = hand_slot(p.role.hand);
  p.frame = st.surface_frames[slot];
  p.surface = &surfaces.surfaces[si.index[slot]];
  p.force_N = hand_force(st, p.role.hand);
  p.bound_N = st.settings.bound_factor * p.force_N;
  p.entering = !st.entered;
  st.entered = true;
  p.tau_s = t_s - st.phase_start_s;
  return p;
}

}  // namespace

double smooth_step(double u) {
  const double s = std::clamp(u, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

const char* to_string(Phase phase) {
  const auto i = static_cast<std::size_t>(phase);
  return i < kPhaseNames.size() ? kPhaseNames[i].data() : "unknown";
}

double scenario_duration_s(const ScenarioScript& script) {
  double t = 0.0;
  for (const ScenarioStep& step : script.steps) t += step.duration_s;
  return t;
}

bool configure_scenario(const ScenarioScript& script, const wbc::SurfaceSet& surfaces,
                        ScenarioState& state, ScenarioSurfaces& si) {
  state = ScenarioState{};
  if (script.steps.empty() || script.steps.back().phase != Phase::kDone) return false;
  state.steps = script.steps;
  state.settings = script.settings;
  const char* names[kContactSlotCount] = {hrp4::kRightFootSurface, hrp4::kLeftFootSurface,
                                          hrp4::kRightHandSurface, hrp4::kLeftHandSurface};
  for (std::size_t i = 0; i < kContactSlotCount; ++i) {
    si.index[i] = surfaces.find(names[i]);
    if (si.index[i] < 0) return false;
    state.surface_frames[i] = surfaces.surfaces[si.index[i]].frame;
  }
  return true;
}

void start_scenario(const wbc::SurfaceSet& surfaces, const ScenarioSurfaces& si,
                    ScenarioState& state, wbc::ControllerInput& input) {
  state.step = 0;
  state.entered = false;
  state.phase_end_s = -1.0;
  state.sensed_table_dz_m = 0.0;
  state.target_force_N = {};
  state.regulated = {};
  state.recentring = false;
  state.safe = false;
  state.hand_region_bound_N = {ScenarioState::kNoBound, ScenarioState::kNoBound};
  input.contacts.clear();
  input.force_tasks.clear();
  input.frame_tasks.clear();
  input.com.enabled = false;
  input.com_admittance.enabled = false;
  input.posture.target_rad = input.q.joint_positions;
  for (int f = 0; f < kFootCount; ++f)
    (void)input.contacts.push_back(
        contact_of(surfaces.surfaces[si.index[foot_slot(f)]], state.settings.foot_friction));
}

Phase current_phase(const ScenarioState& state) {
  if (state.safe) return state.safe_phase;
  return state.steps[std::min(state.step, state.steps.size() - 1)].phase;
}

ScenarioEvents update_scenario(const wbc::Model& model, const wbc::Data& data,
                               const wbc::SurfaceSet& surfaces, const ScenarioSurfaces& si,
                               const ScenarioMeasurements& measured, double t_s, ScenarioState& st,
                               wbc::ControllerInput& in) {
  if (st.safe) return detail::update_safe(model, data, t_s, st, in);
  ScenarioEvents ev;
  const PhaseTick p = advance_phase(surfaces, si, t_s, st);
  ActionContext action{model, data, measured, t_s, p, st, in, ev};
  run_hand_action(action);
  follow_move(p, st, in);
  set_force_targets(st, in);
  // The CoM admittance on the regulated hand of this phase: during the push the other one
  // (the pushing hand's normal is a motion).
  const int admittance_hand = p.role.action == HandAction::kPush ? 1 - p.role.hand : p.role.hand;
  detail::set_com_tasks(model, data, measured, st, admittance_hand, t_s, in);
  ev.done = p.phase == Phase::kDone;
  return ev;
}

}  // namespace firmware
