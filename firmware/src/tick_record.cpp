#include "firmware/tick_record.hpp"

#include <algorithm>
#include <limits>

#include "balance/convex_hull2.hpp"
#include "balance/region_queries.hpp"
#include "firmware/contact_slots.hpp"
#include "firmware/control_step.hpp"

namespace firmware {
namespace {

void fill_contacts(const ControlStep& step, LogRecord& record) {
  const wbc::Model& model = step.model();
  const wbc::ControllerInput& input = step.input();
  const ScenarioState& scenario = step.scenario();
  for (int c = 0; c < input.contacts.size(); ++c) {
    const int frame = input.contacts[c].frame;
    const int slot = slot_of_frame(scenario.surface_frames, frame);
    if (slot < 0) continue;
    const auto s = static_cast<std::size_t>(slot);
    ContactLog& cl = record.contacts[s];
    const auto ci = static_cast<std::size_t>(c);
    const wbc::Vector3 normal =
        wbc::frame_placement(model, step.command_kinematics(), frame).linear().col(2);
    const wbc::Vector3& fm = input.measured_forces_N[ci];
    cl.active = 1;
    cl.target_normal_force_N = is_hand_slot(s) ? scenario.target_force_N[hand_of_slot(s)] : 0.0;
    cl.measured_normal_force_N = normal.dot(fm);
    for (int k = 0; k < 3; ++k) {
      cl.measured_force_N[k] = fm(k);
      cl.qp_force_N[k] = step.output().contact_forces_N[ci](k);
    }
  }
  for (std::size_t s = 0; s < kContactSlotCount; ++s) {
    const wbc::Vector3 p =
        wbc::frame_placement(model, step.measured_kinematics(), scenario.surface_frames[s])
            .translation();
    for (int k = 0; k < 3; ++k) record.contacts[s].position_m[k] = p(k);
  }
}

}  // namespace

void fill_step_record(const ControlStep& step, const StepResult& result, uint64_t tick,
                      double time_s, LogRecord& record) {
  const wbc::ControllerOutput& output = step.output();
  const Estimate& estimate = step.estimate_now();
  record.tick = tick;
  record.time_s = time_s;
  record.phase = static_cast<uint8_t>(current_phase(step.scenario()));
  record.fsm_state = result.controller != wbc::ControllerStatus::kOk ? kFsmHold
                     : step.scenario().safe                          ? kFsmSafe
                                                                     : kFsmActive;
  record.detected_fault = static_cast<uint8_t>(step.detected().fault);
  fill_contacts(step, record);
  for (int k = 0; k < 3; ++k) {
    record.command_com_m[k] = output.com_m(k);
    record.com_m[k] = estimate.com_m(k);
    record.com_velocity_mps[k] = estimate.com_velocity_mps(k);
    record.com_target_velocity_mps[k] = output.com_admittance_velocity_mps(k);
  }
  if (const balance::Region* region = step.input().region; region != nullptr) {
    record.region_faces = static_cast<uint16_t>(region->halfspaces.size());
    record.region_vertices = static_cast<uint16_t>(region->vertices.size());
    record.region_margin_m = balance::signed_margin_m(*region, output.com_m);
  } else {
    record.region_margin_m = std::numeric_limits<double>::quiet_NaN();
  }
  record.region_sequence = step.region().sequence();
  record.qp_status = static_cast<uint8_t>(output.qp_status);
  record.qp_iterations = static_cast<uint16_t>(output.qp_iterations);
  record.qp_active_set = static_cast<uint16_t>(output.qp_active_set);
  record.controller_status = static_cast<uint8_t>(result.controller);
  record.estimator_status = static_cast<uint8_t>(result.estimator);
  record.estimate_us = result.times.estimate_us;
  record.region_us = result.times.region_us;
  record.qp_us = result.times.qp_us;
}

void RegionSnapshots::on_tick(const ControlStep& step, uint64_t tick, bool contact_set_changed,
                              bool ramping, LogWriter& log) {
  if (scheduler_.due(tick, contact_set_changed, ramping))
    push(step, tick, contact_set_changed, log);
}

void RegionSnapshots::push(const ControlStep& step, uint64_t tick, bool contact_set_changed,
                           LogWriter& log) {
  // The region in use at this tick: with the worker it may be a few ticks older than the
  // contact set (its sequence number says which).
  const wbc::ControllerInput& input = step.input();
  if (input.region == nullptr) return;
  RegionSnapshot& s = snapshot_;
  reset(s);
  s.tick = tick;
  s.time_s = static_cast<double>(tick) * kPeriodS;
  s.label = contact_set_changed ? 0 : 1;
  s.region_sequence = step.region().sequence();
  for (int k = 0; k < 3; ++k) s.com_m[k] = step.output().com_m(k);
  for (int c = 0; c < input.contacts.size(); ++c) {
    const int slot = slot_of_frame(step.scenario().surface_frames, input.contacts[c].frame);
    if (slot < 0) continue;
    s.force_bounds_N[slot][0] = input.contacts[c].min_normal_force_N;
    s.force_bounds_N[slot][1] = input.contacts[c].max_normal_force_N;
  }
  // The horizontal cross-section's outline: the convex hull of the vertices' x, y (a 3D region
  // of zero-acceleration equilibrium is a vertical prism; its vertices are not one loop).
  const auto& v = input.region->vertices;
  int n = 0;
  for (int i = 0; i < v.size() && n < static_cast<int>(points_.size()); ++i)
    points_[static_cast<std::size_t>(n++)] = v[i].head<2>();
  const int k =
      balance::convex_hull_2d(points_.data(), n, hull_.data(), kSnapshotHullTurnTolerance_m2);
  struct HullView {
    const Eigen::Vector2d* p;
    int n;
    [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(n); }
    const Eigen::Vector2d& operator[](int i) const { return p[i]; }
  };
  (void)set_polygon(s, HullView{hull_.data(), n < 3 ? 0 : k});
  (void)log.push_snapshot(s);
}

}  // namespace firmware
