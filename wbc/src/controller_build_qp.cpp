// The whole-body QP of controller.hpp, built each cycle: sizes, the constraint rows (dynamics,
// contacts, joint dampers, balance planes) and the tasks (posture, CoM, frames, force and CoM
// admittance).
#include <algorithm>
#include <cmath>

#include "controller_internal.hpp"
#include "wbc/controller.hpp"

namespace wbc {

namespace {

using detail::check_input;
using detail::fail;
using detail::unit_edge_wrench;

// Orientation error log(R_target R^T) as a rotation vector (world axes).
Vector3 rotation_error(const Matrix3& target, const Matrix3& current) {
  const Eigen::AngleAxisd aa(Matrix3(target * current.transpose()));
  return aa.axis() * aa.angle();
}

// Adds w * |A qdd - b|^2 for one task row (A over the nv acceleration columns): H += w a^T a,
// entry (i, j) += a_j (w a_i) as Eigen's outer product does, on the lower triangle only (the
// solver reads no other; mirror_acceleration_block() fills the upper one once every task is in)
// and over the nonzero columns of a only (a frame's row is zero off its chain's joints and the
// base; the products skipped are exact zeros, and no entry of H is -0, so adding them is the
// identity).
template <typename Row>
void add_task_row(QpProblem& qp, int nv, const Row& row, double b, double w) {
  if (w <= 0.0) return;
  const Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxDof> a = row;
  int nonzero[kMaxDof];
  double wa[kMaxDof];
  int count = 0;
  for (int j = 0; j < nv; ++j) {
    if (a(j) == 0.0) continue;
    nonzero[count] = j;
    wa[count++] = w * a(j);
  }
  double* h = qp.H.data();
  const std::ptrdiff_t stride = qp.H.rows();
  for (int k = 0; k < count; ++k) {
    const int j = nonzero[k];
    const double aj = a(j);
    double* col = h + j * stride;
    for (int m = k; m < count; ++m) col[nonzero[m]] += aj * wa[m];
  }
  qp.g.head(nv).noalias() -= (w * b) * a.transpose();
}

// The upper triangle of H's acceleration block from its lower one (add_task_row writes only the
// lower).
void mirror_acceleration_block(QpProblem& qp, int nv) {
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < j; ++i) qp.H(i, j) = qp.H(j, i);
}

// Where each block of the QP lives: the contacts' edge-weight columns, the torque row of each
// joint (-1: none), the selected balance planes' distances (nearest first).
struct QpLayout {
  std::array<int, kMaxContacts> lambda_offset{};
  std::array<int, kMaxJoints> torque_row_of_joint{};
  std::array<double, kMaxBalancePlanes> plane_distance{};
  int n = 0;   // variables
  int me = 0;  // equalities
  int torque_rows = 0;
};

// Variables and equality rows: qdd, then each contact's edge weights; 6 + its constrained axes.
void size_qp(const Model& model, const ControllerSettings& settings, const ControllerInput& in,
             ControllerData& data, QpLayout& layout) {
  const int nv = model.nv();
  layout.n = nv;
  layout.me = 6;
  for (int c = 0; c < in.contacts.size(); ++c) {
    layout.lambda_offset[static_cast<std::size_t>(c)] = layout.n;
    layout.n += in.contacts[c].points_m.size() * kEdgesPerPoint;
    for (bool axis : in.contacts[c].constrained_axes) layout.me += axis ? 1 : 0;
  }
  data.lambda_count = layout.n - nv;
  layout.torque_rows = 0;
  if (settings.torque_limits)
    for (int j = 0; j < model.n_joints; ++j)
      if (std::isfinite(model.limits[static_cast<std::size_t>(j)].effort_max)) ++layout.torque_rows;
}

// Balance planes within the activation distance, nearest first (and the margin to the nearest).
void select_balance_planes(const ControllerSettings& settings, const ControllerInput& in,
                           const Vector3& com_m, ControllerData& data, QpLayout& layout,
                           ControllerOutput& out) {
  data.selected_planes.clear();
  const BalanceConstraintSettings& bal = settings.balance;
  const bool region_ok = in.region != nullptr && in.region->status == balance::RegionStatus::kOk &&
                         in.region->halfspaces.size() > 0;
  std::array<double, kMaxBalancePlanes>& plane_distance = layout.plane_distance;
  if (!region_ok) return;
  const int max_planes = std::clamp(bal.max_planes, 0, kMaxBalancePlanes);
  for (int h = 0; h < in.region->halfspaces.size(); ++h) {
    const balance::Halfspace3& hs = in.region->halfspaces[h];
    const double d = hs.offset - hs.normal.dot(com_m);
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
      plane_distance[static_cast<std::size_t>(i)] = plane_distance[static_cast<std::size_t>(i - 1)];
      data.selected_planes[i] = data.selected_planes[i - 1];
      --i;
    }
    plane_distance[static_cast<std::size_t>(i)] = d;
    data.selected_planes[i] = h;
  }
}

