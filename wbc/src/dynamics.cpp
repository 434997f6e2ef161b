// Rigid-body algorithms (Featherstone / Pinocchio style). Recursions over the bodies, which
// are stored parents first. Velocities and accelerations of the forward pass are kept in body
// frames; CRBA, CoM and the centroidal matrix work in world axes about the world origin, where
// composite inertias add without transforms.
#include "wbc/dynamics.hpp"

#include <cmath>
#include <cstring>

namespace wbc {
namespace {

constexpr double kQuaternionTolerance = 1e-3;

Matrix3 skew(const Vector3& x) {
  Matrix3 s;
  s << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return s;
}

// Motion cross product v x m.
Vector6 cross_motion(const Vector6& v, const Vector6& m) {
  Vector6 r;
  r.head<3>() = v.tail<3>().cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
  r.tail<3>() = v.tail<3>().cross(m.tail<3>());
  return r;
}

// Force cross product v x* f.
Vector6 cross_force(const Vector6& v, const Vector6& f) {
  Vector6 r;
  r.head<3>() = v.tail<3>().cross(f.head<3>());
  r.tail<3>() = v.tail<3>().cross(f.tail<3>()) + v.head<3>().cross(f.head<3>());
  return r;
}

// Spatial inertia (about the body origin, body axes) times a motion.
Vector6 inertia_times(const Inertia& inertia, const Vector6& v) {
  const Vector3 com_velocity = v.head<3>() + v.tail<3>().cross(inertia.com_m);
  Vector6 f;
  f.head<3>() = inertia.mass_kg * com_velocity;
  f.tail<3>() = inertia.rotational_inertia_kgm2 * v.tail<3>() + inertia.com_m.cross(f.head<3>());
  return f;
}

// Motion given in the parent frame, expressed in the child frame (X = child in parent).
Vector6 motion_to_child(const Isometry3& x, const Vector6& m) {
  Vector6 r;
  r.head<3>() = x.linear().transpose() * (m.head<3>() - x.translation().cross(m.tail<3>()));
  r.tail<3>() = x.linear().transpose() * m.tail<3>();
  return r;
}

// Force given in the child frame, expressed in the parent frame (X = child in parent).
Vector6 force_to_parent(const Isometry3& x, const Vector6& f) {
  Vector6 r;
  r.head<3>() = x.linear() * f.head<3>();
  r.tail<3>() = x.linear() * f.tail<3>() + x.translation().cross(r.head<3>());
  return r;
}

// World-axes spatial inertia about the world origin (m, h = m c, I_o) times a motion at the
// world origin.
Vector6 world_inertia_times(double m, const Vector3& h, const Matrix3& i_o, const Vector6& v) {
  Vector6 f;
  f.head<3>() = m * v.head<3>() - h.cross(v.tail<3>());
  f.tail<3>() = h.cross(v.head<3>()) + i_o * v.tail<3>();
  return f;
}

// Joint motion subspace of body i in world axes at the world origin.
Vector6 world_motion_subspace(const Model& model, const Data& data, int i) {
  const Body& body = model.bodies[i];
  const Isometry3& placement = data.body_placement[i];
  const Vector3 axis = placement.linear() * body.axis;
  Vector6 s;
  if (body.type == JointType::kRevolute) {
    s.head<3>() = placement.translation().cross(axis);
    s.tail<3>() = axis;
  } else {
    s.head<3>() = axis;
    s.tail<3>().setZero();
  }
  return s;
}

// Base motion column k (body-frame unit twist) in world axes at the world origin.
Vector6 world_base_column(const Data& data, int k) {
  const Matrix3& rotation = data.body_placement[0].linear();
  const Vector3& position = data.body_placement[0].translation();
  Vector6 s;
  if (k < 3) {
    s.head<3>() = rotation.col(k);
    s.tail<3>().setZero();
  } else {
    s.tail<3>() = rotation.col(k - 3);
    s.head<3>() = position.cross(s.tail<3>());
  }
  return s;
}

// Subtree mass properties in world axes about the world origin.
void compute_subtree_inertias(const Model& model, Data& data) {
  const int nb = model.bodies.size();
  for (int i = 0; i < nb; ++i) {
    const Inertia& inertia = model.bodies[i].inertia;
    const Isometry3& placement = data.body_placement[i];
    const Vector3 c = placement * inertia.com_m;
    const double m = inertia.mass_kg;
    data.subtree_mass_kg[i] = m;
    data.subtree_first_moment[i] = m * c;
    Matrix3 rotational =
        placement.linear() * inertia.rotational_inertia_kgm2 * placement.linear().transpose();
    rotational.noalias() -= m * c * c.transpose();
    rotational.diagonal().array() += m * c.squaredNorm();
    data.subtree_rotational[i] = rotational;
  }
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.bodies[i].parent;
    data.subtree_mass_kg[p] += data.subtree_mass_kg[i];
    data.subtree_first_moment[p] += data.subtree_first_moment[i];
    data.subtree_rotational[p] += data.subtree_rotational[i];
  }
}

// Composite momentum columns (world axes, about the world origin) into data.scratch_6v.
void compute_momentum_columns(const Model& model, Data& data) {
  const int nb = model.bodies.size();
  for (int k = 0; k < 6; ++k) {
    data.scratch_6v.col(k) =
        world_inertia_times(data.subtree_mass_kg[0], data.subtree_first_moment[0],
                            data.subtree_rotational[0], world_base_column(data, k));
  }
  for (int i = 1; i < nb; ++i) {
    data.joint_motion_world[i] = world_motion_subspace(model, data, i);
    data.scratch_6v.col(6 + model.bodies[i].joint) =
        world_inertia_times(data.subtree_mass_kg[i], data.subtree_first_moment[i],
                            data.subtree_rotational[i], data.joint_motion_world[i]);
  }
}

// Backward pass of the RNEA: body forces (body frames) to generalized forces.
void rnea_backward(const Model& model, Data& data, VectorV& tau) {
  const int nb = model.bodies.size();
  for (int i = nb - 1; i > 0; --i) {
    const Body& body = model.bodies[i];
    tau[6 + body.joint] = data.joint_motion_subspace[i].dot(data.body_force[i]);
    data.body_force[body.parent] += force_to_parent(data.parent_to_body[i], data.body_force[i]);
  }
  tau.head<6>() = data.body_force[0];
}

// Gravity as a fictitious base acceleration, base frame.
Vector6 base_gravity_acceleration(const Model& model, const Data& data) {
  Vector6 a;
  a.head<3>() = -(data.body_placement[0].linear().transpose() * model.gravity_mps2);
  a.tail<3>().setZero();
  return a;
}

}  // namespace

