// Stepping of the ODE world: reset, commands, servos, contacts, the substep and its checks.
// Construction (create(): the robot description's tree into ODE bodies) is
// physics_world_build.cpp; the sensors and the ground truth are physics_world_sensors.cpp.
#include "sim/physics_world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>

#include "physics_world_ode.hpp"

namespace sim {

using namespace detail;

namespace {

// Servo state prediction (SceneConfig::predict_servo_states). A servo is posed from the state
// it has been in for kSettleSteps substeps; closer than these margins to a change of state it
// stays a bounded row (ODE's pivoting finds the state). The margins only trade redone
// substeps for bounded rows: the result is checked either way.
constexpr int kSettleSteps = 10;
constexpr double kFreeTorqueRatio = 0.9;        // free: |torque| below this x its bound
constexpr double kSaturatedSlack_rad_s = 1e-2;  // saturated: rate this far from its target
constexpr double kRelTol = 1e-9;                // rounding in the checks
constexpr double kRateTol_rad_s = 1e-9;

// ODE error routing: the handlers never return into ODE (ODE exits / aborts after them).
thread_local PhysicsWorld* t_active_world = nullptr;  // world whose ODE call is running
thread_local char t_last_message[256] = {};

}  // namespace

void PhysicsWorld::Impl::handle(const char* kind, int num, const char* msg, va_list ap) {
  PhysicsWorld* w = t_active_world;
  char text[200];
  std::vsnprintf(text, sizeof(text), msg, ap);
  if (w != nullptr && w->jump_ != nullptr) {
    std::snprintf(w->fault_message_, sizeof(w->fault_message_), "ODE %s %d: %s", kind, num, text);
    std::longjmp(*w->jump_, 1);
  }
  // Outside a guarded call there is nothing to unwind to: report and let ODE end the process.
  std::fprintf(stderr, "sim: unguarded ODE %s %d: %s\n", kind, num, text);
}

void PhysicsWorld::Impl::on_error(int num, const char* msg, va_list ap) {
  handle("error", num, msg, ap);
}

void PhysicsWorld::Impl::on_debug(int num, const char* msg, va_list ap) {
  handle("debug", num, msg, ap);
}

void PhysicsWorld::Impl::on_message(int num, const char* msg, va_list ap) {
  // Warnings only: keep the last one, carry on.
  char text[200];
  std::vsnprintf(text, sizeof(text), msg, ap);
  std::snprintf(t_last_message, sizeof(t_last_message), "ODE message %d: %s", num, text);
}

// Only trivially destructible objects live in this frame (longjmp skips destructors).
bool PhysicsWorld::Impl::guarded_step(PhysicsWorld& w, dReal dt) {
  std::jmp_buf buf;
  w.jump_ = &buf;
  t_active_world = &w;
  volatile bool ok = false;  // written between setjmp and a possible longjmp
  if (setjmp(buf) == 0) {
    dWorldID world = static_cast<dWorldID>(w.world_);
    ok = (w.config_.use_quick_step ? dWorldQuickStep(world, dt) : dWorldStep(world, dt)) != 0;
    if (!ok) std::snprintf(w.fault_message_, sizeof(w.fault_message_), "dWorldStep failed");
  }
  w.jump_ = nullptr;
  t_active_world = nullptr;
  return ok;
}

bool PhysicsWorld::Impl::guarded_error(PhysicsWorld& w) {
  std::jmp_buf buf;
  w.jump_ = &buf;
  t_active_world = &w;
  volatile bool ok = false;
  if (setjmp(buf) == 0) {
    dError(d_ERR_UASSERT, "test: raised on purpose (%d)", 42);
    ok = true;  // not reached: dError never returns
  }
  w.jump_ = nullptr;
  t_active_world = nullptr;
  return ok;
}

int PhysicsWorld::joint_index(const char* name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

int PhysicsWorld::frame_index(const char* name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int PhysicsWorld::ft_index(const char* frame_name) const {
  for (std::size_t i = 0; i < fts_.size(); ++i)
    if (fts_[i].name == frame_name) return static_cast<int>(i);
  return -1;
}

double PhysicsWorld::joint_lower_limit(int i) const {
  return joints_[i].limited ? joints_[i].lower : -std::numeric_limits<double>::infinity();
}

double PhysicsWorld::joint_upper_limit(int i) const {
  return joints_[i].limited ? joints_[i].upper : std::numeric_limits<double>::infinity();
}

double PhysicsWorld::ft_child_mass(int i) const {
  return (i >= 0 && i < num_ft_sensors()) ? fts_[i].child_mass : 0.0;
}

Isometry3 PhysicsWorld::body_ref_pose(int body) const {
  const BodyInfo& b = bodies_[body];
  dBodyID id = B(b.ode_body);
  const Matrix3 r = to_mat(dBodyGetRotation(id));
  return make_pose(r, to_vec(dBodyGetPosition(id)) - r * b.com_in_ref);
}

void PhysicsWorld::place_bodies(const Isometry3& base, std::span<const double> q) {
  // Reference poses in creation order (parents first). Bounded stack buffer: no allocation.
  std::array<Isometry3, kMaxBodies> ref;
  for (std::size_t b = 0; b < bodies_.size() && b < ref.size(); ++b) {
    const BodyInfo& bi = bodies_[b];
    if (bi.parent_joint >= 0) {
      const JointInfo& ji = joints_[bi.parent_joint];
      ref[b] =
          ref[ji.parent_body] * ji.in_parent_ref * Eigen::AngleAxisd(q[bi.parent_joint], ji.axis);
    } else {
      ref[b] = base;
    }
    dBodyID id = B(bi.ode_body);
    const Vector3 p = ref[b] * bi.com_in_ref;
    dBodySetPosition(id, p.x(), p.y(), p.z());
    dMatrix3 r;
    from_mat(ref[b].linear(), r);
    dBodySetRotation(id, r);
    dBodySetLinearVel(id, 0.0, 0.0, 0.0);
    dBodySetAngularVel(id, 0.0, 0.0, 0.0);
  }
}

Status PhysicsWorld::reset(std::span<const double> q_rad) {
  if (world_ == nullptr) return Status::kNotReady;
  if (status_ == Status::kFault) {
    // ODE was left mid-step: rebuild the world from the same configuration.
    const SceneConfig config = config_;
    if (const Status s = create(config); s != Status::kOk) return s;
  }
  if (q_rad.size() != joints_.size()) return Status::kInvalidArgument;
  for (double v : q_rad)
    if (!std::isfinite(v)) return Status::kInvalidArgument;
  if (has_robot()) {
    // Base such that the first sole frame is parallel to the world and the sole midpoint is at
    // the origin.
    place_bodies(Isometry3::Identity(), q_rad);
    Isometry3 base = Isometry3::Identity();
    if (!sole_frames_.empty()) {
      Vector3 mid = Vector3::Zero();
      for (int f : sole_frames_) mid += frame_pose(f).translation();
      mid /= static_cast<double>(sole_frames_.size());
      const Matrix3 r = frame_pose(sole_frames_[0]).linear().transpose();
      base = make_pose(r, -(r * mid));
    }
    place_bodies(base, q_rad);
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    q_cmd_[j] = q_rad[j];
    qd_ff_[j] = 0.0;
    joint_torque_[j] = 0.0;
    ode_->motor_mode[j] = MotorMode::kBounded;  // the first substep finds the servo states itself
    ode_->motor_state[j] = MotorMode::kFree;
    ode_->motor_settled[j] = 0;
  }
  ode_->redo_count = 0;
  if (box_body_ != nullptr) {
    const Vector3& c = config_.box.center_m;
    dBodySetPosition(B(box_body_), c.x(), c.y(), c.z());
    dMatrix3 r;
    from_mat(Matrix3::Identity(), r);
    dBodySetRotation(B(box_body_), r);
    dBodySetLinearVel(B(box_body_), 0.0, 0.0, 0.0);
    dBodySetAngularVel(B(box_body_), 0.0, 0.0, 0.0);
  }
  for (ExternalForce& e : external_) e = ExternalForce{};
  box_force_ = Vector3::Zero();
  for (FtReading& f : ft_true_) f = FtReading{};
  ft_window_next_ = ft_window_count_ = 0;
  for (FtInfo& ft : fts_) {
    ft.far_velocity = Vector3::Zero();  // at rest
    ft.far_angular_momentum = Vector3::Zero();
  }
  for (Vector3& f : contact_force_) f = Vector3::Zero();
  num_contacts_ = 0;
  ode_->rows = ode_->bounded_rows = 0;
  time_s_ = 0.0;
  step_count_ = 0;
  imu_velocity_prev_ = has_robot() && imu_frame_ >= 0 ? imu_point_velocity() : Vector3::Zero();
  imu_acceleration_ = Vector3::Zero();
  rng_.seed(config_.sensors.seed);
  normal_.reset();
  fault_message_[0] = '\0';
  status_ = Status::kOk;
  return Status::kOk;
}

Status PhysicsWorld::set_joint_commands(std::span<const double> q_cmd_rad,
                                        std::span<const double> qd_ff_rad_s) {
  if (q_cmd_rad.size() != joints_.size() ||
      (!qd_ff_rad_s.empty() && qd_ff_rad_s.size() != joints_.size()))
    return Status::kInvalidArgument;
  for (double v : q_cmd_rad)
    if (!std::isfinite(v)) return Status::kInvalidArgument;
  for (double v : qd_ff_rad_s)
    if (!std::isfinite(v)) return Status::kInvalidArgument;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    q_cmd_[j] = q_cmd_rad[j];
    qd_ff_[j] = qd_ff_rad_s.empty() ? 0.0 : qd_ff_rad_s[j];
  }
  return Status::kOk;
}

Status PhysicsWorld::set_external_force(int slot, int frame, const Vector3& point_in_frame_m,
                                        const Vector3& force_world_N) {
  if (slot < 0 || slot >= kMaxExternalForces || frame < 0 ||
      frame >= static_cast<int>(links_.size()) || !point_in_frame_m.allFinite() ||
      !force_world_N.allFinite())
    return Status::kInvalidArgument;
  external_[slot] = {true, frame, point_in_frame_m, force_world_N};
  return Status::kOk;
}

void PhysicsWorld::clear_external_forces() {
  for (ExternalForce& e : external_) e = ExternalForce{};
}

Status PhysicsWorld::set_box_force(const Vector3& force_world_N) {
  if (box_body_ == nullptr) return Status::kBadConfig;
  if (!force_world_N.allFinite()) return Status::kInvalidArgument;
  box_force_ = force_world_N;
  return Status::kOk;
}

void PhysicsWorld::compute_servo_targets() {
  const ServoConfig& sc = config_.servo;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const JointInfo& ji = joints_[j];
    const double target = ji.limited ? std::clamp(q_cmd_[j], ji.lower, ji.upper) : q_cmd_[j];
    const double error = target - dJointGetHingeAngle(J(ji.ode_joint));
    double v = sc.gain_per_s * error + qd_ff_[j];
    if (sc.clamp_to_velocity_limit && ji.velocity_limit > 0.0)
      v = std::clamp(v, -ji.velocity_limit, ji.velocity_limit);
    double bound = std::max(0.0, ji.effort);
    if (sc.stiffness_per_effort_per_rad > 0.0) {
      // Saturated P servo: the torque bound grows with the position error (see ServoConfig).
      const double kp = sc.stiffness_per_effort_per_rad * ji.effort;
      bound = std::clamp(kp * std::abs(error) + sc.stiffness_margin_Nm, 0.0, bound);
    }
    ode_->servo_rate[j] = v;
    ode_->servo_bound[j] = bound;
  }
}

void PhysicsWorld::set_motor_rows() {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    dJointID h = J(joints_[j].ode_joint);
    const double bound = ode_->servo_bound[j];
    dJointSetHingeParam(h, dParamVel, ode_->servo_rate[j]);
    switch (bound > 0.0 ? ode_->motor_mode[j] : MotorMode::kBounded) {
      case MotorMode::kBounded:  // the servo as it is: a row bounded by +-bound (none if 0)
        dJointSetHingeParam(h, dParamFMax, bound);
        break;
      case MotorMode::kFree:  // unbounded row: ODE factors it with the joint rows
        dJointSetHingeParam(h, dParamFMax, dInfinity);
        break;
      case MotorMode::kAtUpper:  // no row: the bound as an explicit torque
      case MotorMode::kAtLower:
        dJointSetHingeParam(h, dParamFMax, 0.0);
        dJointAddHingeTorque(h, ode_->motor_mode[j] == MotorMode::kAtUpper ? bound : -bound);
        break;
    }
  }
}