// Floating-base dynamics: M_b qdd - sum J_b^T G lambda = -h_b; torque rows: tau_j = M_j qdd +
// h_j - (J^T G)_j lambda within +-tau_max (their lambda columns come with the contacts).
void add_dynamics_rows(const Model& model, const ControllerSettings& settings, const Data& dyn,
                       const ControllerInput& in, QpProblem& qp, QpLayout& layout) {
  const int nv = model.nv();
  qp.A_eq.block(0, 0, 6, nv) = dyn.mass_matrix.topRows(6);
  qp.b_eq.head(6) = -dyn.nonlinear_effects.head(6);
  int r = in.contacts.size();
  for (int j = 0; j < model.n_joints; ++j) {
    const double tmax = model.limits[static_cast<std::size_t>(j)].effort_max;
    layout.torque_row_of_joint[static_cast<std::size_t>(j)] = -1;
    if (!settings.torque_limits || !std::isfinite(tmax)) continue;
    layout.torque_row_of_joint[static_cast<std::size_t>(j)] = r;
    qp.C.block(r, 0, 1, nv) = dyn.mass_matrix.row(6 + j);
    qp.l(r) = -tmax - dyn.nonlinear_effects(6 + j);
    qp.u(r) = tmax - dyn.nonlinear_effects(6 + j);
    ++r;
  }
}

// Each contact: its edge weights in the dynamics and torque rows, its normal-force bounds, and
// the motion of its constrained axes.
void add_contact_rows(const Model& model, Data& dyn, const ControllerInput& in,
                      ControllerData& data, QpProblem& qp, const QpLayout& layout) {
  const int nv = model.nv();
  const int nj = model.n_joints;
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

    int col = layout.lambda_offset[cs];
    for (int p = 0; p < k.points_m.size(); ++p) {
      for (int e = 0; e < kEdgesPerPoint; ++e, ++col) {
        const Vector6 wrench = unit_edge_wrench(rot, k.points_m[p], k.friction, e);
        // Generalized force of a unit edge weight: J^T w (nv).
        for (int i = 0; i < 6; ++i) qp.A_eq(i, col) = -jac.col(i).dot(wrench);
        for (int j = 0; j < nj; ++j) {
          const int row = layout.torque_row_of_joint[static_cast<std::size_t>(j)];
          if (row >= 0) qp.C(row, col) = -jac.col(6 + j).dot(wrench);
        }
        qp.x_lower(col) = 0.0;
      }
    }
    // Normal-force bounds: the normal force is the sum of the contact's edge weights.
    const int nl = k.points_m.size() * kEdgesPerPoint;
    qp.C.block(c, layout.lambda_offset[cs], 1, nl).setOnes();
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
}