const char* to_string(DynamicsStatus status) {
  switch (status) {
    case DynamicsStatus::kOk:
      return "ok";
    case DynamicsStatus::kNanInput:
      return "non-finite input";
    case DynamicsStatus::kBadSize:
      return "input size does not match the model";
    case DynamicsStatus::kBadQuaternion:
      return "base orientation quaternion is not unit";
    case DynamicsStatus::kBadIndex:
      return "index out of range";
  }
  return "unknown";
}

namespace {
// a and b of the same size with the same bits (a signed zero or a NaN payload differs).
template <typename A, typename B>
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
}  // namespace

void init_data(const Model& model, Data& data) {
  const int nv = model.nv();
  data.nv = nv;
  data.fk_valid = false;
  data.mass_matrix.resize(nv, nv);
  data.mass_matrix.setZero();
  data.nonlinear_effects.resize(nv);
  data.nonlinear_effects.setZero();
  data.gravity_torques.resize(nv);
  data.gravity_torques.setZero();
  data.com_jacobian.resize(3, nv);
  data.com_jacobian.setZero();
  data.centroidal_matrix.resize(6, nv);
  data.centroidal_matrix.setZero();
  data.scratch_6v.resize(6, nv);
  data.scratch_6v.setZero();
  for (int i = 0; i < kMaxBodies; ++i) {
    data.body_placement[i].setIdentity();
    data.parent_to_body[i].setIdentity();
    data.body_velocity[i].setZero();
    data.body_drift[i].setZero();
    data.joint_motion_subspace[i].setZero();
    data.joint_velocity[i].setZero();
    data.body_force[i].setZero();
    data.body_acceleration[i].setZero();
  }
}

