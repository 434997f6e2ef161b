#pragma once
// A test-side ODE world built from a UrdfTree (one ODE body per moving body with the fixed
// links merged; ODE bodies sit at their CoM with the inertia about it in body axes), and the
// ODE error handling / initialisation as a GoogleTest environment.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "urdf_tree.hpp"

#if !defined(dDOUBLE) || defined(dSINGLE)
#error "the ODE oracle needs ODE built in double precision (dDOUBLE)"
#endif

namespace oracle {

using Eigen::Vector3d;

inline int g_ode_messages = 0;  // dMessage calls (LCP warnings etc.)

inline std::string format(const char* what, int num, const char* msg, va_list ap) {
  char buf[1024];
  std::vsnprintf(buf, sizeof(buf), msg, ap);
  return std::string(what) + " " + std::to_string(num) + ": " + buf;
}
// ODE's dError / dDebug abort after the handler returns: throw instead.
inline void ode_error(int num, const char* msg, va_list ap) {
  throw std::runtime_error(format("ODE error", num, msg, ap));
}
inline void ode_debug(int num, const char* msg, va_list ap) {
  throw std::runtime_error(format("ODE debug", num, msg, ap));
}
inline void ode_message(int num, const char* msg, va_list ap) {
  ++g_ode_messages;
  std::fprintf(stderr, "%s\n", format("ODE message", num, msg, ap).c_str());
}

class OdeEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    dSetErrorHandler(ode_error);
    dSetDebugHandler(ode_debug);
    dSetMessageHandler(ode_message);
    ASSERT_NE(dInitODE2(0), 0);
    ASSERT_EQ(dCheckConfiguration("ODE_double_precision"), 1)
        << "libode is not double precision: " << dGetConfiguration();
  }
  void TearDown() override { dCloseODE(); }
};

