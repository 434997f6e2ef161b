// The sensors of a PhysicsWorld (joint torques, force-torque sensors from the Newton-Euler
// equations of the part beyond each, IMU, noise and quantization) and its ground truth. Called
// from the stepping (physics_world.cpp) and by the user; never allocates.
#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics_world_ode.hpp"
#include "sim/physics_world.hpp"

namespace sim {

using namespace detail;

void PhysicsWorld::compute_joint_torques() {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const double bound = ode_->servo_bound[j];
    switch (bound > 0.0 ? ode_->motor_mode[j] : MotorMode::kBounded) {
      case MotorMode::kAtUpper:
        joint_torque_[j] = bound;
        break;
      case MotorMode::kAtLower:
        joint_torque_[j] = -bound;
        break;
      default:
        joint_torque_[j] = motor_row_torque(static_cast<int>(j));
        break;
    }
  }
}

void PhysicsWorld::compute_ft() {
  // Newton-Euler of the part beyond each sensor: the wrench across the sensor plane is what the
  // far part receives (gravity, contacts on its geoms, reactions of the joints hanging from it,
  // external forces on its frames) minus its rate of change of momentum. The forces act with
  // this substep's (initial) geometry, the Jacobians' one.
  const double h = config_.time_step_s;
  const Vector3 g(0.0, 0.0, -config_.gravity_m_s2);
  for (std::size_t i = 0; i < fts_.size(); ++i) {
    FtInfo& ft = fts_[i];
    const BodyState& st = ode_->saved[ft.body];
    const Matrix3 r0 = Quaternion(st.q[0], st.q[1], st.q[2], st.q[3]).toRotationMatrix();
    const Vector3 x0(st.p[0], st.p[1], st.p[2]);
    const Vector3 s0 = x0 + r0 * (ft.in_ref.translation() - bodies_[ft.body].com_in_ref);
    const Vector3 c0 = x0 + r0 * ft.far_com_in_body;
    // Momentum of the far part now, and its change over the substep.
    dBodyID body = B(bodies_[ft.body].ode_body);
    const Matrix3 r1 = to_mat(dBodyGetRotation(body));
    const Vector3 w1 = to_vec(dBodyGetAngularVel(body));
    const Vector3 v1 = to_vec(dBodyGetLinearVel(body)) + w1.cross(r1 * ft.far_com_in_body);
    const Vector3 l1 = r1 * ft.far_inertia * r1.transpose() * w1;
    const Vector3 f_inertia = ft.far_mass * (v1 - ft.far_velocity) / h;
    const Vector3 t_inertia = (l1 - ft.far_angular_momentum) / h;
    ft.far_velocity = v1;
    ft.far_angular_momentum = l1;
    Vector3 f = ft.far_mass * g - f_inertia;
    Vector3 tau = (c0 - s0).cross(f) - t_inertia;
    const int part = static_cast<int>(i);
    for (int k = 0; k < num_contacts_; ++k) {
      if (contact_ft_part_[k] != part) continue;
      const dJointFeedback& fb = ode_->contact_feedback[k];
      const bool first = contact_first_is_body1_[k];
      const Vector3 fc = to_vec(first ? fb.f1 : fb.f2);  // on the robot, torque about its CoM
      f += fc;
      tau += to_vec(first ? fb.t1 : fb.t2) + (x0 - s0).cross(fc);
    }
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      if (joints_[j].parent_ft_part != part) continue;
      const dJointFeedback& fb = ode_->joint_feedback[j];  // body2 = the parent, this body
      f += to_vec(fb.f2);
      tau += to_vec(fb.t2) + (x0 - s0).cross(to_vec(fb.f2));
      const MotorMode m = ode_->motor_mode[j];
      if (ode_->servo_bound[j] > 0.0 && (m == MotorMode::kAtUpper || m == MotorMode::kAtLower))
        tau -= joint_torque_[j] * ode_->axis_pre[j];  // a saturated drive's explicit torque
    }
    for (const ExternalForce& e : external_) {
      if (!e.active || links_[e.frame].ft_part != part) continue;
      f += e.force;
      tau += (e.applied_point - s0).cross(e.force);
    }
    // That wrench (the far side's on the robot side), in sensor axes now, into the window.
    const Matrix3 rs = r1 * ft.in_ref.linear();
    FtReading& w = ft_window_[i][static_cast<std::size_t>(ft_window_next_)];
    w.force_N = rs.transpose() * f;
    w.torque_Nm = rs.transpose() * tau;
  }
  // The reading: the mean over the window.
  const int window = config_.sensors.ft_average_substeps;
  ft_window_next_ = (ft_window_next_ + 1) % window;
  ft_window_count_ = std::min(ft_window_count_ + 1, window);
  for (std::size_t i = 0; i < fts_.size(); ++i) {
    Vector3 f = Vector3::Zero(), tau = Vector3::Zero();
    for (int k = 0; k < ft_window_count_; ++k) {
      f += ft_window_[i][static_cast<std::size_t>(k)].force_N;
      tau += ft_window_[i][static_cast<std::size_t>(k)].torque_Nm;
    }
    const double n = static_cast<double>(ft_window_count_);
    ft_true_[i].force_N = f / n;
    ft_true_[i].torque_Nm = tau / n;
  }
}