void PhysicsWorld::apply_external_forces() {
  for (ExternalForce& e : external_) {
    if (!e.active) continue;
    const Isometry3 t = frame_pose(e.frame);
    const Vector3 p = t * e.point;
    e.applied_point = p;
    dBodyAddForceAtPos(B(bodies_[links_[e.frame].body].ode_body), e.force.x(), e.force.y(),
                       e.force.z(), p.x(), p.y(), p.z());
  }
  if (box_body_ != nullptr)
    dBodyAddForce(B(box_body_), box_force_.x(), box_force_.y(), box_force_.z());
}

void PhysicsWorld::save_pre_step() {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    dJointID h = J(joints_[j].ode_joint);
    dVector3 a, ax;
    dJointGetHingeAnchor(h, a);  // anchor and axis as the child (body1) carries them: the
    dJointGetHingeAxis(h, ax);   // Jacobian of this substep's rows
    ode_->axis_pre[j] = to_vec(ax);
    ode_->lever_pre[j] =
        to_vec(a) - to_vec(dBodyGetPosition(B(bodies_[joints_[j].child_body].ode_body)));
  }
  auto save = [](dBodyID b, BodyState& st) {
    std::memcpy(st.p, dBodyGetPosition(b), sizeof(st.p));
    std::memcpy(st.q, dBodyGetQuaternion(b), sizeof(st.q));
    std::memcpy(st.v, dBodyGetLinearVel(b), sizeof(st.v));
    std::memcpy(st.w, dBodyGetAngularVel(b), sizeof(st.w));
  };
  for (std::size_t b = 0; b < bodies_.size(); ++b) save(B(bodies_[b].ode_body), ode_->saved[b]);
  if (box_body_ != nullptr) save(B(box_body_), ode_->saved[bodies_.size()]);
}