// Joint position / velocity limits as velocity dampers (bounds on qdd).
void add_joint_dampers(const Model& model, const ControllerSettings& settings,
                       const ControllerInput& in, QpProblem& qp) {
  const double dt = settings.dt_s;
  const JointDamperSettings& jd = settings.joint_dampers;
  for (int j = 0; j < model.n_joints; ++j) {
    const JointLimits& lim = model.limits[static_cast<std::size_t>(j)];
    const double q = in.q.joint_positions(j), qd = in.v(6 + j);
    double lo = -balance::kInfinity, hi = balance::kInfinity;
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
}

// The selected balance region planes with a velocity damper.
void add_balance_rows(const Model& model, const ControllerSettings& settings,
                      const ControllerInput& in, const Data& dyn, const ControllerData& data,
                      const QpLayout& layout, QpProblem& qp, ControllerOutput& out) {
  const int nv = model.nv();
  const double dt = settings.dt_s;
  const BalanceConstraintSettings& bal = settings.balance;
  int r = in.contacts.size() + layout.torque_rows;
  const double span = bal.activation_distance_m - bal.safety_distance_m;
  for (int i = 0; i < data.selected_planes.size(); ++i, ++r) {
    const balance::Halfspace3& hs = in.region->halfspaces[data.selected_planes[i]];
    const double d = layout.plane_distance[static_cast<std::size_t>(i)];
    // d_dot(t+dt) >= -xi (d - ds)/(di - ds), d = b - a.c  =>  a.cdd <= rhs.
    const double rhs = (bal.damping_mps * (d - bal.safety_distance_m) / span -
                        hs.normal.dot(dyn.com_velocity_mps)) /
                           dt -
                       hs.normal.dot(dyn.com_drift_mps2);
    qp.C.block(r, 0, 1, nv) = hs.normal.transpose() * dyn.com_jacobian;
    qp.l(r) = -balance::kInfinity;
    qp.u(r) = rhs;
  }
  out.balance_rows = data.selected_planes.size();
}

// Regularisation (keeps H positive definite whatever the task set), posture, CoM, frame poses.
void add_motion_tasks(const Model& model, const ControllerSettings& settings, Data& dyn,
                      const ControllerInput& in, ControllerData& data, QpProblem& qp, int n) {
  const int nv = model.nv();
  const int nj = model.n_joints;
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
}

// Contact-force admittance along each regulated contact's normal, and the force distribution.
void add_force_admittance_tasks(const Model& model, const ControllerSettings& settings, Data& dyn,
                                const ControllerInput& in, ControllerData& data,
                                const QpLayout& layout, QpProblem& qp, ControllerOutput& out) {
  const int nv = model.nv();
  const double dt = settings.dt_s;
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
    const int off = layout.lambda_offset[cs];
    const int nl = k.points_m.size() * kEdgesPerPoint;
    qp.H.block(off, off, nl, nl).array() += t.force_weight;
    qp.g.segment(off, nl).array() -= t.force_weight * t.target_normal_force_N;
  }
}

// The paper's CoM admittance task: damping-only CoM velocity task, cd_ref = K (f_tar - f_mes).
void add_com_admittance_task(const Model& model, const ControllerSettings& settings, Data& dyn,
                             const ControllerInput& in, ControllerData& data, QpProblem& qp,
                             ControllerOutput& out) {
  const int nv = model.nv();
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
  const int frame = in.contacts[t.contact].frame;
  if (data.com_admittance_contact_frame != frame) {
    data.com_admittance_contact_frame = frame;  // a new task starts from rest
    data.com_admittance_filter_mps.setZero();
  }
  const double alpha = settings.dt_s / (std::max(t.filter_time_constant_s, 0.0) + settings.dt_s);
  data.com_admittance_filter_mps += alpha * (cd_ref - data.com_admittance_filter_mps);
  cd_ref = data.com_admittance_filter_mps;
  out.com_admittance_velocity_mps = cd_ref;
  for (int i = 0; i < 2; ++i) {
    const double a = t.damping * (cd_ref(i) - dyn.com_velocity_mps(i)) - dyn.com_drift_mps2(i);
    add_task_row(qp, nv, dyn.com_jacobian.row(i), a, t.weight);
  }
}

bool has_force_task(const ControllerInput& in, int contact) {
  for (int t = 0; t < in.force_tasks.size(); ++t)
    if (in.force_tasks[t].contact == contact) return true;
  return false;
}

// The layout of the QP just built (for the next tick's warm start).
void record_layout(const ControllerInput& in, const QpLayout& layout, const ControllerData& data,
                   int nv, QpWarmLayout& out) {
  out.contacts = in.contacts.size();
  out.torque_rows = layout.torque_rows;
  out.nv = nv;
  for (int c = 0; c < in.contacts.size(); ++c) {
    const auto cs = static_cast<std::size_t>(c);
    out.frame[cs] = in.contacts[c].frame;
    out.lambda_offset[cs] = layout.lambda_offset[cs];
    out.lambda_count[cs] = in.contacts[c].points_m.size() * kEdgesPerPoint;
    out.force_task[cs] = has_force_task(in, c);
  }
  out.planes.clear();
  for (int i = 0; i < data.selected_planes.size(); ++i)
    (void)out.planes.push_back(in.region->halfspaces[data.selected_planes[i]]);
}

// Index of the contact with `frame` in the new QP (-1: gone).
int contact_of_frame(const ControllerInput& in, int frame) {
  for (int c = 0; c < in.contacts.size(); ++c)
    if (in.contacts[c].frame == frame) return c;
  return -1;
}

