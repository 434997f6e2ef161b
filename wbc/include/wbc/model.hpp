#pragma once
// The rigid-body model of a floating-base robot (built once at configure time, then const).
//
// Conventions (as Pinocchio's free-flyer):
//  * Configuration: base position in the world (m), base orientation (unit quaternion, base
//    frame to world), actuated joint positions (rad or m) in the model's joint order (the order
//    of the movable joints in the URDF file).
//  * Generalized velocity v (size nv = 6 + n_joints): v[0:3] base linear velocity and v[3:6]
//    base angular velocity, BOTH expressed in the base frame; then the joint velocities.
//  * Generalized forces use the same layout (base wrench [force; torque] in the base frame).
//  * Spatial vectors are [linear; angular].
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "balance/fixed_vector.hpp"
#include "wbc/capacity.hpp"

namespace wbc {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Isometry3 = Eigen::Isometry3d;
using Quaternion = Eigen::Quaterniond;
using VectorJ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using VectorV = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using MatrixVV = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Matrix3V = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDof>;
using Matrix6V = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;

// A fixed-capacity, zero-terminated name.
struct Name {
  std::array<char, kMaxNameLength> text{};
  [[nodiscard]] const char* c_str() const { return text.data(); }
  // False (and the name left empty) when `s` does not fit.
  [[nodiscard]] bool assign(const char* s);
  [[nodiscard]] bool equals(const char* s) const;
};

enum class JointType : uint8_t { kRevolute, kPrismatic };

// Mass properties of a rigid body, expressed in the body (joint) frame.
struct Inertia {
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();                    // centre of mass in the body frame
  Matrix3 rotational_inertia_kgm2 = Matrix3::Zero();  // about the CoM, body-frame axes
};

// One moving body. Body 0 is the floating base; every other body hangs from one actuated
// joint whose frame is the body frame. Bodies are stored parents first.
struct Body {
  Name name;        // the URDF link
  int parent = -1;  // parent body index (-1 for the base)
  int joint = -1;   // actuated joint index (= index into q and v[6+..]), -1 base
  JointType type = JointType::kRevolute;
  Vector3 axis = Vector3::UnitZ();                    // unit joint axis in the body frame
  Isometry3 parent_to_joint = Isometry3::Identity();  // joint frame in the parent frame at q=0
  Inertia inertia;  // including every link merged into it through fixed joints
};

struct JointLimits {
  double position_min = 0.0;  // rad or m (-inf/+inf for continuous joints)
  double position_max = 0.0;
  double velocity_max = 0.0;  // rad/s or m/s (+inf when the file gives none)
  double effort_max = 0.0;    // N m or N (+inf when the file gives none)
};

// A named frame rigidly attached to a body (every URDF link is one, also the merged ones).
struct Frame {
  Name name;
  int body = 0;
  Isometry3 body_to_frame = Isometry3::Identity();  // frame placement in the body frame
};

struct Model {
  Name robot_name;
  int n_joints = 0;
  balance::FixedVector<Body, kMaxBodies> bodies;  // bodies[0] is the floating base
  std::array<Name, kMaxJoints> joint_names{};     // in joint-index order
  std::array<int, kMaxJoints> joint_body{};       // body of each joint
  std::array<JointLimits, kMaxJoints> limits{};
  balance::FixedVector<Frame, kMaxFrames> frames;
  Vector3 gravity_mps2 = Vector3(0.0, 0.0, -9.81);
  double total_mass_kg = 0.0;

  [[nodiscard]] int nv() const { return 6 + n_joints; }
  // -1 when absent.
  [[nodiscard]] int find_joint(const char* name) const;
  [[nodiscard]] int find_frame(const char* name) const;
  [[nodiscard]] int find_body(const char* name) const;
};

struct Configuration {
  Vector3 base_position_m = Vector3::Zero();
  Quaternion base_orientation = Quaternion::Identity();  // base to world
  VectorJ joint_positions;                               // size n_joints
};

// A configuration of the model's size (base at the origin, joints at zero).
[[nodiscard]] Configuration neutral_configuration(const Model& model);

// Adds a user frame (e.g. a sensor or a contact surface centre). Returns its index or -1 when
// the frame capacity is exhausted, the name is taken or `body` is not a body of the model.
[[nodiscard]] int add_frame(Model& model, const char* name, int body,
                            const Isometry3& body_to_frame);

}  // namespace wbc
