// The scenario's safe behaviour after a detected fault (scenario.hpp, enter_safe_mode).
#include "scenario_safe.hpp"

#include <algorithm>
#include <array>

#include "firmware/contact_slots.hpp"
#include "firmware/scenario.hpp"
#include "scenario_com.hpp"
#include "task_set.hpp"

namespace firmware {

void enter_safe_mode(const wbc::Model& model, const wbc::Data& data,
                     const ScenarioMeasurements& measured, double t_s, ScenarioState& st,
                     wbc::ControllerInput& in) {
  if (st.safe) return;
  st.safe = true;
  st.safe_phase = Phase::kSafeRecentre;
  st.safe_start_s = t_s;
  st.move_frame = -1;
  // A palm that was moving free (approach, descent, leave) may be what hit something (a table
  // higher or nearer than the plan believes): it is held where the encoders put it, lifted by
  // safe_retreat_m, rather than left to the posture task, which would drag it back through
  // the obstacle.
  std::array<bool, kHandCount> free_moving{};
  for (int h = 0; h < kHandCount; ++h) {
    const int frame = st.surface_frames[hand_slot(h)];
    free_moving[static_cast<std::size_t>(h)] =
        detail::find_contact(in, frame) < 0 && detail::find_frame_task(in, frame) >= 0;
  }
  in.frame_tasks.clear();
  for (int h = 0; h < kHandCount; ++h) {
    if (!free_moving[static_cast<std::size_t>(h)]) continue;
    wbc::FrameTask task;
    task.frame = st.surface_frames[hand_slot(h)];
    task.target = wbc::frame_placement(model, data, task.frame);
    task.target.translation() = measured.palm_m[static_cast<std::size_t>(h)];
    task.target.translation().z() += st.settings.safe_retreat_m;
    task.stiffness = st.settings.frame_stiffness;
    task.damping = st.settings.frame_damping;
    (void)in.frame_tasks.push_back(task);
  }
  in.force_tasks.clear();
  in.com_admittance.enabled = false;
  // Hands in contact keep their place: every axis constrained, at rest.
  for (int h = 0; h < kHandCount; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    st.regulated[hs] = false;
    st.target_force_N[hs] = 0.0;
    st.safe_bound_N[hs] = 0.0;
    const int c = detail::find_contact(in, st.surface_frames[hand_slot(h)]);
    if (c < 0) continue;
    in.contacts[c].constrained_axes = {true, true, true, true, true, true};
    in.contacts[c].reference_velocity.setZero();
    in.contacts[c].reference_acceleration.setZero();
    st.safe_bound_N[hs] = in.contacts[c].max_normal_force_N;
  }
  // The CoM to above the feet, from where it is.
  detail::start_recentring(model, data, measured, t_s, st);
}

namespace detail {
namespace {

// Release: the bound ramps to 0 while the palm backs off along its normal (world axes) by
// safe_retreat_m x smooth_step(w)^2: it starts like w^4, so the first millimetres, where a
// stiff contact gives up its force, are slow; it ends at rest.
void release_hand(const wbc::Model& model, const wbc::Data& data, std::size_t hs, int frame, int c,
                  double tau, ScenarioState& st, wbc::ControllerInput& in) {
  const ScenarioSettings& s = st.settings;
  const double T = s.safe_release_s;
  const double w = std::clamp((tau - s.safe_recentre_s) / T, 0.0, 1.0);
  const double u = 1.0 - smooth_step(w);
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
      (1.0 - smooth_step((tau - s.safe_recentre_s + s.ramp_out_region_lead_s) / s.safe_release_s));
}

// Hold: the contact removed, the palm stays where the command has it.
void hold_hand(const wbc::Model& model, const wbc::Data& data, std::size_t hs, int frame,
               ScenarioState& st, wbc::ControllerInput& in) {
  wbc::FrameTask task;
  task.frame = frame;
  task.target = wbc::frame_placement(model, data, frame);
  task.stiffness = st.settings.frame_stiffness;
  task.damping = st.settings.frame_damping;
  remove_contact(in, frame);
  (void)in.frame_tasks.push_back(task);
  st.hand_region_bound_N[hs] = ScenarioState::kNoBound;
}

}  // namespace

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
  for (int h = 0; h < kHandCount; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    const int frame = st.surface_frames[hand_slot(h)];
    const int c = find_contact(in, frame);
    if (c < 0) continue;
    if (st.safe_phase == Phase::kSafeRelease) {
      release_hand(model, data, hs, frame, c, tau, st, in);
      ev.ramping = true;
    } else if (st.safe_phase == Phase::kSafeHold) {
      hold_hand(model, data, hs, frame, st, in);
      ev.contact_set_changed = true;
    }
  }
  if (entering && st.safe_phase == Phase::kSafeRecentre) ev.contact_set_changed = true;
  set_recentre_task(st, t_s, in);  // started at safe_start_s
  in.com_admittance.enabled = false;
  ev.done = tau >= s.safe_recentre_s + s.safe_release_s + s.safe_hold_s - 1e-9;
  return ev;
}

}  // namespace detail
}  // namespace firmware