void PhysicsWorld::restore_pre_step() {
  auto restore = [](dBodyID b, const BodyState& st) {
    dBodySetPosition(b, st.p[0], st.p[1], st.p[2]);
    dBodySetQuaternion(b, st.q);
    dBodySetLinearVel(b, st.v[0], st.v[1], st.v[2]);
    dBodySetAngularVel(b, st.w[0], st.w[1], st.w[2]);
  };
  for (std::size_t b = 0; b < bodies_.size(); ++b) restore(B(bodies_[b].ode_body), ode_->saved[b]);
  if (box_body_ != nullptr) restore(B(box_body_), ode_->saved[bodies_.size()]);
}

double PhysicsWorld::motor_row_torque(int j) const {
  // Torque on the child about the axis from the hinge's rows. With this substep's geometry the
  // three positional rows act at the anchor and the two rotational ones are normal to the
  // axis, so this is exactly the motor row's multiplier.
  const dJointFeedback& fb = ode_->joint_feedback[j];
  return ode_->axis_pre[j].dot(to_vec(fb.t1) - ode_->lever_pre[j].cross(to_vec(fb.f1)));
}

bool PhysicsWorld::motor_modes_consistent() const {
  // The LCP conditions of a row bounded by +-b with target rate c and CFM (A x = b + w,
  // ODE's lcp.h): inside the bounds the row holds (|torque| <= b); at +b the joint does not
  // reach its rate, J v + cfm b <= c; at -b, J v - cfm b >= c.
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const double bound = ode_->servo_bound[j];
    const MotorMode mode = ode_->motor_mode[j];
    if (!(bound > 0.0) || mode == MotorMode::kBounded) continue;
    if (mode == MotorMode::kFree) {
      if (std::abs(motor_row_torque(static_cast<int>(j))) > bound * (1.0 + kRelTol)) return false;
      continue;
    }
    const JointInfo& ji = joints_[j];
    const Vector3 w1 = to_vec(dBodyGetAngularVel(B(bodies_[ji.child_body].ode_body)));
    const Vector3 w2 = to_vec(dBodyGetAngularVel(B(bodies_[ji.parent_body].ode_body)));
    const double rate = ode_->axis_pre[j].dot(w1 - w2);
    const double slack = ode_->motor_cfm[j] * bound;
    if (mode == MotorMode::kAtUpper && rate + slack > ode_->servo_rate[j] + kRateTol_rad_s)
      return false;
    if (mode == MotorMode::kAtLower && rate - slack < ode_->servo_rate[j] - kRateTol_rad_s)
      return false;
  }
  return true;
}