// The previous working set (laid out as `old`) in the new QP's rows and columns: a normal-force
// row or an edge-weight bound follows its contact (dropped with it; a bound also when the
// contact's point count changed), a torque row shifts with the contact count, a balance row follows
// its plane (the same half-space, exactly; dropped when the region changed or the plane left the
// selection). Acceleration bounds keep their index. When nothing moved this is the identity: a tick
// without layout change warm-starts exactly as before.
void carry_working_set(const ControllerInput& in, const QpLayout& layout,
                       const ControllerData& data, int nv, const QpWarmLayout& old,
                       QpWorkspace& w) {
  int kept = 0;
  for (int i = 0; i < w.active_count; ++i) {
    QpActiveConstraint c = w.active[i];
    int index = -1;
    switch (c.kind) {
      case QpConstraintKind::kEquality:
        index = c.index;  // always re-added from the new QP's equalities: never warm-started
        break;
      case QpConstraintKind::kLower:
      case QpConstraintKind::kUpper: {
        const int r = c.index;
        if (r < old.contacts) {
          index = contact_of_frame(in, old.frame[static_cast<std::size_t>(r)]);
        } else if (r < old.contacts + old.torque_rows) {
          if (old.torque_rows == layout.torque_rows) index = r - old.contacts + in.contacts.size();
        } else {
          const int p = r - old.contacts - old.torque_rows;
          if (p >= old.planes.size()) break;
          const balance::Halfspace3& hs = old.planes[p];
          for (int k = 0; k < data.selected_planes.size(); ++k) {
            const balance::Halfspace3& nh = in.region->halfspaces[data.selected_planes[k]];
            if (nh.offset == hs.offset && nh.normal == hs.normal) {
              index = in.contacts.size() + layout.torque_rows + k;
              break;
            }
          }
        }
        break;
      }
      case QpConstraintKind::kBoundLower:
      case QpConstraintKind::kBoundUpper: {
        const int j = c.index;
        if (j < nv) {
          index = old.nv == nv ? j : -1;
          break;
        }
        for (int p = 0; p < old.contacts; ++p) {
          const auto ps = static_cast<std::size_t>(p);
          if (j < old.lambda_offset[ps] || j >= old.lambda_offset[ps] + old.lambda_count[ps])
            continue;
          const int nc = contact_of_frame(in, old.frame[ps]);
          if (nc < 0) break;
          const auto ns = static_cast<std::size_t>(nc);
          if (in.contacts[nc].points_m.size() * kEdgesPerPoint != old.lambda_count[ps]) break;
          index = j - old.lambda_offset[ps] + layout.lambda_offset[ns];
          break;
        }
        break;
      }
    }
    if (index < 0) continue;
    c.index = index;
    w.active[kept++] = c;
  }
  // A contact that was not in the previous QP starts with its edge weights at zero (its bound):
  // it ramps in from no force, and a weight that should not be there costs one drop. So does a
  // contact whose force task just ended: the task held the distribution of its force over the
  // edges, and without it the other tasks put the force on few edges (the push of push-box:
  // 4 of 16), so that zero bounds are nearer the optimum than the task's distribution (there:
  // 6 active-set changes instead of 14).
  const int kept_before = kept;
  for (int c = 0; c < in.contacts.size(); ++c) {
    int previous = -1;
    for (int p = 0; p < old.contacts; ++p)
      if (old.frame[static_cast<std::size_t>(p)] == in.contacts[c].frame) previous = p;
    if (old.nv == 0) continue;
    const bool task_ended = previous >= 0 && old.force_task[static_cast<std::size_t>(previous)] &&
                            !has_force_task(in, c);
    if (previous >= 0 && !task_ended) continue;
    const int off = layout.lambda_offset[static_cast<std::size_t>(c)];
    const int nl = in.contacts[c].points_m.size() * kEdgesPerPoint;
    for (int j = 0; j < nl && kept < kQpMaxEqualities + kQpMaxVariables; ++j) {
      bool present = false;  // an edge weight carried at its bound already
      for (int i = 0; i < kept_before && !present; ++i)
        present = w.active[i].kind == QpConstraintKind::kBoundLower && w.active[i].index == off + j;
      if (!present) w.active[kept++] = {QpConstraintKind::kBoundLower, off + j};
    }
  }
  w.active_count = kept;
}

}  // namespace