// One ODE world of the tree at a pose. Torques and accelerations are indexed by UrdfTree joint.
class OdeRobot {
 public:
  OdeRobot(const oracle::UrdfTree& tree, const Eigen::Isometry3d& base,
           const std::vector<double>& tree_q, bool fixed_base)
      : tree_(tree) {
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, 0.0, -9.81);
    dWorldSetERP(world_, 0.0);  // the pose is exactly assembled: no drift correction
    dWorldSetCFM(world_, 0.0);  // rigid constraints
    const auto merged = oracle::merge_fixed_links(tree);
    const auto x = oracle::link_placements(tree, base, tree_q);
    group_.assign(tree.links.size(), -1);
    for (size_t b = 0; b < merged.size(); ++b) {
      for (int l : merged[b].links) group_[static_cast<size_t>(l)] = static_cast<int>(b);
      const Eigen::Isometry3d& xr = x[static_cast<size_t>(merged[b].root_link)];
      const Vector3d c = xr * merged[b].com;
      dBodyID body = dBodyCreate(world_);
      dBodySetPosition(body, c.x(), c.y(), c.z());
      dMatrix3 r;
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) r[4 * i + k] = xr.linear()(i, k);
        r[4 * i + 3] = 0.0;
      }
      dBodySetRotation(body, r);
      dMass mass;
      const Eigen::Matrix3d& in = merged[b].inertia;
      dMassSetParameters(&mass, merged[b].mass, 0.0, 0.0, 0.0, in(0, 0), in(1, 1), in(2, 2),
                         in(0, 1), in(0, 2), in(1, 2));
      dBodySetMass(body, &mass);
      bodies_.push_back(body);
      com0_.push_back(c);
    }
    for (size_t ji = 0; ji < tree.joints.size(); ++ji) {
      const oracle::UrdfJoint& j = tree.joints[ji];
      joints_.push_back(nullptr);
      axis_.emplace_back(Vector3d::Zero());
      anchor_.emplace_back(Vector3d::Zero());
      if (!j.movable()) continue;
      const Eigen::Isometry3d& xc = x[static_cast<size_t>(j.child)];
      const Vector3d axis = xc.linear() * j.axis;
      const Vector3d anchor = xc.translation();
      dJointID joint = nullptr;
      if (j.type == oracle::UrdfJointType::kPrismatic) {
        joint = dJointCreateSlider(world_, nullptr);
        dJointAttach(joint, child_body(ji), parent_body(ji));
        dJointSetSliderAxis(joint, axis.x(), axis.y(), axis.z());
      } else {
        joint = dJointCreateHinge(world_, nullptr);
        // body1 = child, body2 = parent: dJointAddHingeTorque then pushes the child positively
        // about the axis, as our joint torque does.
        dJointAttach(joint, child_body(ji), parent_body(ji));
        dJointSetHingeAnchor(joint, anchor.x(), anchor.y(), anchor.z());
        dJointSetHingeAxis(joint, axis.x(), axis.y(), axis.z());
      }
      joints_.back() = joint;
      axis_.back() = axis;
      anchor_.back() = anchor;
    }
    if (fixed_base) {
      dJointID weld = dJointCreateFixed(world_, nullptr);
      dJointAttach(weld, bodies_[0], nullptr);
      dJointSetFixed(weld);
    }
    base_origin_ = base.translation();
    base_rotation_ = base.linear();
  }
  ~OdeRobot() { dWorldDestroy(world_); }
  OdeRobot(const OdeRobot&) = delete;
  OdeRobot& operator=(const OdeRobot&) = delete;

  void add_joint_torque(int tree_joint, double tau) {
    const oracle::UrdfJoint& j = tree_.joints[static_cast<size_t>(tree_joint)];
    dJointID joint = joints_[static_cast<size_t>(tree_joint)];
    if (j.type == oracle::UrdfJointType::kPrismatic) {
      // Equal and opposite forces at one point: exactly a joint force (dJointAddSliderForce
      // applies them at the CoMs with its own compensating torques instead).
      const Vector3d f = tau * axis_[static_cast<size_t>(tree_joint)];
      const Vector3d& p = anchor_[static_cast<size_t>(tree_joint)];
      dBodyAddForceAtPos(child_body(static_cast<size_t>(tree_joint)), f.x(), f.y(), f.z(), p.x(),
                         p.y(), p.z());
      dBodyAddForceAtPos(parent_body(static_cast<size_t>(tree_joint)), -f.x(), -f.y(), -f.z(),
                         p.x(), p.y(), p.z());
    } else {
      dJointAddHingeTorque(joint, tau);
    }
  }

  void step(double dt) {
    dt_ = dt;
    ASSERT_NE(dWorldStep(world_, dt), 0);
  }

  // Velocity after the step of the point that was at p (world), from the body's CoM
  // velocity and angular velocity (rigid-body field about the initial CoM).
  Vector3d point_velocity(size_t body, const Vector3d& p) const {
    const dReal* v = dBodyGetLinearVel(bodies_[body]);
    return Vector3d(v[0], v[1], v[2]) + angular_velocity(body).cross(p - com0_[body]);
  }
  Vector3d angular_velocity(size_t body) const {
    const dReal* w = dBodyGetAngularVel(bodies_[body]);
    return Vector3d(w[0], w[1], w[2]);
  }

  // Joint acceleration (rad/s^2 or m/s^2) after step().
  double joint_acceleration(int tree_joint) const {
    const auto ji = static_cast<size_t>(tree_joint);
    const size_t c = static_cast<size_t>(group_[static_cast<size_t>(tree_.joints[ji].child)]);
    const size_t p = static_cast<size_t>(group_[static_cast<size_t>(tree_.joints[ji].parent)]);
    if (tree_.joints[ji].type == oracle::UrdfJointType::kPrismatic) {
      return axis_[ji].dot(point_velocity(c, anchor_[ji]) - point_velocity(p, anchor_[ji])) / dt_;
    }
    return axis_[ji].dot(angular_velocity(c) - angular_velocity(p)) / dt_;
  }
  // Base [linear acceleration of the base origin; angular acceleration], base axes.
  Eigen::Matrix<double, 6, 1> base_acceleration() const {
    Eigen::Matrix<double, 6, 1> a;
    a.head<3>() = base_rotation_.transpose() * point_velocity(0, base_origin_) / dt_;
    a.tail<3>() = base_rotation_.transpose() * angular_velocity(0) / dt_;
    return a;
  }
  // Largest linear (at the CoM) or angular acceleration over the bodies.
  double max_body_acceleration() const {
    double m = 0.0;
    for (size_t b = 0; b < bodies_.size(); ++b) {
      m = std::max(m, point_velocity(b, com0_[b]).cwiseAbs().maxCoeff() / dt_);
      m = std::max(m, angular_velocity(b).cwiseAbs().maxCoeff() / dt_);
    }
    return m;
  }

 private:
  dBodyID child_body(size_t ji) const {
    return bodies_[static_cast<size_t>(group_[static_cast<size_t>(tree_.joints[ji].child)])];
  }
  dBodyID parent_body(size_t ji) const {
    return bodies_[static_cast<size_t>(group_[static_cast<size_t>(tree_.joints[ji].parent)])];
  }

  const oracle::UrdfTree& tree_;
  dWorldID world_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<Vector3d> com0_;
  std::vector<int> group_;  // link -> body
  std::vector<dJointID> joints_;
  std::vector<Vector3d> axis_;    // world, at the pose
  std::vector<Vector3d> anchor_;  // world, at the pose
  Vector3d base_origin_;
  Eigen::Matrix3d base_rotation_;
  double dt_ = 1.0;
};

}  // namespace oracle