bool holds_kinematics(const Model& model, const Data& data, const Configuration& q,
                      const VectorV& v) {
  return data.fk_valid && data.fk_model == &model &&
         same_bits(q.base_position_m, data.fk_q.base_position_m) &&
         same_bits(q.base_orientation.coeffs(), data.fk_q.base_orientation.coeffs()) &&
         same_bits(q.joint_positions, data.fk_q.joint_positions) && same_bits(v, data.fk_v);
}

DynamicsStatus forward_kinematics(const Model& model, Data& data, const Configuration& q,
                                  const VectorV& v) {
  const int nv = model.nv();
  if (q.joint_positions.size() != model.n_joints || v.size() != nv || data.nv != nv) {
    return DynamicsStatus::kBadSize;
  }
  if (!q.base_position_m.allFinite() || !q.base_orientation.coeffs().allFinite() ||
      !q.joint_positions.allFinite() || !v.allFinite()) {
    return DynamicsStatus::kNanInput;
  }
  const double norm = q.base_orientation.coeffs().norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionTolerance)) return DynamicsStatus::kBadQuaternion;
  if (holds_kinematics(model, data, q, v)) return DynamicsStatus::kOk;
  data.fk_valid = false;

  const Quaternion orientation(q.base_orientation.coeffs() / norm);
  Isometry3& base = data.body_placement[0];
  base.linear() = orientation.toRotationMatrix();
  base.translation() = q.base_position_m;
  data.body_velocity[0] = v.head<6>();
  data.body_drift[0].setZero();
  data.joint_motion_subspace[0].setZero();
  data.joint_velocity[0] = v.head<6>();

  const int nb = model.bodies.size();
  for (int i = 1; i < nb; ++i) {
    const Body& body = model.bodies[i];
    const double qi = q.joint_positions[body.joint];
    const double qdi = v[6 + body.joint];
    Isometry3& local = data.parent_to_body[i];
    Vector6& s = data.joint_motion_subspace[i];
    if (body.type == JointType::kRevolute) {
      local.linear().noalias() =
          body.parent_to_joint.linear() * Eigen::AngleAxisd(qi, body.axis).toRotationMatrix();
      local.translation() = body.parent_to_joint.translation();
      s.head<3>().setZero();
      s.tail<3>() = body.axis;
    } else {
      local.linear() = body.parent_to_joint.linear();
      local.translation() =
          body.parent_to_joint.translation() + body.parent_to_joint.linear() * (qi * body.axis);
      s.head<3>() = body.axis;
      s.tail<3>().setZero();
    }
    const Isometry3& parent = data.body_placement[body.parent];
    Isometry3& placement = data.body_placement[i];
    placement.linear().noalias() = parent.linear() * local.linear();
    placement.translation() = parent.translation() + parent.linear() * local.translation();

    const Vector6 vj = s * qdi;
    data.joint_velocity[i] = vj;
    data.body_velocity[i] = motion_to_child(local, data.body_velocity[body.parent]) + vj;
    data.body_drift[i] = motion_to_child(local, data.body_drift[body.parent]) +
                         cross_motion(data.body_velocity[i], vj);
  }
  data.fk_model = &model;
  data.fk_q = q;
  data.fk_v = v;
  data.fk_valid = true;
  return DynamicsStatus::kOk;
}

Isometry3 frame_placement(const Model& model, const Data& data, int frame) {
  if (frame < 0 || frame >= model.frames.size()) return Isometry3::Identity();
  const Frame& f = model.frames[frame];
  return data.body_placement[f.body] * f.body_to_frame;
}

Vector6 frame_velocity(const Model& model, const Data& data, int frame) {
  if (frame < 0 || frame >= model.frames.size()) return Vector6::Zero();
  const Frame& f = model.frames[frame];
  const Vector6& vb = data.body_velocity[f.body];
  const Matrix3& rotation = data.body_placement[f.body].linear();
  const Vector3 r = f.body_to_frame.translation();
  Vector6 out;
  out.head<3>() = rotation * (vb.head<3>() + vb.tail<3>().cross(r));
  out.tail<3>() = rotation * vb.tail<3>();
  return out;
}