Vector3 PhysicsWorld::imu_point_velocity() const {
  const Vector3 p = frame_pose(imu_frame_).translation();
  dVector3 v;
  dBodyGetPointVel(B(bodies_[links_[imu_frame_].body].ode_body), p.x(), p.y(), p.z(), v);
  return to_vec(v);
}

void PhysicsWorld::read_sensors(SensorReadings& out) {
  const SensorConfig& sc = config_.sensors;
  auto noise = [&](double std_dev) { return std_dev > 0.0 ? std_dev * normal_(rng_) : 0.0; };
  out.time_s = time_s_;
  out.num_joints = num_joints();
  const double res = sc.encoder_counts_per_rev > 0
                         ? 2.0 * M_PI / static_cast<double>(sc.encoder_counts_per_rev)
                         : 0.0;
  for (int j = 0; j < num_joints(); ++j) {
    double q = joint_position(j) + noise(sc.encoder_noise_rad);
    if (const int offset = sc.encoder_offset_counts[static_cast<std::size_t>(j)]; offset != 0)
      q += offset * res;
    out.position_rad[j] = res > 0.0 ? std::nearbyint(q / res) * res : q;
    out.velocity_rad_s[j] = joint_velocity(j) + noise(sc.velocity_noise_rad_s);
    out.torque_Nm[j] = joint_torque_[j] + noise(sc.torque_noise_Nm);
  }
  out.num_ft = num_ft_sensors();
  for (int i = 0; i < out.num_ft; ++i) {
    out.ft[i] = ft_true_[i];
    for (int k = 0; k < 3; ++k) {
      out.ft[i].force_N[k] += noise(sc.ft_force_noise_N);
      if (const double bias =
              sc.ft_force_bias_N[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
          bias != 0.0)
        out.ft[i].force_N[k] += bias;
      out.ft[i].torque_Nm[k] += noise(sc.ft_torque_noise_Nm);
    }
  }
  if (has_robot() && imu_frame_ >= 0) {
    const Isometry3 t = frame_pose(imu_frame_);
    const Matrix3 rt = t.linear().transpose();
    const Vector3 w = to_vec(dBodyGetAngularVel(B(bodies_[links_[imu_frame_].body].ode_body)));
    const Vector3 g(0.0, 0.0, -config_.gravity_m_s2);
    out.imu.orientation = Quaternion(t.linear());
    out.imu.angular_velocity_rad_s = rt * w;
    out.imu.linear_acceleration_m_s2 = rt * (imu_acceleration_ - g);
    for (int k = 0; k < 3; ++k) {
      out.imu.angular_velocity_rad_s[k] += noise(sc.gyro_noise_rad_s);
      out.imu.linear_acceleration_m_s2[k] += noise(sc.accel_noise_m_s2);
    }
  }
}

int64_t PhysicsWorld::solver_redo_count() const { return ode_->redo_count; }
int PhysicsWorld::constraint_rows() const { return ode_->rows; }
int PhysicsWorld::bounded_constraint_rows() const { return ode_->bounded_rows; }

Isometry3 PhysicsWorld::base_pose() const { return body_ref_pose(0); }

Vector3 PhysicsWorld::base_linear_velocity() const {
  const Vector3 p = base_pose().translation();
  dVector3 v;
  dBodyGetPointVel(B(bodies_[0].ode_body), p.x(), p.y(), p.z(), v);
  return to_vec(v);
}

Vector3 PhysicsWorld::base_angular_velocity() const {
  return to_vec(dBodyGetAngularVel(B(bodies_[0].ode_body)));
}

Isometry3 PhysicsWorld::frame_pose(int frame) const {
  const LinkInfo& l = links_[frame];
  dBodyID id = B(bodies_[l.body].ode_body);
  return make_pose(to_mat(dBodyGetRotation(id)), to_vec(dBodyGetPosition(id))) * l.in_body;
}

Vector3 PhysicsWorld::robot_com() const {
  Vector3 c = Vector3::Zero();
  for (const BodyInfo& b : bodies_) c += b.mass * to_vec(dBodyGetPosition(B(b.ode_body)));
  return robot_mass_ > 0.0 ? Vector3(c / robot_mass_) : c;
}

double PhysicsWorld::joint_position(int i) const {
  return dJointGetHingeAngle(J(joints_[i].ode_joint));
}

double PhysicsWorld::joint_velocity(int i) const {
  return dJointGetHingeAngleRate(J(joints_[i].ode_joint));
}

Isometry3 PhysicsWorld::box_pose() const {
  if (box_body_ == nullptr) return Isometry3::Identity();
  return make_pose(to_mat(dBodyGetRotation(B(box_body_))), to_vec(dBodyGetPosition(B(box_body_))));
}

Vector3 PhysicsWorld::box_linear_velocity() const {
  return box_body_ == nullptr ? Vector3::Zero() : to_vec(dBodyGetLinearVel(B(box_body_)));
}

void PhysicsWorld::state_vector(std::vector<double>& out) const {
  out.clear();
  auto push = [&](dBodyID b) {
    for (const dReal* v : {dBodyGetPosition(b), dBodyGetLinearVel(b), dBodyGetAngularVel(b)})
      out.insert(out.end(), v, v + 3);
    const dReal* q = dBodyGetQuaternion(b);
    out.insert(out.end(), q, q + 4);
  };
  for (const BodyInfo& b : bodies_) push(B(b.ode_body));
  if (box_body_ != nullptr) push(B(box_body_));
}

}  // namespace sim
