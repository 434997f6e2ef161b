#pragma once
// The part of a URDF the simulator needs (links: inertial, collision boxes; joints: type,
// placement, axis, limits), parsed with tinyxml2. Configure time only (allocates).
#include <string>
#include <vector>

#include "sim/status.hpp"

namespace sim {

struct UrdfInertial {
  bool present = false;
  double mass_kg = 0.0;
  Isometry3 origin = Isometry3::Identity();  // inertial frame in the link frame
  Matrix3 inertia = Matrix3::Zero();         // about the CoM, inertial-frame axes (kg m^2)
};

struct UrdfBox {
  Isometry3 origin = Isometry3::Identity();  // box centre and axes in the link frame
  Vector3 size_m = Vector3::Zero();
};

struct UrdfLink {
  std::string name;
  UrdfInertial inertial;
  std::vector<UrdfBox> collision_boxes;  // other collision shapes are ignored
};

enum class UrdfJointType : uint8_t { kFixed, kRevolute, kContinuous, kPrismatic, kOther };

struct UrdfJoint {
  std::string name;
  UrdfJointType type = UrdfJointType::kFixed;
  std::string parent, child;
  Isometry3 origin =
      Isometry3::Identity();  // joint frame in the parent link frame (= child link frame at q = 0)
  Vector3 axis = Vector3::UnitX();  // unit, joint-frame axes
  bool has_limit = false;
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
};

struct UrdfDescription {
  std::string name;
  std::vector<UrdfLink> links;    // file order
  std::vector<UrdfJoint> joints;  // file order
  [[nodiscard]] int link_index(const std::string& name) const;
};

// URDF rpy (fixed axes x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)) to a rotation matrix.
[[nodiscard]] Matrix3 rpy_to_matrix(double roll, double pitch, double yaw);

[[nodiscard]] Status parse_urdf_file(const char* path, UrdfDescription& out);
[[nodiscard]] Status parse_urdf_string(const char* xml, UrdfDescription& out);

}  // namespace sim