void frame_jacobian(const Model& model, const Data& data, int frame, Matrix6V& jacobian) {
  const int nv = model.nv();
  jacobian.resize(6, nv);
  jacobian.setZero();
  if (frame < 0 || frame >= model.frames.size()) return;
  const Frame& f = model.frames[frame];
  const Vector3 origin = data.body_placement[f.body] * f.body_to_frame.translation();
  for (int i = f.body; i > 0; i = model.bodies[i].parent) {
    const Body& body = model.bodies[i];
    const Isometry3& placement = data.body_placement[i];
    const Vector3 axis = placement.linear() * body.axis;
    auto col = jacobian.col(6 + body.joint);
    if (body.type == JointType::kRevolute) {
      col.head<3>() = axis.cross(origin - placement.translation());
      col.tail<3>() = axis;
    } else {
      col.head<3>() = axis;
    }
  }
  const Isometry3& base = data.body_placement[0];
  jacobian.block<3, 3>(0, 0) = base.linear();
  jacobian.block<3, 3>(0, 3).noalias() = -skew(origin - base.translation()) * base.linear();
  jacobian.block<3, 3>(3, 3) = base.linear();
}

Vector6 frame_drift(const Model& model, const Data& data, int frame) {
  if (frame < 0 || frame >= model.frames.size()) return Vector6::Zero();
  const Frame& f = model.frames[frame];
  const Vector6& vb = data.body_velocity[f.body];
  const Vector6& ab = data.body_drift[f.body];
  const Matrix3& rotation = data.body_placement[f.body].linear();
  const Vector3 r = f.body_to_frame.translation();
  // Spatial quantities moved to the frame origin (body axes), then the classical correction.
  const Vector3 w = vb.tail<3>();
  const Vector3 v_point = vb.head<3>() + w.cross(r);
  const Vector3 a_point = ab.head<3>() + ab.tail<3>().cross(r) + w.cross(v_point);
  Vector6 out;
  out.head<3>() = rotation * a_point;
  out.tail<3>() = rotation * ab.tail<3>();
  return out;
}

void compute_mass_matrix(const Model& model, Data& data) {
  compute_subtree_inertias(model, data);
  compute_momentum_columns(model, data);
  MatrixVV& m = data.mass_matrix;
  m.setZero();
  const int nb = model.bodies.size();
  // Base block and base-joint coupling: base columns are world twists of the base frame, so
  // S_b^T F is the force F expressed as a base-frame wrench.
  const Isometry3& base = data.body_placement[0];
  const Matrix3 rt = base.linear().transpose();
  for (int k = 0; k < 6 + model.n_joints; ++k) {
    const auto f = data.scratch_6v.col(k);
    const Vector3 force = f.head<3>();
    const Vector3 torque = f.tail<3>() - base.translation().cross(force);
    m.block<3, 1>(0, k) = rt * force;
    m.block<3, 1>(3, k) = rt * torque;
  }
  for (int k = 0; k < 6; ++k) {
    for (int r = k + 1; r < 6; ++r) m(r, k) = m(k, r);
  }
  for (int i = 1; i < nb; ++i) {
    const int ci = 6 + model.bodies[i].joint;
    const auto f = data.scratch_6v.col(ci);
    for (int j = i; j > 0; j = model.bodies[j].parent) {
      const int cj = 6 + model.bodies[j].joint;
      m(cj, ci) = data.joint_motion_world[j].dot(f);
    }
  }
  // Mirror the (ancestor row, descendant column) entries and the base rows; entries of
  // bodies on different branches stay zero.
  for (int i = 1; i < nb; ++i) {
    const int ci = 6 + model.bodies[i].joint;
    for (int r = 0; r < 6; ++r) m(ci, r) = m(r, ci);
    for (int j = model.bodies[i].parent; j > 0; j = model.bodies[j].parent) {
      const int cj = 6 + model.bodies[j].joint;
      m(ci, cj) = m(cj, ci);
    }
  }
}