void PhysicsWorld::update_motor_modes() {
  // Next substep's formulation of each servo from the state it ended this one in.
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const double bound = ode_->servo_bound[j], tau = joint_torque_[j];
    MotorMode state = MotorMode::kFree;
    if (tau >= bound * (1.0 - kRelTol))
      state = MotorMode::kAtUpper;
    else if (tau <= -bound * (1.0 - kRelTol))
      state = MotorMode::kAtLower;
    if (state != ode_->motor_state[j])
      ode_->motor_settled[j] = 0;
    else if (ode_->motor_settled[j] < 0xffff)
      ++ode_->motor_settled[j];
    ode_->motor_state[j] = state;
    MotorMode next = MotorMode::kBounded;
    if (bound > 0.0 && ode_->predict && ode_->motor_settled[j] >= kSettleSteps) {
      if (state == MotorMode::kFree) {
        if (std::abs(tau) < kFreeTorqueRatio * bound) next = MotorMode::kFree;
      } else {
        const JointInfo& ji = joints_[j];
        const Vector3 w1 = to_vec(dBodyGetAngularVel(B(bodies_[ji.child_body].ode_body)));
        const Vector3 w2 = to_vec(dBodyGetAngularVel(B(bodies_[ji.parent_body].ode_body)));
        const double rate = ode_->axis_pre[j].dot(w1 - w2);
        const double cfm_b = ode_->motor_cfm[j] * bound;
        const double slack = state == MotorMode::kAtUpper ? ode_->servo_rate[j] - rate - cfm_b
                                                          : rate - cfm_b - ode_->servo_rate[j];
        if (slack > kSaturatedSlack_rad_s) next = state;
      }
    }
    ode_->motor_mode[j] = next;
  }
}