ControllerStatus build_qp(const Model& model, const ControllerSettings& settings,
                          ControllerData& data, const ControllerInput& in, ControllerOutput& out) {
  out.hold = false;
  out.qp_iterations = 0;
  out.qp_active_set = 0;
  out.balance_rows = 0;
  out.balance_margin_m = balance::kInfinity;
  out.qp_status = QpStatus::kOptimal;
  out.dynamics_status = DynamicsStatus::kOk;
  out.com_admittance_velocity_mps.setZero();
  out.admittance_velocity_mps.fill(0.0);
  out.status = ControllerStatus::kOk;
  data.built_contacts = -1;

  const ControllerStatus input_status = check_input(model, in);
  if (input_status != ControllerStatus::kOk) return fail(input_status, model, data, in, false, out);

  // Dynamics at the current state.
  Data& dyn = data.dynamics;
  out.dynamics_status = forward_kinematics(model, dyn, in.q, in.v);
  if (out.dynamics_status != DynamicsStatus::kOk)
    return fail(ControllerStatus::kDynamicsError, model, data, in, false, out);
  compute_mass_matrix(model, dyn);
  compute_nonlinear_effects(model, dyn);
  compute_com(model, dyn);
  out.com_m = dyn.com_m;
  out.com_velocity_mps = dyn.com_velocity_mps;

  QpLayout layout;
  size_qp(model, settings, in, data, layout);
  select_balance_planes(settings, in, dyn.com_m, data, layout, out);
  const int mi = in.contacts.size() + layout.torque_rows + data.selected_planes.size();
  out.qp_variables = layout.n;
  out.qp_equalities = layout.me;
  out.qp_inequalities = mi;
  QpProblem& qp = data.qp;
  if (layout.n > kQpMaxVariables || layout.me > kQpMaxEqualities || mi > kQpMaxInequalities)
    return fail(ControllerStatus::kCapacityExceeded, model, data, in, true, out);
  // H is block diagonal: the acceleration block, and per contact its edge weights' block (dense
  // under a force-distribution task, diagonal otherwise: one block per weight).
  int h_block_end[kQpMaxVariables];
  int h_blocks = 0;
  h_block_end[h_blocks++] = model.nv();
  for (int c = 0; c < in.contacts.size(); ++c) {
    const bool dense = has_force_task(in, c);
    const int off = layout.lambda_offset[static_cast<std::size_t>(c)];
    const int nl = in.contacts[c].points_m.size() * kEdgesPerPoint;
    if (nl == 0) continue;
    if (dense)
      h_block_end[h_blocks++] = off + nl;
    else
      for (int j = 1; j <= nl; ++j) h_block_end[h_blocks++] = off + j;
  }
  // Zeroes H's blocks (the rest of H when it is not zero from the previous tick), g, b_eq; not
  // A_eq, C.
  if (!qp.resize_block_diagonal(layout.n, layout.me, mi, h_block_end, h_blocks, false))
    return fail(ControllerStatus::kCapacityExceeded, model, data, in, true, out);
  // A_eq and C: only the entries the rows below do not write are zeroed (the dynamics rows of
  // A_eq and the torque rows of C are written whole): the lambda columns of the contact-motion
  // rows, the normal-force rows, the lambda columns of the balance rows.
  const int nv = model.nv();
  if (layout.me > 6) qp.A_eq.block(6, nv, layout.me - 6, layout.n - nv).setZero();
  qp.C.topRows(in.contacts.size()).setZero();
  qp.C.bottomRows(data.selected_planes.size()).rightCols(layout.n - nv).setZero();

  // Constraints.
  add_dynamics_rows(model, settings, dyn, in, qp, layout);
  add_contact_rows(model, dyn, in, data, qp, layout);
  add_joint_dampers(model, settings, in, qp);
  add_balance_rows(model, settings, in, dyn, data, layout, qp, out);
  // Tasks.
  add_motion_tasks(model, settings, dyn, in, data, qp, layout.n);
  add_force_admittance_tasks(model, settings, dyn, in, data, layout, qp, out);
  if (in.com_admittance.enabled)
    add_com_admittance_task(model, settings, dyn, in, data, qp, out);
  else
    data.com_admittance_contact_frame = -1;
  mirror_acceleration_block(qp, nv);

  data.built_contacts = in.contacts.size();
  data.built_lambda_offset = layout.lambda_offset;
  // The previous working set, moved into this QP's layout (warm start).
  carry_working_set(in, layout, data, model.nv(), data.warm_layout, data.qp_workspace);
  record_layout(in, layout, data, model.nv(), data.warm_layout);
  return ControllerStatus::kOk;
}

}  // namespace wbc