void compute_nonlinear_effects(const Model& model, Data& data) {
  const int nb = model.bodies.size();
  // Gravity torques: v = 0, qdd = 0; the uniform field keeps its linear form in every frame.
  for (int i = 0; i < nb; ++i) {
    Vector6 ag;
    ag.head<3>() = -(data.body_placement[i].linear().transpose() * model.gravity_mps2);
    ag.tail<3>().setZero();
    data.body_force[i] = inertia_times(model.bodies[i].inertia, ag);
  }
  rnea_backward(model, data, data.gravity_torques);
  for (int i = 0; i < nb; ++i) {
    const Inertia& inertia = model.bodies[i].inertia;
    Vector6 a = data.body_drift[i];
    a.head<3>() -= data.body_placement[i].linear().transpose() * model.gravity_mps2;
    const Vector6& vi = data.body_velocity[i];
    data.body_force[i] = inertia_times(inertia, a) + cross_force(vi, inertia_times(inertia, vi));
  }
  rnea_backward(model, data, data.nonlinear_effects);
}

DynamicsStatus inverse_dynamics(const Model& model, Data& data, const VectorV& a, VectorV& tau) {
  const int nv = model.nv();
  if (a.size() != nv || data.nv != nv) return DynamicsStatus::kBadSize;
  if (!a.allFinite()) return DynamicsStatus::kNanInput;
  tau.resize(nv);
  const int nb = model.bodies.size();
  data.body_acceleration[0] = a.head<6>() + base_gravity_acceleration(model, data);
  for (int i = 1; i < nb; ++i) {
    const Body& body = model.bodies[i];
    data.body_acceleration[i] =
        motion_to_child(data.parent_to_body[i], data.body_acceleration[body.parent]) +
        data.joint_motion_subspace[i] * a[6 + body.joint] +
        cross_motion(data.body_velocity[i], data.joint_velocity[i]);
  }
  for (int i = 0; i < nb; ++i) {
    const Inertia& inertia = model.bodies[i].inertia;
    const Vector6& vi = data.body_velocity[i];
    data.body_force[i] = inertia_times(inertia, data.body_acceleration[i]) +
                         cross_force(vi, inertia_times(inertia, vi));
  }
  rnea_backward(model, data, tau);
  return DynamicsStatus::kOk;
}

void compute_com(const Model& model, Data& data) {
  const int nb = model.bodies.size();
  // Subtree mass and first moment only (the rotational part is not needed here).
  Vector3 velocity_sum = Vector3::Zero();
  Vector3 drift_sum = Vector3::Zero();
  for (int i = 0; i < nb; ++i) {
    const Inertia& inertia = model.bodies[i].inertia;
    const Isometry3& placement = data.body_placement[i];
    data.subtree_mass_kg[i] = inertia.mass_kg;
    data.subtree_first_moment[i] = inertia.mass_kg * (placement * inertia.com_m);
    // Classical acceleration of the body CoM at qdd = 0.
    const Vector6& vb = data.body_velocity[i];
    const Vector6& ab = data.body_drift[i];
    const Vector3 w = vb.tail<3>();
    const Vector3 v_point = vb.head<3>() + w.cross(inertia.com_m);
    const Vector3 a_point = ab.head<3>() + ab.tail<3>().cross(inertia.com_m) + w.cross(v_point);
    velocity_sum += inertia.mass_kg * (placement.linear() * v_point);
    drift_sum += inertia.mass_kg * (placement.linear() * a_point);
  }
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.bodies[i].parent;
    data.subtree_mass_kg[p] += data.subtree_mass_kg[i];
    data.subtree_first_moment[p] += data.subtree_first_moment[i];
  }
  const double mass = data.subtree_mass_kg[0];
  data.mass_kg = mass;
  const double inv_mass = mass > 0.0 ? 1.0 / mass : 0.0;
  data.com_m = data.subtree_first_moment[0] * inv_mass;
  data.com_velocity_mps = velocity_sum * inv_mass;
  data.com_drift_mps2 = drift_sum * inv_mass;

  Matrix3V& j = data.com_jacobian;
  const Isometry3& base = data.body_placement[0];
  j.block<3, 3>(0, 0) = base.linear();
  j.block<3, 3>(0, 3).noalias() = -skew(data.com_m - base.translation()) * base.linear();
  for (int i = 1; i < nb; ++i) {
    const Body& body = model.bodies[i];
    const Isometry3& placement = data.body_placement[i];
    const Vector3 axis = placement.linear() * body.axis;
    auto col = j.col(6 + body.joint);
    if (body.type == JointType::kRevolute) {
      col = axis.cross(data.subtree_first_moment[i] -
                       data.subtree_mass_kg[i] * placement.translation()) *
            inv_mass;
    } else {
      col = axis * (data.subtree_mass_kg[i] * inv_mass);
    }
  }
}