void PhysicsWorld::collide() {
  dWorldID world = static_cast<dWorldID>(world_);
  dJointGroupID group = static_cast<dJointGroupID>(contacts_);
  num_contacts_ = 0;
  for (const CollisionPair& cp : collision_pairs_) {
    const int n = dCollide(G(cp.a), G(cp.b), kMaxContactsPerPair, ode_->contact_geoms.data(),
                           sizeof(dContactGeom));
    for (int i = 0; i < n && num_contacts_ < kMaxContacts; ++i) {
      dContact c{};
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = cp.mu;
      c.surface.soft_erp = soft_erp_;
      c.surface.soft_cfm = soft_cfm_;
      c.geom = ode_->contact_geoms[i];
      dJointID j = dJointCreateContact(world, group, &c);
      dBodyID b1 = dGeomGetBody(c.geom.g1), b2 = dGeomGetBody(c.geom.g2);
      dJointAttach(j, b1, b2);
      dJointSetFeedback(j, &ode_->contact_feedback[num_contacts_]);
      contact_pair_[num_contacts_] = cp.pair;
      contact_first_is_body1_[num_contacts_] = c.geom.g1 == G(cp.a);
      contact_ft_part_[num_contacts_] = cp.ft_part;
      ++num_contacts_;
    }
  }
}

