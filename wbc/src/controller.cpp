// The whole-body QP controller: its set-up, the input checks, the solve of the built QP and
// the safe hold. The QP itself is built in controller_build_qp.cpp.
#include "wbc/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <type_traits>

#include "balance/workspace_memory.hpp"
#include "controller_internal.hpp"

namespace wbc {

using detail::fail;
using detail::unit_edge_wrench;

namespace {

bool finite3(const Vector3& v) { return v.allFinite(); }

// Writes the safe hold: keep the current command, stop, no acceleration.
void write_hold(const Model& model, const ControllerData& data, const ControllerInput& input,
                bool dynamics_valid, ControllerOutput& out) {
  const int nv = model.nv();
  out.hold = true;
  out.qdd.setZero(nv);
  out.torques_Nm.setZero(model.n_joints);
  if (dynamics_valid) out.torques_Nm = data.dynamics.gravity_torques.tail(model.n_joints);
  for (auto& f : out.contact_forces_N) f.setZero();
  for (auto& m : out.contact_moments_Nm) m.setZero();
  out.q_next = input.q;
  if (out.q_next.joint_positions.size() != model.n_joints ||
      !out.q_next.joint_positions.allFinite() || !out.q_next.base_position_m.allFinite() ||
      !out.q_next.base_orientation.coeffs().allFinite()) {
    // The input itself was unusable: the neutral configuration is at least a finite command;
    // callers keep their previous command when the status is kNanInput / kBadInput.
    out.q_next = neutral_configuration(model);
  }
  out.v_next.setZero(nv);
}

}  // namespace

namespace detail {

ControllerStatus fail(ControllerStatus status, const Model& model, const ControllerData& data,
                      const ControllerInput& input, bool dynamics_valid, ControllerOutput& out) {
  out.status = status;
  write_hold(model, data, input, dynamics_valid, out);
  return status;
}

ControllerStatus check_input(const Model& model, const ControllerInput& in) {
  const int nv = model.nv();
  if (in.q.joint_positions.size() != model.n_joints || in.v.size() != nv ||
      in.posture.target_rad.size() != model.n_joints)
    return ControllerStatus::kBadInput;
  if (!in.q.joint_positions.allFinite() || !in.q.base_position_m.allFinite() ||
      !in.q.base_orientation.coeffs().allFinite() || !in.v.allFinite() ||
      !in.posture.target_rad.allFinite())
    return ControllerStatus::kNanInput;
  for (int c = 0; c < in.contacts.size(); ++c) {
    const ContactConstraint& k = in.contacts[c];
    if (k.frame < 0 || k.frame >= model.frames.size() || k.points_m.size() == 0)
      return ControllerStatus::kBadInput;
    for (const auto& p : k.points_m)
      if (!p.allFinite()) return ControllerStatus::kNanInput;
    if (!k.reference_velocity.allFinite() || !k.reference_acceleration.allFinite() ||
        !finite3(in.measured_forces_N[static_cast<std::size_t>(c)]) || std::isnan(k.friction) ||
        std::isnan(k.min_normal_force_N) || std::isnan(k.max_normal_force_N))
      return ControllerStatus::kNanInput;
    if (!(k.friction >= 0.0) || !(k.min_normal_force_N >= 0.0) ||
        k.min_normal_force_N > k.max_normal_force_N || !std::isfinite(k.min_normal_force_N))
      return ControllerStatus::kBadInput;
  }
  if (in.com.enabled && (!in.com.target_m.allFinite() || !in.com.target_velocity_mps.allFinite()))
    return ControllerStatus::kNanInput;
  for (const FrameTask& t : in.frame_tasks) {
    if (t.frame < 0 || t.frame >= model.frames.size()) return ControllerStatus::kBadInput;
    if (!t.target.matrix().allFinite() || !t.target_velocity.allFinite())
      return ControllerStatus::kNanInput;
  }
  for (const ForceAdmittanceTask& t : in.force_tasks) {
    if (t.contact < 0 || t.contact >= in.contacts.size()) return ControllerStatus::kBadInput;
    // The regulated normal axis must be free: a constrained one cannot move with the force.
    if (in.contacts[t.contact].constrained_axes[2]) return ControllerStatus::kBadInput;
    if (!std::isfinite(t.target_normal_force_N)) return ControllerStatus::kNanInput;
  }
  if (in.com_admittance.enabled) {
    const ComAdmittanceTask& t = in.com_admittance;
    if (t.contact < 0 || t.contact >= in.contacts.size()) return ControllerStatus::kBadInput;
    if (!t.target_force_N.allFinite()) return ControllerStatus::kNanInput;
  }
  return ControllerStatus::kOk;
}

}  // namespace detail

const char* to_string(ControllerStatus status) {
  switch (status) {
    case ControllerStatus::kOk:
      return "ok";
    case ControllerStatus::kNanInput:
      return "non-finite input";
    case ControllerStatus::kBadInput:
      return "bad input (index, polygon or task set)";
    case ControllerStatus::kCapacityExceeded:
      return "capacity exceeded";
    case ControllerStatus::kDynamicsError:
      return "dynamics rejected the state";
    case ControllerStatus::kQpInfeasible:
      return "QP infeasible (hold)";
    case ControllerStatus::kQpIterationLimit:
      return "QP iteration limit (hold)";
    case ControllerStatus::kQpFailure:
      return "QP failure (hold)";
    case ControllerStatus::kNanOutput:
      return "non-finite solution (hold)";
    case ControllerStatus::kQpContinued:
      return "QP per-tick change budget reached (hold, continued next tick)";
  }
  return "unknown";
}

Eigen::Matrix3d com_admittance_matrix(const Vector3& r, double mass_kg, double gravity_mps2,
                                      double gain) {
  // From r x f + c x m g = 0 (eq. simplyfied_sum_moments) projected on x and y:
  //   dc_x = (x df_z - z df_x) / (m g),  dc_y = (y df_z - z df_y) / (m g).
  // The paper's printed matrix swaps x and y in the third column; this follows its derivation.
  const double s = gain / (mass_kg * gravity_mps2);
  Eigen::Matrix3d k;
  k << -r.z() * s, 0.0, r.x() * s,  //
      0.0, -r.z() * s, r.y() * s,   //
      0.0, 0.0, 0.0;
  return k;
}

static_assert(std::is_trivially_destructible_v<ControllerData>,
              "a workspace over caller memory ends with the memory");

std::size_t controller_data_memsize() {
  return sizeof(ControllerData) + balance::kWorkspaceAlign;  // any alignment of the memory
}

ControllerData* controller_data_create(void* memory, std::size_t bytes) {
  if (memory == nullptr || bytes < controller_data_memsize()) return nullptr;
  const std::uintptr_t start = balance::align_workspace(reinterpret_cast<std::uintptr_t>(memory));
  return new (reinterpret_cast<void*>(start)) ControllerData();
}

void ControllerDataDeleter::operator()(ControllerData* data) const {
  // make_controller_data() put the workspace at the start of its aligned block.
  balance::free_workspace_memory(data);
}

ControllerDataPtr make_controller_data() {
  const std::size_t bytes = controller_data_memsize();
  void* memory = balance::allocate_workspace_memory(bytes);
  if (memory == nullptr) return nullptr;
  return ControllerDataPtr(controller_data_create(memory, bytes));  // == memory: aligned block
}

ControllerStatus init_controller(const Model& model, const ControllerSettings& settings,
                                 ControllerData& data) {
  if (model.n_joints <= 0 || model.n_joints > kMaxJoints) return ControllerStatus::kBadInput;
  if (!(settings.dt_s > 0.0) || !std::isfinite(settings.dt_s)) return ControllerStatus::kBadInput;
  init_data(model, data.dynamics);
  data.frame_jacobian.setZero(6, model.nv());
  for (auto& j : data.contact_jacobian) j.setZero(6, model.nv());
  data.admittance_filter_mps.fill(0.0);
  data.admittance_reference_m.fill(0.0);
  data.admittance_contact_frame.fill(-1);
  data.com_admittance_filter_mps.setZero();
  data.com_admittance_contact_frame = -1;
  data.selected_planes.clear();
  data.qp_workspace.active_count = 0;
  data.warm_layout = QpWarmLayout{};
  const int max_n = model.nv() + kMaxContacts * kMaxPointsPerContact * kEdgesPerPoint;
  if (max_n > kQpMaxVariables) return ControllerStatus::kCapacityExceeded;
  if (!data.qp.resize(max_n, 6 + 6 * kMaxContacts,
                      kMaxContacts + model.n_joints + kMaxBalancePlanes))
    return ControllerStatus::kCapacityExceeded;
  return ControllerStatus::kOk;
}

void init_input(const Model& model, ControllerInput& input) {
  input.q = neutral_configuration(model);
  input.v.setZero(model.nv());
  input.contacts.clear();
  for (auto& f : input.measured_forces_N) f.setZero();
  input.posture = PostureTask{};
  input.posture.target_rad = input.q.joint_positions;
  input.com = ComTask{};
  input.frame_tasks.clear();
  input.force_tasks.clear();
  input.com_admittance = ComAdmittanceTask{};
  input.region = nullptr;
}

ControllerStatus update(const Model& model, const ControllerSettings& settings,
                        ControllerData& data, const ControllerInput& in, ControllerOutput& out) {
  const ControllerStatus built = build_qp(model, settings, data, in, out);
  if (built != ControllerStatus::kOk) return built;
  return solve_built_qp(model, settings, data, in, out);
}

void prime_working_set(const Model& model, const ControllerSettings& settings, ControllerData& data,
                       const ControllerInput& in, ControllerOutput& out) {
  ControllerSettings uncapped = settings;
  uncapped.max_active_set_changes_per_tick = 0;
  (void)update(model, uncapped, data, in, out);
  data.admittance_contact_frame.fill(-1);
  data.com_admittance_contact_frame = -1;
}

void continue_command(const Model& model, double dt_s, const ControllerInput& in,
                      ControllerOutput& out) {
  out.v_next = in.v;
  integrate(model, in.q, in.v, dt_s, out.q_next);
}

ControllerStatus solve_built_qp(const Model& model, const ControllerSettings& settings,
                                ControllerData& data, const ControllerInput& in,
                                ControllerOutput& out) {
  if (out.status != ControllerStatus::kOk || out.hold)
    return fail(out.status == ControllerStatus::kOk ? ControllerStatus::kBadInput : out.status,
                model, data, in, false, out);
  const int nv = model.nv();
  const int nj = model.n_joints;
  const double dt = settings.dt_s;
  const Data& dyn = data.dynamics;
  const QpProblem& qp = data.qp;
  const int n = qp.n;
  const std::array<int, kMaxContacts>& lambda_offset = data.built_lambda_offset;
  if (data.built_contacts != in.contacts.size())
    return fail(ControllerStatus::kBadInput, model, data, in, false, out);
  QpSettings qp_settings = settings.qp;
  const int tick_cap = settings.max_active_set_changes_per_tick;
  const bool tick_capped = tick_cap > 0 && tick_cap < qp_settings.max_iterations;
  if (tick_capped) qp_settings.max_iterations = tick_cap;
  const QpStatus qs = solve_qp(qp, qp_settings, data.qp_workspace);
  out.qp_status = qs;
  out.qp_iterations = data.qp_workspace.iterations;
  out.qp_active_set = data.qp_workspace.active_count;
  if (qs == QpStatus::kIterationLimit && tick_capped) {
    // The dual iterate is not primal feasible (no command), but its working set is dual
    // feasible: kept as the next tick's warm start (carried over by build_qp).
    return fail(ControllerStatus::kQpContinued, model, data, in, true, out);
  }
  if (qs != QpStatus::kOptimal) {
    data.qp_workspace.active_count = 0;  // do not warm start from a failed solve
    const ControllerStatus st = qs == QpStatus::kInfeasible ? ControllerStatus::kQpInfeasible
                                : qs == QpStatus::kIterationLimit
                                    ? ControllerStatus::kQpIterationLimit
                                    : ControllerStatus::kQpFailure;
    return fail(st, model, data, in, true, out);
  }
  const auto& x = data.qp_workspace.x;
  if (!x.head(n).allFinite()) {
    data.qp_workspace.active_count = 0;
    return fail(ControllerStatus::kNanOutput, model, data, in, true, out);
  }

  // --- Output --------------------------------------------------------------------------
  out.qdd = x.head(nv);
  out.torques_Nm.resize(nj);
  for (int j = 0; j < nj; ++j) {
    // The contact part -(J^T G lambda)_j is subtracted below, contact by contact.
    out.torques_Nm(j) = dyn.mass_matrix.row(6 + j).dot(out.qdd) + dyn.nonlinear_effects(6 + j);
  }
  for (int c = 0; c < in.contacts.size(); ++c) {
    const ContactConstraint& k = in.contacts[c];
    const auto cs = static_cast<std::size_t>(c);
    const Matrix6V& jac = data.contact_jacobian[cs];
    const Matrix3 rot = frame_placement(model, dyn, k.frame).linear();
    // Joints off the contact's chain have a zero Jacobian column: their torque less a zero dot
    // is itself, unless it is a signed zero (then computed as it is for the others).
    std::array<int, kMaxJoints> joints{};
    int count = 0;
    for (int j = 0; j < nj; ++j)
      if ((jac.col(6 + j).array() != 0.0).any() || out.torques_Nm(j) == 0.0)
        joints[static_cast<std::size_t>(count++)] = j;
    Vector6 total = Vector6::Zero();
    int col = lambda_offset[cs];
    for (int p = 0; p < k.points_m.size(); ++p) {
      for (int e = 0; e < kEdgesPerPoint; ++e, ++col) {
        const Vector6 wrench = x(col) * unit_edge_wrench(rot, k.points_m[p], k.friction, e);
        total += wrench;
        for (int i = 0; i < count; ++i) {
          const int j = joints[static_cast<std::size_t>(i)];
          out.torques_Nm(j) -= jac.col(6 + j).dot(wrench);
        }
      }
    }
    out.contact_forces_N[cs] = total.head<3>();
    out.contact_moments_Nm[cs] = total.tail<3>();
  }
  for (int c = in.contacts.size(); c < kMaxContacts; ++c) {
    out.contact_forces_N[static_cast<std::size_t>(c)].setZero();
    out.contact_moments_Nm[static_cast<std::size_t>(c)].setZero();
  }

  // Twice integrated into the next position command (semi-implicit Euler).
  out.v_next = in.v + out.qdd * dt;
  integrate(model, in.q, out.v_next, dt, out.q_next);
  out.status = ControllerStatus::kOk;
  return ControllerStatus::kOk;
}

}  // namespace wbc