void compute_centroidal_momentum(const Model& model, Data& data) {
  compute_subtree_inertias(model, data);
  compute_momentum_columns(model, data);
  const Vector3 com = data.com_m;
  const int nv = model.nv();
  for (int k = 0; k < nv; ++k) {
    const auto f = data.scratch_6v.col(k);
    data.centroidal_matrix.block<3, 1>(0, k) = f.head<3>();
    data.centroidal_matrix.block<3, 1>(3, k) = f.tail<3>() - com.cross(f.head<3>());
  }
  // A_G v and A_G_dot v body by body: world momentum and Newton-Euler wrench (no gravity,
  // qdd = 0) of each body, summed about the world origin then moved to the CoM.
  Vector6 momentum = Vector6::Zero();
  Vector6 rate = Vector6::Zero();
  const int nb = model.bodies.size();
  for (int i = 0; i < nb; ++i) {
    const Inertia& inertia = model.bodies[i].inertia;
    const Vector6& vi = data.body_velocity[i];
    const Vector6 hi = inertia_times(inertia, vi);
    const Vector6 fi = inertia_times(inertia, data.body_drift[i]) + cross_force(vi, hi);
    const Isometry3& placement = data.body_placement[i];
    momentum += force_to_parent(placement, hi);
    rate += force_to_parent(placement, fi);
  }
  momentum.tail<3>() -= com.cross(momentum.head<3>());
  rate.tail<3>() -= com.cross(rate.head<3>());
  data.centroidal_momentum = momentum;
  data.centroidal_drift = rate;
}

double kinetic_energy(const Model& model, const Data& data) {
  double energy = 0.0;
  const int nb = model.bodies.size();
  for (int i = 0; i < nb; ++i) {
    const Vector6& vi = data.body_velocity[i];
    energy += 0.5 * vi.dot(inertia_times(model.bodies[i].inertia, vi));
  }
  return energy;
}

double potential_energy(const Model& model, const Data& data) {
  return -data.mass_kg * model.gravity_mps2.dot(data.com_m);
}

void integrate(const Model& model, const Configuration& q, const VectorV& v, double dt_s,
               Configuration& q_out) {
  // Exact integration of a constant body-frame twist on SE(3): p += R V(phi) u, R *= Exp(phi).
  const Vector3 u = v.head<3>() * dt_s;
  const Vector3 phi = v.segment<3>(3) * dt_s;
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a = 0.0;  // (1 - cos t) / t^2
  double b = 0.0;  // (t - sin t) / t^3
  if (theta < 1e-4) {
    a = 0.5 - theta2 / 24.0;
    b = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Vector3 phi_u = phi.cross(u);
  const Vector3 translation = u + a * phi_u + b * phi.cross(phi_u);
  const Quaternion rotation(q.base_orientation.normalized());
  Quaternion delta;
  if (theta < 1e-8) {
    delta = Quaternion(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  } else {
    delta = Quaternion(Eigen::AngleAxisd(theta, phi / theta));
  }
  const Vector3 position = q.base_position_m + rotation * translation;
  q_out.base_orientation = (rotation * delta).normalized();
  q_out.base_position_m = position;
  const int n = model.n_joints;
  if (&q_out != &q) q_out.joint_positions.resize(n);
  q_out.joint_positions.head(n) = q.joint_positions.head(n) + v.segment(6, n) * dt_s;
}

}  // namespace wbc
