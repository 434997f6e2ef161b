// The whole-body QP controller: builds the QP of controller.hpp each cycle and solves it.
#include "wbc/controller.hpp"

#include <algorithm>
#include <cmath>

namespace wbc {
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

ControllerStatus fail(ControllerStatus status, const Model& model, const ControllerData& data,
                      const ControllerInput& input, bool dynamics_valid, ControllerOutput& out) {
  out.status = status;
  write_hold(model, data, input, dynamics_valid, out);
  return status;
}

// Orientation error log(R_target R^T) as a rotation vector (world axes).
Vector3 rotation_error(const Matrix3& target, const Matrix3& current) {
  const Eigen::AngleAxisd aa(Matrix3(target * current.transpose()));
  return aa.axis() * aa.angle();
}

// Wrench at the surface frame origin of a unit weight on edge `e` of the friction pyramid of
// the point `point_m` (surface xy): edges n + mu (+-t1, +-t2), so n . edge = 1. World axes.
Vector6 unit_edge_wrench(const Matrix3& rot, const Eigen::Vector2d& point_m, double friction,
                         int e) {
  const Vector3 tangent = (e < 2 ? rot.col(0) : rot.col(1)) * ((e % 2 == 0) ? 1.0 : -1.0);
  const Vector3 edge = rot.col(2) + friction * tangent;
  const Vector3 r = rot * Vector3(point_m.x(), point_m.y(), 0.0);
  Vector6 wrench;
  wrench.head<3>() = edge;  // (not a comma initializer: GCC 12 -Warray-bounds with AVX)
  wrench.tail<3>() = r.cross(edge);
  return wrench;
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

// Adds w * |A qdd - b|^2 for one task row (A over the nv acceleration columns).
template <typename Row>
void add_task_row(QpProblem& qp, int nv, const Row& a, double b, double w) {
  if (w <= 0.0) return;
  qp.H.topLeftCorner(nv, nv).noalias() += w * a.transpose() * a;
  qp.g.head(nv).noalias() -= (w * b) * a.transpose();
}

}  // namespace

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
  data.selected_planes.clear();
  data.qp_workspace.active_count = 0;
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

ControllerStatus build_qp(const Model& model, const ControllerSettings& settings,
                          ControllerData& data, const ControllerInput& in, ControllerOutput& out) {
  const int nv = model.nv();
  const int nj = model.n_joints;
  const double dt = settings.dt_s;
  out.hold = false;
  out.qp_iterations = 0;
  out.qp_active_set = 0;
  out.balance_rows = 0;
  out.balance_margin_m = kInf;
  out.qp_status = QpStatus::kOptimal;
  out.dynamics_status = DynamicsStatus::kOk;
  out.com_admittance_velocity_mps.setZero();
  out.admittance_velocity_mps.fill(0.0);
  out.status = ControllerStatus::kOk;
  data.built_contacts = -1;

  const ControllerStatus input_status = check_input(model, in);
  if (input_status != ControllerStatus::kOk) return fail(input_status, model, data, in, false, out);

  // --- Dynamics at the current state ----------------------------------------------------
  Data& dyn = data.dynamics;
  out.dynamics_status = forward_kinematics(model, dyn, in.q, in.v);
  if (out.dynamics_status != DynamicsStatus::kOk)
    return fail(ControllerStatus::kDynamicsError, model, data, in, false, out);
  compute_mass_matrix(model, dyn);
  compute_nonlinear_effects(model, dyn);
  compute_com(model, dyn);
  out.com_m = dyn.com_m;
  out.com_velocity_mps = dyn.com_velocity_mps;

  // --- Sizes --------------------------------------------------------------------------
  std::array<int, kMaxContacts> lambda_offset{};
  int n = nv;
  int me = 6;
  for (int c = 0; c < in.contacts.size(); ++c) {
    lambda_offset[static_cast<std::size_t>(c)] = n;
    n += in.contacts[c].points_m.size() * kEdgesPerPoint;
    for (bool axis : in.contacts[c].constrained_axes) me += axis ? 1 : 0;
  }
  data.lambda_count = n - nv;
  int torque_rows = 0;
  if (settings.torque_limits)
    for (int j = 0; j < nj; ++j)
      if (std::isfinite(model.limits[static_cast<std::size_t>(j)].effort_max)) ++torque_rows;

  // Balance planes within the activation distance, nearest first.
  data.selected_planes.clear();
  const BalanceConstraintSettings& bal = settings.balance;
  const bool region_ok = in.region != nullptr && in.region->status == balance::RegionStatus::kOk &&
                         in.region->halfspaces.size() > 0;
  std::array<double, kMaxBalancePlanes> plane_distance{};
  if (region_ok) {
    const int max_planes = std::clamp(bal.max_planes, 0, kMaxBalancePlanes);
    for (int h = 0; h < in.region->halfspaces.size(); ++h) {
      const balance::Halfspace3& hs = in.region->halfspaces[h];
      const double d = hs.offset - hs.normal.dot(dyn.com_m);
      out.balance_margin_m = std::min(out.balance_margin_m, d);
      if (!bal.enabled || d >= bal.activation_distance_m || max_planes == 0) continue;
      // Insertion into the sorted, bounded list.
      int count = data.selected_planes.size();
      if (count == max_planes && d >= plane_distance[static_cast<std::size_t>(count - 1)]) continue;
      if (count < max_planes) {
        (void)data.selected_planes.push_back(h);
        ++count;
      }
      int i = count - 1;
      while (i > 0 && plane_distance[static_cast<std::size_t>(i - 1)] > d) {
        plane_distance[static_cast<std::size_t>(i)] =
            plane_distance[static_cast<std::size_t>(i - 1)];
        data.selected_planes[i] = data.selected_planes[i - 1];
        --i;
      }
      plane_distance[static_cast<std::size_t>(i)] = d;
      data.selected_planes[i] = h;
    }
  }
  const int mi = in.contacts.size() + torque_rows + data.selected_planes.size();
  out.qp_variables = n;
  out.qp_equalities = me;
  out.qp_inequalities = mi;
  QpProblem& qp = data.qp;
  if (n > kQpMaxVariables || me > kQpMaxEqualities || mi > kQpMaxInequalities ||
      !qp.resize(n, me, mi))
    return fail(ControllerStatus::kCapacityExceeded, model, data, in, true, out);
  qp.H.setZero();
  qp.g.setZero();
  qp.A_eq.setZero();
  qp.b_eq.setZero();
  qp.C.setZero();

  // --- Floating-base dynamics: M_b qdd - sum J_b^T G lambda = -h_b ------------------------
  qp.A_eq.block(0, 0, 6, nv) = dyn.mass_matrix.topRows(6);
  qp.b_eq.head(6) = -dyn.nonlinear_effects.head(6);

  // Torque rows: tau_j = M_j qdd + h_j - (J^T G)_j lambda within +-tau_max.
  std::array<int, kMaxJoints> torque_row_of_joint{};
  {
    int r = in.contacts.size();
    for (int j = 0; j < nj; ++j) {
      const double tmax = model.limits[static_cast<std::size_t>(j)].effort_max;
      torque_row_of_joint[static_cast<std::size_t>(j)] = -1;
      if (!settings.torque_limits || !std::isfinite(tmax)) continue;
      torque_row_of_joint[static_cast<std::size_t>(j)] = r;
      qp.C.block(r, 0, 1, nv) = dyn.mass_matrix.row(6 + j);
      qp.l(r) = -tmax - dyn.nonlinear_effects(6 + j);
      qp.u(r) = tmax - dyn.nonlinear_effects(6 + j);
      ++r;
    }
  }

  // --- Contacts ------------------------------------------------------------------------
  int eq_row = 6;
  for (int c = 0; c < in.contacts.size(); ++c) {
    const ContactConstraint& k = in.contacts[c];
    const auto cs = static_cast<std::size_t>(c);
    Matrix6V& jac = data.contact_jacobian[cs];
    frame_jacobian(model, dyn, k.frame, jac);
    const Isometry3 pose = frame_placement(model, dyn, k.frame);
    const Vector6 vel = frame_velocity(model, dyn, k.frame);
    const Vector6 drift = frame_drift(model, dyn, k.frame);
    const Matrix3 rot = pose.linear();

    int col = lambda_offset[cs];
    for (int p = 0; p < k.points_m.size(); ++p) {
      for (int e = 0; e < kEdgesPerPoint; ++e, ++col) {
        const Vector6 wrench = unit_edge_wrench(rot, k.points_m[p], k.friction, e);
        // Generalized force of a unit edge weight: J^T w (nv).
        for (int i = 0; i < 6; ++i) qp.A_eq(i, col) = -jac.col(i).dot(wrench);
        for (int j = 0; j < nj; ++j) {
          const int row = torque_row_of_joint[static_cast<std::size_t>(j)];
          if (row >= 0) qp.C(row, col) = -jac.col(6 + j).dot(wrench);
        }
        qp.x_lower(col) = 0.0;
      }
    }
    // Normal-force bounds: the normal force is the sum of the contact's edge weights.
    const int nl = k.points_m.size() * kEdgesPerPoint;
    qp.C.block(c, lambda_offset[cs], 1, nl).setOnes();
    qp.l(c) = k.min_normal_force_N;
    qp.u(c) = k.max_normal_force_N;

    // Motion of the constrained axes (surface frame): s^T (J qdd + drift) = s^T a_ref.
    const Vector6 a_des =
        k.reference_acceleration + k.velocity_gain_per_s * (k.reference_velocity - vel) - drift;
    for (int axis = 0; axis < 6; ++axis) {
      if (!k.constrained_axes[static_cast<std::size_t>(axis)]) continue;
      const Vector3 s = rot.col(axis % 3);
      const int block = axis < 3 ? 0 : 3;
      qp.A_eq.block(eq_row, 0, 1, nv) = s.transpose() * jac.middleRows(block, 3);
      qp.b_eq(eq_row) = s.dot(a_des.segment<3>(block));
      ++eq_row;
    }
  }

  // --- Joint position / velocity limits as velocity dampers (bounds on qdd) ---------------
  const JointDamperSettings& jd = settings.joint_dampers;
  for (int j = 0; j < nj; ++j) {
    const JointLimits& lim = model.limits[static_cast<std::size_t>(j)];
    const double q = in.q.joint_positions(j), qd = in.v(6 + j);
    double lo = -kInf, hi = kInf;
    const double vmax = jd.velocity_limit_scale * lim.velocity_max;
    if (std::isfinite(vmax)) {
      hi = std::min(hi, (vmax - qd) / dt);
      lo = std::max(lo, (-vmax - qd) / dt);
    }
    const double span = jd.activation_distance_rad - jd.safety_distance_rad;
    const double d_lower = q - lim.position_min;
    if (d_lower < jd.activation_distance_rad)
      lo = std::max(lo, (-jd.damping_radps * (d_lower - jd.safety_distance_rad) / span - qd) / dt);
    const double d_upper = lim.position_max - q;
    if (d_upper < jd.activation_distance_rad)
      hi = std::min(hi, (jd.damping_radps * (d_upper - jd.safety_distance_rad) / span - qd) / dt);
    if (lo > hi) lo = hi = 0.5 * (lo + hi);  // contradictory dampers: the compromise
    qp.x_lower(6 + j) = lo;
    qp.x_upper(6 + j) = hi;
  }

  // --- Balance region planes with a velocity damper -------------------------------------
  {
    int r = in.contacts.size() + torque_rows;
    const double span = bal.activation_distance_m - bal.safety_distance_m;
    for (int i = 0; i < data.selected_planes.size(); ++i, ++r) {
      const balance::Halfspace3& hs = in.region->halfspaces[data.selected_planes[i]];
      const double d = plane_distance[static_cast<std::size_t>(i)];
      // d_dot(t+dt) >= -xi (d - ds)/(di - ds), d = b - a.c  =>  a.cdd <= rhs.
      const double rhs = (bal.damping_mps * (d - bal.safety_distance_m) / span -
                          hs.normal.dot(dyn.com_velocity_mps)) /
                             dt -
                         hs.normal.dot(dyn.com_drift_mps2);
      qp.C.block(r, 0, 1, nv) = hs.normal.transpose() * dyn.com_jacobian;
      qp.l(r) = -kInf;
      qp.u(r) = rhs;
    }
    out.balance_rows = data.selected_planes.size();
  }

  // --- Tasks ---------------------------------------------------------------------------
  // Regularisation keeps H positive definite whatever the task set.
  for (int i = 0; i < nv; ++i) qp.H(i, i) += settings.qdd_regularization;
  for (int i = nv; i < n; ++i) qp.H(i, i) += settings.force_regularization;

  // Posture: qdd_j = Kp (q_ref - q) - Kd qd.
  {
    const PostureTask& t = in.posture;
    for (int j = 0; j < nj; ++j) {
      const double a =
          t.stiffness * (t.target_rad(j) - in.q.joint_positions(j)) - t.damping * in.v(6 + j);
      qp.H(6 + j, 6 + j) += t.weight;
      qp.g(6 + j) -= t.weight * a;
    }
  }
  if (in.com.enabled) {
    const ComTask& t = in.com;
    const Vector3 a = t.stiffness * (t.target_m - dyn.com_m) +
                      t.damping * (t.target_velocity_mps - dyn.com_velocity_mps) -
                      dyn.com_drift_mps2;
    for (int i = 0; i < 3; ++i)
      add_task_row(qp, nv, dyn.com_jacobian.row(i), a(i), t.weight * t.axis_weights(i));
  }
  for (const FrameTask& t : in.frame_tasks) {
    frame_jacobian(model, dyn, t.frame, data.frame_jacobian);
    const Isometry3 pose = frame_placement(model, dyn, t.frame);
    Vector6 err;
    err << t.target.translation() - pose.translation(),
        rotation_error(t.target.linear(), pose.linear());
    const Vector6 a = t.stiffness * err +
                      t.damping * (t.target_velocity - frame_velocity(model, dyn, t.frame)) -
                      frame_drift(model, dyn, t.frame);
    for (int i = 0; i < 6; ++i)
      add_task_row(qp, nv, data.frame_jacobian.row(i), a(i), t.weight * t.axis_weights(i));
  }
  // Contact-force admittance along each regulated contact's normal.
  for (int i = 0; i < in.force_tasks.size(); ++i) {
    const ForceAdmittanceTask& t = in.force_tasks[i];
    const auto is = static_cast<std::size_t>(i);
    const ContactConstraint& k = in.contacts[t.contact];
    const auto cs = static_cast<std::size_t>(t.contact);
    const Isometry3 pose = frame_placement(model, dyn, k.frame);
    const Vector3 normal = pose.linear().col(2);
    const double position = normal.dot(pose.translation());
    if (data.admittance_contact_frame[is] != k.frame) {
      data.admittance_contact_frame[is] = k.frame;  // a new task starts from rest, here
      data.admittance_filter_mps[is] = 0.0;
      data.admittance_reference_m[is] = position;
    }
    const double f_measured = normal.dot(in.measured_forces_N[cs]);
    // Too little force: move along -normal, into the environment.
    const double v_raw =
        std::clamp(-t.admittance_mps_per_N * (t.target_normal_force_N - f_measured),
                   -t.max_velocity_mps, t.max_velocity_mps);
    const double alpha = dt / (std::max(t.filter_time_constant_s, 0.0) + dt);
    data.admittance_filter_mps[is] += alpha * (v_raw - data.admittance_filter_mps[is]);
    const double v_ref = data.admittance_filter_mps[is];
    out.admittance_velocity_mps[is] = v_ref;
    data.admittance_reference_m[is] = std::clamp(data.admittance_reference_m[is] + v_ref * dt,
                                                 position - t.max_lead_m, position + t.max_lead_m);
    const Matrix6V& jac = data.contact_jacobian[cs];
    const Vector6 vel = frame_velocity(model, dyn, k.frame);
    const Vector6 drift = frame_drift(model, dyn, k.frame);
    const double a = t.stiffness * (data.admittance_reference_m[is] - position) +
                     t.damping * (v_ref - normal.dot(vel.head<3>())) - normal.dot(drift.head<3>());
    add_task_row(qp, nv, normal.transpose() * jac.topRows(3), a, t.weight);
    // Force distribution towards the target (weights of this contact sum to its normal force).
    const int off = lambda_offset[cs];
    const int nl = k.points_m.size() * kEdgesPerPoint;
    qp.H.block(off, off, nl, nl).array() += t.force_weight;
    qp.g.segment(off, nl).array() -= t.force_weight * t.target_normal_force_N;
  }
  // The paper's CoM admittance task: damping-only CoM velocity task, cd_ref = K (f_tar - f_mes).
  if (in.com_admittance.enabled) {
    const ComAdmittanceTask& t = in.com_admittance;
    const auto cs = static_cast<std::size_t>(t.contact);
    Vector3 reference = Vector3::Zero();
    int others = 0;
    for (int c = 0; c < in.contacts.size(); ++c) {
      if (c == t.contact) continue;
      reference += frame_placement(model, dyn, in.contacts[c].frame).translation();
      ++others;
    }
    if (others > 0) reference /= others;
    const Vector3 r =
        frame_placement(model, dyn, in.contacts[t.contact].frame).translation() - reference;
    const Eigen::Matrix3d gain =
        com_admittance_matrix(r, model.total_mass_kg, -model.gravity_mps2.z(), t.gain);
    Vector3 cd_ref = gain * (t.target_force_N - in.measured_forces_N[cs]);
    const double norm = cd_ref.norm();
    if (norm > t.max_velocity_mps) cd_ref *= t.max_velocity_mps / norm;
    out.com_admittance_velocity_mps = cd_ref;
    for (int i = 0; i < 2; ++i) {
      const double a = t.damping * (cd_ref(i) - dyn.com_velocity_mps(i)) - dyn.com_drift_mps2(i);
      add_task_row(qp, nv, dyn.com_jacobian.row(i), a, t.weight);
    }
  }

  data.built_contacts = in.contacts.size();
  data.built_lambda_offset = lambda_offset;
  return ControllerStatus::kOk;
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
  const QpStatus qs = solve_qp(qp, settings.qp, data.qp_workspace);
  out.qp_status = qs;
  out.qp_iterations = data.qp_workspace.iterations;
  out.qp_active_set = data.qp_workspace.active_count;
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
    Vector6 total = Vector6::Zero();
    int col = lambda_offset[cs];
    for (int p = 0; p < k.points_m.size(); ++p) {
      for (int e = 0; e < kEdgesPerPoint; ++e, ++col) {
        const Vector6 wrench = x(col) * unit_edge_wrench(rot, k.points_m[p], k.friction, e);
        total += wrench;
        for (int j = 0; j < nj; ++j) out.torques_Nm(j) -= jac.col(6 + j).dot(wrench);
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
