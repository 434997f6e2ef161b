#include "firmware/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "hrp4/hrp4.hpp"

namespace firmware {
namespace {

struct Step {
  Phase phase;
  double duration_s;
};

constexpr Step kHandForce[] = {
    {Phase::kStand, 1.0},       {Phase::kRightApproach, 2.5}, {Phase::kRightDescend, 1.0},
    {Phase::kRightRampIn, 1.5}, {Phase::kRightHold, 1.0},     {Phase::kRightCosine, 4.0},
    {Phase::kRightHold, 1.0},   {Phase::kRightRampOut, 1.0},  {Phase::kRightLeave, 1.5},
    {Phase::kDone, 0.0},
};
constexpr Step kBoxPush[] = {
    {Phase::kStand, 1.0},       {Phase::kRightApproach, 2.5}, {Phase::kRightDescend, 1.0},
    {Phase::kRightRampIn, 1.5}, {Phase::kRightHold, 0.5},     {Phase::kLeftApproach, 2.5},
    {Phase::kLeftDescend, 1.0}, {Phase::kLeftRampIn, 1.5},    {Phase::kLeftHold, 1.0},
    {Phase::kPush, 3.0},        {Phase::kLeftHold, 1.0},      {Phase::kRecentre, 3.0},
    {Phase::kLeftRampOut, 1.5}, {Phase::kLeftLeave, 1.5},     {Phase::kRightRampOut, 1.5},
    {Phase::kRightLeave, 1.5},  {Phase::kDone, 0.0},
};

constexpr double kMoveSettle_s = 0.5;      // a move ends this long before its phase
constexpr double kRampIn_s = 1.0;          // bound and target ramps
constexpr double kApproachRiseLead = 2.5;  // approaches reach their height at 1/2.5 of the move

const Step* sequence(ScenarioId id, int* count) {
  if (id == ScenarioId::kHandForce) {
    *count = static_cast<int>(std::size(kHandForce));
    return kHandForce;
  }
  *count = static_cast<int>(std::size(kBoxPush));
  return kBoxPush;
}

// Slot indices (ContactSlot order).
constexpr int kRh = 2, kLh = 3;

int hand_slot(Phase p) {
  switch (p) {
    case Phase::kLeftApproach:
    case Phase::kLeftDescend:
    case Phase::kLeftRampIn:
    case Phase::kLeftHold:
    case Phase::kPush:
    case Phase::kRecentre:
    case Phase::kLeftRampOut:
    case Phase::kLeftLeave:
      return kLh;
    default:
      return kRh;
  }
}

int find_contact(const wbc::ControllerInput& in, int frame) {
  for (int c = 0; c < in.contacts.size(); ++c)
    if (in.contacts[c].frame == frame) return c;
  return -1;
}

int find_force_task(const wbc::ControllerInput& in, int contact) {
  for (int i = 0; i < in.force_tasks.size(); ++i)
    if (in.force_tasks[i].contact == contact) return i;
  return -1;
}

void remove_force_task(wbc::ControllerInput& in, int contact) {
  const int i = find_force_task(in, contact);
  if (i < 0) return;
  for (int k = i; k + 1 < in.force_tasks.size(); ++k) in.force_tasks[k] = in.force_tasks[k + 1];
  in.force_tasks.pop_back();
}

void remove_contact(wbc::ControllerInput& in, int frame) {
  const int c = find_contact(in, frame);
  if (c < 0) return;
  remove_force_task(in, c);
  for (int k = c; k + 1 < in.contacts.size(); ++k) {
    in.contacts[k] = in.contacts[k + 1];
    in.measured_forces_N[static_cast<std::size_t>(k)] =
        in.measured_forces_N[static_cast<std::size_t>(k + 1)];
  }
  in.contacts.pop_back();
  for (int i = 0; i < in.force_tasks.size(); ++i)
    if (in.force_tasks[i].contact > c) --in.force_tasks[i].contact;
}

int find_frame_task(const wbc::ControllerInput& in, int frame) {
  for (int i = 0; i < in.frame_tasks.size(); ++i)
    if (in.frame_tasks[i].frame == frame) return i;
  return -1;
}

void remove_frame_task(wbc::ControllerInput& in, int frame) {
  const int i = find_frame_task(in, frame);
  if (i < 0) return;
  for (int k = i; k + 1 < in.frame_tasks.size(); ++k) in.frame_tasks[k] = in.frame_tasks[k + 1];
  in.frame_tasks.pop_back();
}

wbc::ContactConstraint contact_of(const wbc::Surface& s, double friction) {
  wbc::ContactConstraint c;
  c.frame = s.frame;
  for (int i = 0; i < s.points_m.size() && i < wbc::kMaxPointsPerContact; ++i)
    (void)c.points_m.push_back(s.points_m[i]);
  c.friction = friction;
  return c;
}

// Palm poses of the script (surface frames: z is the force on the robot).
wbc::Isometry3 right_on_table(const ScenarioSettings& s, double lift_m) {
  wbc::Isometry3 p = wbc::Isometry3::Identity();
  // Facing down (surface z up): Rz(+90 deg) of the world, surface y (fingers) towards the robot.
  p.linear() = Eigen::AngleAxisd(M_PI / 2, wbc::Vector3::UnitZ()).toRotationMatrix();
  p.translation() = wbc::Vector3(s.right_x_m, s.right_y_m, s.table_height_m + lift_m);
  return p;
}

wbc::Isometry3 left_on_box(const ScenarioSettings& s, double back_m) {
  wbc::Isometry3 p = wbc::Isometry3::Identity();
  // Facing the box (surface z = -x), fingers (surface y) down, x = +y: the wrist is 9 cm above
  // the palm, within reach of the shoulder (fingers up would need a 20 cm lean).
  p.linear() << 0, 0, -1,  //
      1, 0, 0,             //
      0, -1, 0;
  p.translation() = wbc::Vector3(s.box_side_x_m - back_m, s.box_y_m, s.box_z_m);
  return p;
}

double hand_force(const ScenarioState& st, int slot) {
  if (slot == kLh) return st.settings.box_force_N;
  return st.id == ScenarioId::kHandForce ? st.settings.table_force_N
                                         : st.settings.push_table_force_N;
}

// Starts the CoM's recentring (kRecentre, safe mode): from the command CoM to above the feet
// centre, recentre_forward_offset_m ahead, height unchanged.
void start_recentring(const wbc::Model& model, const wbc::Data& data,
                      const ScenarioMeasurements& measured, double t_s, ScenarioState& st) {
  st.recentring = true;
  st.recentre_start_s = t_s;
  st.recentre_from_m = measured.command_com_m;
  const wbc::Vector3 feet =
      0.5 * (wbc::frame_placement(model, data, st.surface_frames[0]).translation() +
             wbc::frame_placement(model, data, st.surface_frames[1]).translation());
  st.recentre_to_m = measured.command_com_m;
  st.recentre_to_m.x() = feet.x() + st.settings.recentre_forward_offset_m;
  st.recentre_to_m.y() = feet.y();
}

// The recentring's horizontal CoM task at `t_s`: a smooth-step from where the CoM was to above
// the feet, then held there.
void set_recentre_task(const ScenarioState& st, double t_s, wbc::ControllerInput& in) {
  const ScenarioSettings& s = st.settings;
  const double u = smooth_step((t_s - st.recentre_start_s) / s.recentre_duration_s);
  in.com.enabled = true;
  in.com.target_m = (1.0 - u) * st.recentre_from_m + u * st.recentre_to_m;
  in.com.target_velocity_mps.setZero();
  in.com.stiffness = s.recentre_stiffness;
  in.com.damping = s.recentre_damping;
  in.com.weight = s.recentre_weight;
  in.com.axis_weights = wbc::Vector3(1.0, 1.0, 0.0);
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

const char* to_string(ScenarioId id) {
  switch (id) {
    case ScenarioId::kHandForce:
      return "hand-force";
    case ScenarioId::kBoxPush:
      return "box-push-12.5kg";
    case ScenarioId::kBoxPushLight:
      return "box-push-7.5kg";
  }
  return "unknown";
}

double scenario_duration_s(ScenarioId id) {
  int n = 0;
  const Step* seq = sequence(id, &n);
  double t = 0.0;
  for (int i = 0; i < n; ++i) t += seq[i].duration_s;
  return t;
}

bool configure_scenario(ScenarioId id, const ScenarioSettings& settings,
                        const wbc::SurfaceSet& surfaces, ScenarioState& state,
                        ScenarioSurfaces& si) {
  state = ScenarioState{};
  state.id = id;
  state.settings = settings;
  const char* names[4] = {hrp4::kRightFootSurface, hrp4::kLeftFootSurface, hrp4::kRightHandSurface,
                          hrp4::kLeftHandSurface};
  for (std::size_t i = 0; i < 4; ++i) {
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
  for (std::size_t f = 0; f < 2; ++f)
    (void)input.contacts.push_back(
        contact_of(surfaces.surfaces[si.index[f]], state.settings.foot_friction));
}

Phase current_phase(const ScenarioState& state) {
  if (state.safe) return state.safe_phase;
  int n = 0;
  const Step* seq = sequence(state.id, &n);
  return seq[std::min(state.step, n - 1)].phase;
}

void enter_safe_mode(const wbc::Model& model, const wbc::Data& data,
                     const ScenarioMeasurements& measured, double t_s, ScenarioState& st,
                     wbc::ControllerInput& in) {
  if (st.safe) return;
  st.safe = true;
  st.safe_phase = Phase::kSafeRecentre;
  st.safe_start_s = t_s;
  st.move_frame = -1;
  in.frame_tasks.clear();
  in.force_tasks.clear();
  in.com_admittance.enabled = false;
  // Hands in contact keep their place: every axis constrained, at rest.
  for (int h = 0; h < 2; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    st.regulated[hs] = false;
    st.target_force_N[hs] = 0.0;
    st.safe_bound_N[hs] = 0.0;
    const int c = find_contact(in, st.surface_frames[2 + hs]);
    if (c < 0) continue;
    in.contacts[c].constrained_axes = {true, true, true, true, true, true};
    in.contacts[c].reference_velocity.setZero();
    in.contacts[c].reference_acceleration.setZero();
    st.safe_bound_N[hs] = in.contacts[c].max_normal_force_N;
  }
  // The CoM to above the feet, from where it is.
  start_recentring(model, data, measured, t_s, st);
}

namespace {

// One tick of the safe behaviour (enter_safe_mode).
ScenarioEvents update_safe(const wbc::Model& model, const wbc::Data& data, double t_s,
                           ScenarioState& st, wbc::ControllerInput& in) {
  ScenarioEvents ev;
  const ScenarioSettings& s = st.settings;
  const double tau = t_s - st.safe_start_s;
  const Phase before = st.safe_phase;
  if (tau >= s.safe_recentre_s + s.safe_release_s)
    st.safe_phase = Phase::kSafeHold;
  else if (tau >= s.safe_recentre_s)
    st.safe_phase = Phase::kSafeRelease;
  const bool entering = st.safe_phase != before || tau == 0.0;
  for (int h = 0; h < 2; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    const int frame = st.surface_frames[2 + hs];
    const int c = find_contact(in, frame);
    if (c < 0) continue;
    if (st.safe_phase == Phase::kSafeRelease) {
      const double T = s.safe_release_s;
      const double w = std::clamp((tau - s.safe_recentre_s) / T, 0.0, 1.0);
      const double u = 1.0 - smooth_step(w);
      // Back off along the normal (world axes) by safe_retreat_m x smooth_step(w)^2: it starts
      // like w^4, so the first millimetres, where a stiff contact gives up its force, are slow;
      // it ends at rest.
      const wbc::Vector3 n = wbc::frame_placement(model, data, frame).linear().col(2);
      const double sw = smooth_step(w), dsw = 6.0 * w * (1.0 - w), ddsw = 6.0 - 12.0 * w;
      in.contacts[c].reference_velocity.setZero();
      in.contacts[c].reference_acceleration.setZero();
      in.contacts[c].reference_velocity.head<3>() = s.safe_retreat_m * 2.0 * sw * dsw / T * n;
      in.contacts[c].reference_acceleration.head<3>() =
          s.safe_retreat_m * 2.0 * (dsw * dsw + sw * ddsw) / (T * T) * n;
      in.contacts[c].max_normal_force_N = st.safe_bound_N[hs] * u;
      in.contacts[c].min_normal_force_N = 0.0;
      st.hand_region_bound_N[hs] =
          st.safe_bound_N[hs] *
          (1.0 -
           smooth_step((tau - s.safe_recentre_s + s.ramp_out_region_lead_s) / s.safe_release_s));
      ev.ramping = true;
    } else if (st.safe_phase == Phase::kSafeHold) {
      // The palm stays where the command has it.
      wbc::FrameTask task;
      task.frame = frame;
      task.target = wbc::frame_placement(model, data, frame);
      task.stiffness = s.frame_stiffness;
      task.damping = s.frame_damping;
      remove_contact(in, frame);
      (void)in.frame_tasks.push_back(task);
      st.hand_region_bound_N[hs] = ScenarioState::kNoBound;
      ev.contact_set_changed = true;
    }
  }
  if (entering && st.safe_phase == Phase::kSafeRecentre) ev.contact_set_changed = true;
  set_recentre_task(st, t_s, in);  // started at safe_start_s
  in.com_admittance.enabled = false;
  ev.done = tau >= s.safe_recentre_s + s.safe_release_s + s.safe_hold_s - 1e-9;
  return ev;
}

}  // namespace

ScenarioEvents update_scenario(const wbc::Model& model, const wbc::Data& data,
                               const wbc::SurfaceSet& surfaces, const ScenarioSurfaces& si,
                               const ScenarioMeasurements& measured, double t_s, ScenarioState& st,
                               wbc::ControllerInput& in) {
  if (st.safe) return update_safe(model, data, t_s, st, in);
  ScenarioEvents ev;
  int n = 0;
  const Step* seq = sequence(st.id, &n);
  // Advance through finished phases (entry actions run below, once per phase).
  if (!st.entered) {
    st.phase_start_s = t_s;
  } else if (seq[st.step].phase != Phase::kDone &&
             t_s >= st.phase_start_s + seq[st.step].duration_s - 1e-9) {
    st.phase_start_s += seq[st.step].duration_s;
    ++st.step;
    st.entered = false;
  }
  const Phase phase = seq[st.step].phase;
  const double duration = seq[st.step].duration_s;
  const int slot = hand_slot(phase);
  const int hand = slot == kRh ? 0 : 1;
  const std::size_t hs = static_cast<std::size_t>(hand);
  const int frame = st.surface_frames[static_cast<std::size_t>(slot)];
  const wbc::Surface& surface = surfaces.surfaces[si.index[static_cast<std::size_t>(slot)]];
  const ScenarioSettings& s = st.settings;
  const double force = hand_force(st, slot);
  const double bound =
      s.bound_factor * (slot == kRh && st.id == ScenarioId::kHandForce ? s.table_force_N : force);
  const bool entering = !st.entered;
  st.entered = true;
  const double tau = t_s - st.phase_start_s;

  auto start_move = [&](const wbc::Isometry3& target, double move_s) {
    st.move_start = wbc::frame_placement(model, data, frame);
    st.move_target = target;
    st.move_duration_s = move_s;
    st.move_frame = frame;
    if (find_frame_task(in, frame) < 0) {
      wbc::FrameTask task;
      task.frame = frame;
      task.stiffness = s.frame_stiffness;
      task.damping = s.frame_damping;
      (void)in.frame_tasks.push_back(task);
    }
  };

  switch (phase) {
    case Phase::kStand:
    case Phase::kDone:
    case Phase::kSafeRecentre:  // not in the script (update_safe)
    case Phase::kSafeRelease:
    case Phase::kSafeHold:
      break;
    case Phase::kRightApproach:
      if (entering) start_move(right_on_table(s, s.approach_offset_m), duration - kMoveSettle_s);
      break;
    case Phase::kRightDescend:
      if (entering) start_move(right_on_table(s, 0.0), duration - kMoveSettle_s);
      break;
    case Phase::kLeftApproach:
      if (entering) start_move(left_on_box(s, s.approach_offset_m), duration - kMoveSettle_s);
      break;
    case Phase::kLeftDescend:
      if (entering) start_move(left_on_box(s, s.box_standoff_m), duration - kMoveSettle_s);
      break;
    case Phase::kRightRampIn:
    case Phase::kLeftRampIn: {
      if (entering) {
        remove_frame_task(in, frame);
        st.move_frame = -1;
        wbc::ContactConstraint c = contact_of(surface, s.friction);
        c.constrained_axes[2] = false;  // the normal is the admittance task's
        c.max_normal_force_N = 0.0;
        (void)in.contacts.push_back(c);
        wbc::ForceAdmittanceTask f;
        f.contact = in.contacts.size() - 1;
        f.admittance_mps_per_N = s.admittance_mps_per_N;
        (void)in.force_tasks.push_back(f);
        ev.contact_set_changed = true;
      }
      const double u = smooth_step(tau / kRampIn_s);
      const int c = find_contact(in, frame);
      if (c >= 0) in.contacts[c].max_normal_force_N = bound * u;
      st.target_force_N[hs] = force * u;
      ev.ramping = tau <= kRampIn_s + 1e-9;
      st.regulated[hs] = tau > kRampIn_s + 0.25;  // after the ramp's transient
      break;
    }
    case Phase::kRightHold:
    case Phase::kLeftHold: {
      const int c = find_contact(in, frame);
      if (entering && c >= 0 && find_force_task(in, c) < 0) {
        // Back from a push: the normal is free again, the admittance restarts from rest.
        in.contacts[c].constrained_axes[2] = false;
        in.contacts[c].reference_velocity.setZero();
        in.contacts[c].reference_acceleration.setZero();
        wbc::ForceAdmittanceTask f;
        f.contact = c;
        f.admittance_mps_per_N = s.admittance_mps_per_N;
        (void)in.force_tasks.push_back(f);
        ev.contact_set_changed = true;
        ev.force_task_restarted = true;
      }
      // After a push the force is the box's, not the target: regulate from the next phase.
      st.target_force_N[hs] = force;
      const bool after_push = st.step > 0 && seq[st.step - 1].phase == Phase::kPush;
      st.regulated[hs] = !(after_push && tau < 0.5);
      break;
    }
    case Phase::kRightCosine: {
      const double mid = 0.5 * (force + s.cosine_min_force_N);
      const double amp = 0.5 * (force - s.cosine_min_force_N);
      st.target_force_N[hs] = mid + amp * std::cos(2.0 * M_PI * tau / s.cosine_period_s);
      st.regulated[hs] = true;
      break;
    }
    case Phase::kRecentre:
      if (entering) start_recentring(model, data, measured, t_s, st);
      // Both forces stay regulated, but this is a transition (the CoM moves 10 cm): not a
      // regulated phase for the statistics and the contact monitor (a light box slides away
      // from the palm while the CoM goes back).
      st.target_force_N[hs] = force;
      st.regulated = {false, false};
      break;
    case Phase::kPush: {
      const int c = find_contact(in, frame);
      if (c < 0) break;
      if (entering) {
        remove_force_task(in, c);
        in.contacts[c].constrained_axes[2] = true;
        st.regulated[hs] = false;
        st.push_measured_start_x_m = measured.palm_m[hs].x();
        ev.contact_set_changed = true;
      }
      // Smooth-step plan of the advance, plus feedback on the measured advance (the servos
      // yield under the box's friction).
      const double T = s.push_duration_s;
      const double u = std::clamp(tau / T, 0.0, 1.0);
      const double planned = s.push_distance_m * smooth_step(u);
      const double advanced = measured.palm_m[hs].x() - st.push_measured_start_x_m;
      const double v_plan = s.push_distance_m / T * 6.0 * u * (1.0 - u);
      const double a = tau < T ? s.push_distance_m / (T * T) * 6.0 * (1.0 - 2.0 * u) : 0.0;
      const double v = std::clamp(v_plan + s.push_feedback_per_s * (planned - advanced),
                                  -s.push_max_velocity_mps, s.push_max_velocity_mps);
      in.contacts[c].reference_velocity.setZero();
      in.contacts[c].reference_acceleration.setZero();
      in.contacts[c].reference_velocity(0) = v;
      in.contacts[c].reference_acceleration(0) = a;
      ev.ramping = true;  // the contact moves: the region follows it
      break;
    }
    case Phase::kRightRampOut:
    case Phase::kLeftRampOut: {
      const double u = 1.0 - smooth_step(tau / duration);
      const int c = find_contact(in, frame);
      if (c >= 0) in.contacts[c].max_normal_force_N = bound * u;
      st.target_force_N[hs] = force * u;
      st.regulated[hs] = false;
      if (slot == kLh) st.regulated[0] = true;  // the right hand holds its force meanwhile
      st.hand_region_bound_N[hs] =
          bound * (1.0 - smooth_step((tau + s.ramp_out_region_lead_s) / duration));
      ev.ramping = true;
      break;
    }
    case Phase::kRightLeave:
    case Phase::kLeftLeave:
      if (slot == kLh) st.regulated[0] = true;
      if (entering) {
        remove_contact(in, frame);
        st.hand_region_bound_N[hs] = ScenarioState::kNoBound;
        st.target_force_N[hs] = 0.0;
        ev.contact_set_changed = true;
        wbc::Isometry3 target = wbc::frame_placement(model, data, frame);
        if (slot == kRh)
          target.translation().z() += s.leave_distance_m;
        else
          target.translation().x() -= s.leave_distance_m;
        start_move(target, duration - kMoveSettle_s);
      }
      break;
  }

  // The palm's frame task follows its move (smooth position, slerped orientation).
  if (st.move_frame >= 0) {
    const int i = find_frame_task(in, st.move_frame);
    if (i >= 0) {
      const bool moving = phase == Phase::kRightApproach || phase == Phase::kRightDescend ||
                          phase == Phase::kLeftApproach || phase == Phase::kLeftDescend ||
                          phase == Phase::kRightLeave || phase == Phase::kLeftLeave;
      const double u = moving ? smooth_step(tau / st.move_duration_s) : 1.0;
      // Approaches rise first (the height leads): a straight line from the hanging hand to
      // above the table would cut through the table's edge.
      const bool approach = phase == Phase::kRightApproach || phase == Phase::kLeftApproach;
      const double uz =
          approach ? smooth_step(std::min(1.0, kApproachRiseLead * tau / st.move_duration_s)) : u;
      const Eigen::Quaterniond q0(st.move_start.linear()), q1(st.move_target.linear());
      wbc::Isometry3 pose = wbc::Isometry3::Identity();
      pose.translation() = (1 - u) * st.move_start.translation() + u * st.move_target.translation();
      pose.translation().z() =
          (1 - uz) * st.move_start.translation().z() + uz * st.move_target.translation().z();
      pose.linear() = q0.slerp(u, q1).toRotationMatrix();
      in.frame_tasks[i].target = pose;
    }
  }
  // Regulated contacts' targets into their force tasks.
  for (int h = 0; h < 2; ++h) {
    const int c = find_contact(in, st.surface_frames[static_cast<std::size_t>(2 + h)]);
    if (c < 0) {
      st.regulated[static_cast<std::size_t>(h)] = false;
      continue;
    }
    const int f = find_force_task(in, c);
    if (f >= 0)
      in.force_tasks[f].target_normal_force_N = st.target_force_N[static_cast<std::size_t>(h)];
  }
  // Recentring: a horizontal CoM task along a smooth-step from where the CoM was to above the
  // feet, then held there (in place of the CoM admittance, which would pull it elsewhere).
  in.com.enabled = false;
  if (st.recentring) set_recentre_task(st, t_s, in);
  // The paper's CoM admittance on the regulated hand of this phase (the right one during the
  // push, whose left normal is a motion): only the normal force error moves the CoM.
  in.com_admittance.enabled = false;
  if (s.com_admittance && !st.recentring) {
    const int h = phase == Phase::kPush ? 0 : hand;
    const int c = find_contact(in, st.surface_frames[static_cast<std::size_t>(2 + h)]);
    if (c >= 0 && find_force_task(in, c) >= 0) {
      const wbc::Vector3 normal =
          wbc::frame_placement(model, data, in.contacts[c].frame).linear().col(2);
      const wbc::Vector3& fm = measured.hand_force_N[static_cast<std::size_t>(h)];
      in.com_admittance.enabled = true;
      in.com_admittance.contact = c;
      in.com_admittance.gain = s.com_admittance_gain;
      in.com_admittance.target_force_N =
          fm + (st.target_force_N[static_cast<std::size_t>(h)] - normal.dot(fm)) * normal;
    }
  }
  // Otherwise a damping-only CoM task (the CoM admittance's form with a zero reference): without
  // it the QP's cheapest way to move a hand sways the whole body (6 cm sideways for the right
  // hand's approach, unloading a foot).
  if (!in.com.enabled && !in.com_admittance.enabled) {
    in.com.enabled = true;
    in.com.target_velocity_mps.setZero();
    in.com.stiffness = 0.0;
    in.com.damping = s.com_damping_per_s;
    in.com.weight = s.com_damping_weight;
    in.com.axis_weights = wbc::Vector3(1.0, 1.0, 0.0);
  }
  ev.done = phase == Phase::kDone;
  return ev;
}

}  // namespace firmware
