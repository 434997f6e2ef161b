#include "scenario_com.hpp"

#include "firmware/contact_slots.hpp"
#include "task_set.hpp"

namespace firmware::detail {

void start_recentring(const wbc::Model& model, const wbc::Data& data,
                      const ScenarioMeasurements& measured, double t_s, ScenarioState& st) {
  st.recentring = true;
  st.recentre_start_s = t_s;
  st.recentre_from_m = measured.command_com_m;
  const wbc::Vector3 feet =
      0.5 * (wbc::frame_placement(model, data, st.surface_frames[foot_slot(0)]).translation() +
             wbc::frame_placement(model, data, st.surface_frames[foot_slot(1)]).translation());
  st.recentre_to_m = measured.command_com_m;
  st.recentre_to_m.x() = feet.x() + st.settings.recentre_forward_offset_m;
  st.recentre_to_m.y() = feet.y();
}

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

void set_com_tasks(const wbc::Model& model, const wbc::Data& data,
                   const ScenarioMeasurements& measured, const ScenarioState& st,
                   int admittance_hand, double t_s, wbc::ControllerInput& in) {
  const ScenarioSettings& s = st.settings;
  // Recentring: in place of the CoM admittance, which would pull the CoM elsewhere.
  in.com.enabled = false;
  if (st.recentring) set_recentre_task(st, t_s, in);
  // The paper's CoM admittance: only the normal force error of the hand moves the CoM.
  in.com_admittance.enabled = false;
  if (s.com_admittance && !st.recentring) {
    const auto h = static_cast<std::size_t>(admittance_hand);
    const int c = find_contact(in, st.surface_frames[hand_slot(admittance_hand)]);
    if (c >= 0 && find_force_task(in, c) >= 0) {
      const wbc::Vector3 normal =
          wbc::frame_placement(model, data, in.contacts[c].frame).linear().col(2);
      const wbc::Vector3& fm = measured.hand_force_N[h];
      in.com_admittance.enabled = true;
      in.com_admittance.contact = c;
      in.com_admittance.gain = s.com_admittance_gain;
      in.com_admittance.target_force_N = fm + (st.target_force_N[h] - normal.dot(fm)) * normal;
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
}

}  // namespace firmware::detail
