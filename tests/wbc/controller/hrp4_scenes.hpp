#pragma once
// Scripted whole-body scenes of the HRP-4-class model for the controller tests and wbc_bench:
// standing on both feet, the right palm on a 70 cm table 40 cm ahead / 30 cm right regulated to
// 37.5 N, and the left palm on the side of a box at 85 cm (40 cm ahead, 30 cm left) regulated to
// 26 N (the paper's experiments, section V). The robot is position controlled: the controller's
// state is its own integrated command. The environment is a test stand-in: table top and box
// side are stiff springs, so the measured force is k (penetration of the commanded palm). The
// balance region is recomputed from the contacts (exact method, 1 mm) when they change.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/region_queries.hpp"
#include "balance/region_worker.hpp"
#include "hrp4/hrp4.hpp"
#include "wbc/balance_problem.hpp"
#include "wbc/controller.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/surfaces.hpp"

namespace wbc::test {

inline constexpr double kTableHeight_m = 0.70;
inline constexpr double kBoxSideX_m = 0.40;
inline constexpr double kEnvironmentStiffness_Npm = 2.0e4;
inline constexpr double kTableForce_N = 37.5;
inline constexpr double kBoxForce_N = 26.0;

enum class SceneStage { kStanding, kTable, kPushBox };

// Smooth 0 -> 1 over [t0, t0 + duration].
inline double smooth_step(double t, double t0, double duration) {
  const double s = std::clamp((t - t0) / duration, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

struct Hrp4Scene {
  std::unique_ptr<Model> model = std::make_unique<Model>();
  SurfaceSet surfaces;
  ControllerSettings settings;
  ControllerDataPtr data = make_controller_data();
  ControllerInput input;
  ControllerOutput output;
  std::unique_ptr<balance::Region> region = std::make_unique<balance::Region>();
  balance::BalanceDataPtr balance_data = balance::make_balance_data();
  balance::RegionStatus region_status = balance::RegionStatus::kEmpty;
  int right_foot = -1, left_foot = -1, right_hand = -1, left_hand = -1;  // surface indices
  double time_s = 0.0;
  int table_contact = -1, box_contact = -1;  // indices in input.contacts
  bool ok = false;
  // With a worker, regions come from its thread (the newest published one each tick) instead of
  // being computed in the tick that changed the contacts.
  balance::RegionWorker* worker = nullptr;
  // Robust regions: equilibrium for the 8 CoM accelerations (+-0.4, +-0.3, +-0.3) m/s^2.
  bool robust = false;
  double region_tolerance_m = 1e-3;
  // Called after every tick (tests check invariants on each one).
  std::function<void(const Hrp4Scene&, ControllerStatus)> on_tick;

  Hrp4Scene() {
    if (hrp4::load_hrp4(*model, surfaces) != hrp4::LoadStatus::kOk) return;
    right_foot = surfaces.find(hrp4::kRightFootSurface);
    left_foot = surfaces.find(hrp4::kLeftFootSurface);
    right_hand = surfaces.find(hrp4::kRightHandSurface);
    left_hand = surfaces.find(hrp4::kLeftHandSurface);
    if (right_foot < 0 || left_foot < 0 || right_hand < 0 || left_hand < 0) return;
    if (init_controller(*model, settings, *data) != ControllerStatus::kOk) return;
    init_input(*model, input);
    if (!hrp4::set_half_sitting(*model, input.q)) return;
    input.posture.target_rad = input.q.joint_positions;
    (void)input.contacts.push_back(contact_of(right_foot, 0.7));
    (void)input.contacts.push_back(contact_of(left_foot, 0.7));
    ok = update_region();
  }

  ContactConstraint contact_of(int surface, double friction) const {
    ContactConstraint c;
    const Surface& s = surfaces.surfaces[surface];
    c.frame = s.frame;
    for (int i = 0; i < s.points_m.size() && i < kMaxPointsPerContact; ++i)
      (void)c.points_m.push_back(s.points_m[i]);
    c.friction = friction;
    return c;
  }

  Isometry3 surface_pose(int surface) {
    Data& d = data->dynamics;
    (void)forward_kinematics(*model, d, input.q, input.v);
    return frame_placement(*model, d, surfaces.surfaces[surface].frame);
  }

  // The region of the current contacts (static equilibrium, exact method, 1 mm).
  bool update_region() {
    balance::BalanceProblem p;
    Data& d = data->dynamics;
    if (forward_kinematics(*model, d, input.q, input.v) != DynamicsStatus::kOk) return false;
    if (robust)
      for (int k = 0; k < 8; ++k)
        (void)p.com_accelerations_mps2.push_back(
            Eigen::Vector3d((k & 1) ? -0.4 : 0.4, (k & 2) ? -0.3 : 0.3, (k & 4) ? -0.3 : 0.3));
    if (!make_balance_problem(*model, d, input.contacts.data(), input.contacts.size(),
                              BalanceProblemSettings{}, p))
      return false;
    if (worker) {
      worker->submit(p);
      return true;
    }
    balance::RegionSettings rs;
    rs.tolerance_m = region_tolerance_m;
    region_status =
        balance::compute_region(p, balance::RegionMethod::kExact, rs, *balance_data, *region);
    input.region = region_status == balance::RegionStatus::kOk ? region.get() : nullptr;
    return region_status == balance::RegionStatus::kOk;
  }

  // Measured forces: the springs of table and box; the feet report the QP's forces.
  void measure() {
    Data& d = data->dynamics;
    (void)forward_kinematics(*model, d, input.q, input.v);
    for (int c = 0; c < input.contacts.size(); ++c) {
      const auto cs = static_cast<std::size_t>(c);
      if (c == table_contact) {
        const double z = frame_placement(*model, d, input.contacts[c].frame).translation().z();
        input.measured_forces_N[cs] =
            Vector3(0, 0, kEnvironmentStiffness_Npm * std::max(0.0, kTableHeight_m - z));
      } else if (c == box_contact) {
        const double x = frame_placement(*model, d, input.contacts[c].frame).translation().x();
        input.measured_forces_N[cs] =
            Vector3(-kEnvironmentStiffness_Npm * std::max(0.0, x - kBoxSideX_m), 0, 0);
      } else {
        input.measured_forces_N[cs] = output.contact_forces_N[cs];
      }
    }
  }

  // One control tick: measure, solve, take the command as the new state.
  ControllerStatus step() {
    if (worker) {
      const balance::Region* latest = worker->acquire_latest();
      input.region = latest && latest->status == balance::RegionStatus::kOk ? latest : nullptr;
    }
    measure();
    const ControllerStatus st = update(*model, settings, *data, input, output);
    if (on_tick) on_tick(*this, st);
    if (st == ControllerStatus::kOk) {
      input.q = output.q_next;
      input.v = output.v_next;
    } else {
      input.v.setZero();
    }
    time_s += settings.dt_s;
    return st;
  }

  // Moves a palm with a frame task to `target` (surface frame) over `duration_s`.
  ControllerStatus reach(int surface, const Isometry3& target, double duration_s, int* failures) {
    const Isometry3 start = surface_pose(surface);
    FrameTask task;
    task.frame = surfaces.surfaces[surface].frame;
    task.stiffness = 200.0;
    task.damping = 28.3;
    const int slot = input.frame_tasks.size();
    (void)input.frame_tasks.push_back(task);
    const Eigen::Quaterniond q0(start.linear()), q1(target.linear());
    const double t0 = time_s;
    ControllerStatus last = ControllerStatus::kOk;
    while (time_s < t0 + duration_s + 0.5) {
      const double s = smooth_step(time_s, t0, duration_s);
      Isometry3 pose = Isometry3::Identity();
      pose.translation() = (1 - s) * start.translation() + s * target.translation();
      pose.linear() = q0.slerp(s, q1).toRotationMatrix();
      input.frame_tasks[slot].target = pose;
      last = step();
      if (last != ControllerStatus::kOk && failures) ++*failures;
    }
    input.frame_tasks.pop_back();
    return last;
  }

  // Puts a palm into contact: force bound and target ramp up over `ramp_s`; the normal axis
  // is left to the force admittance task.
  ControllerStatus make_contact(int surface, double force_N, double ramp_s, int* contact_index,
                                int* failures) {
    ContactConstraint c = contact_of(surface, 0.5);
    c.constrained_axes[2] = false;
    c.max_normal_force_N = 0.0;
    *contact_index = input.contacts.size();
    (void)input.contacts.push_back(c);
    ForceAdmittanceTask f;
    f.contact = *contact_index;
    const int slot = input.force_tasks.size();
    (void)input.force_tasks.push_back(f);
    (void)update_region();
    const double t0 = time_s;
    ControllerStatus last = ControllerStatus::kOk;
    int tick = 0;
    while (time_s < t0 + ramp_s + 1.0) {
      const double s = smooth_step(time_s, t0, ramp_s);
      input.contacts[*contact_index].max_normal_force_N = 2.0 * force_N * s + 1e-9;
      input.force_tasks[slot].target_normal_force_N = force_N * s;
      if (tick++ % 20 == 0) (void)update_region();
      last = step();
      if (last != ControllerStatus::kOk && failures) ++*failures;
    }
    input.contacts[*contact_index].max_normal_force_N = 2.0 * force_N;
    (void)update_region();
    return last;
  }

  // Runs the script up to `stage`; returns the number of ticks that did not solve.
  int run_to(SceneStage stage) {
    int failures = 0;
    for (int i = 0; i < 100; ++i)
      if (step() != ControllerStatus::kOk) ++failures;
    if (stage == SceneStage::kStanding) return failures;
    // Right palm: facing down onto the table (surface z up = world z), fingers forward (the
    // right palm's y runs towards the wrist: y = -x).
    Isometry3 above = Isometry3::Identity();
    above.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3::UnitZ()).toRotationMatrix();
    above.translation() = Vector3(0.40, -0.30, kTableHeight_m + 0.05);
    (void)reach(right_hand, above, 2.0, &failures);
    Isometry3 touch = above;
    touch.translation().z() = kTableHeight_m;
    (void)reach(right_hand, touch, 0.5, &failures);
    (void)make_contact(right_hand, kTableForce_N, 1.0, &table_contact, &failures);
    if (stage == SceneStage::kTable) return failures;
    // Left palm: facing forward onto the box side (surface z = -x: the box pushes back),
    // fingers up (the left palm's y runs towards the fingers: y = z, x = -y).
    Isometry3 before = Isometry3::Identity();
    before.linear() << 0, 0, -1,  //
        -1, 0, 0,                 //
        0, 1, 0;
    before.translation() = Vector3(kBoxSideX_m - 0.05, 0.30, 0.85);
    (void)reach(left_hand, before, 2.0, &failures);
    Isometry3 at = before;
    at.translation().x() = kBoxSideX_m;
    (void)reach(left_hand, at, 0.5, &failures);
    (void)make_contact(left_hand, kBoxForce_N, 1.0, &box_contact, &failures);
    return failures;
  }
};

}  // namespace wbc::test