bool PhysicsWorld::state_finite() const {
  auto body_ok = [](dBodyID b) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* q = dBodyGetQuaternion(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(q[i])) return false;
    return true;
  };
  for (const BodyInfo& b : bodies_)
    if (!body_ok(B(b.ode_body))) return false;
  return box_body_ == nullptr || body_ok(B(box_body_));
}

void PhysicsWorld::set_fault(const char* message) {
  status_ = Status::kFault;
  if (message != nullptr) std::snprintf(fault_message_, sizeof(fault_message_), "%s", message);
}

Status PhysicsWorld::step(int n_substeps) {
  if (status_ != Status::kOk) return status_ == Status::kFault ? Status::kFault : Status::kNotReady;
  if (n_substeps < 0) return Status::kInvalidArgument;
  const double dt = config_.time_step_s;
  for (int s = 0; s < n_substeps; ++s) {
    if (!state_finite()) {
      set_fault("non-finite state before the step");
      return Status::kFault;
    }
    compute_servo_targets();
    apply_external_forces();
    collide();
    save_pre_step();
    set_motor_rows();
    bool ok = Impl::guarded_step(*this, dt);
    if (ok && !motor_modes_consistent()) {
      // A guessed servo state was wrong: redo the substep with every servo as its plain
      // bounded row (ODE's LCP finds the states). The contacts stay: same bodies, same poses.
      ++ode_->redo_count;
      restore_pre_step();
      apply_external_forces();
      for (MotorMode& m : ode_->motor_mode) m = MotorMode::kBounded;
      set_motor_rows();
      ok = Impl::guarded_step(*this, dt);
    }
    if (!ok) {
      status_ = Status::kFault;  // message set by the handler or guarded_step
      return Status::kFault;
    }
    after_step();
    count_rows();
    update_motor_modes();
    dJointGroupEmpty(static_cast<dJointGroupID>(contacts_));
    if (!state_finite()) {
      set_fault("non-finite state after the step");
      return Status::kFault;
    }
    time_s_ += dt;
    ++step_count_;
  }
  return Status::kOk;
}

void PhysicsWorld::count_rows() {
  int rows = 0, bounded = 0;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    rows += 5;  // hinge
    const bool has_bound = ode_->servo_bound[j] > 0.0;
    const MotorMode m = ode_->motor_mode[j];
    if ((m == MotorMode::kBounded && has_bound) || m == MotorMode::kFree) ++rows;
    if (m == MotorMode::kBounded && has_bound) ++bounded;
  }
  rows += 3 * num_contacts_;  // normal and two dContactApprox1 friction rows, all bounded
  bounded += 3 * num_contacts_;
  ode_->rows = rows;
  ode_->bounded_rows = bounded;
}

void PhysicsWorld::after_step() {
  for (Vector3& f : contact_force_) f = Vector3::Zero();
  for (int i = 0; i < num_contacts_; ++i) {
    const dJointFeedback& fb = ode_->contact_feedback[i];
    contact_force_[contact_pair_[i]] += contact_first_is_body1_[i] ? to_vec(fb.f1) : to_vec(fb.f2);
  }
  compute_joint_torques();
  compute_ft();
  if (has_robot() && imu_frame_ >= 0) {
    const Vector3 v = imu_point_velocity();
    imu_acceleration_ = (v - imu_velocity_prev_) / config_.time_step_s;
    imu_velocity_prev_ = v;
  }
}

void PhysicsWorld::debug_raise_ode_error() {
  if (world_ == nullptr) return;
  if (!Impl::guarded_error(*this)) status_ = Status::kFault;
}

void PhysicsWorld::debug_set_nan_velocity() {
  if (bodies_.empty() && box_body_ == nullptr) return;
  dBodyID b = bodies_.empty() ? B(box_body_) : B(bodies_[0].ode_body);
  dBodySetLinearVel(b, std::nan(""), 0.0, 0.0);
}

}  // namespace sim
