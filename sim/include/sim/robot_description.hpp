#pragma once
// The robot the simulator builds (PhysicsWorld::create, SceneConfig::robot): links (inertial,
// collision boxes) and joints (type, parent and child link, placement, axis, limits), in the
// order of the robot's description file. A plain struct: sim/ reads no file format. The
// programs fill it from the project's URDF reader (firmware/sim_robot_description.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "sim/status.hpp"

namespace sim {

struct LinkInertial {
  bool present = false;  // false: a massless link
  double mass_kg = 0.0;
  Isometry3 origin = Isometry3::Identity();  // inertial frame in the link frame
  Matrix3 inertia = Matrix3::Zero();         // about the CoM, inertial-frame axes (kg m^2)
};

struct CollisionBox {
  Isometry3 origin = Isometry3::Identity();  // box centre and axes in the link frame
  Vector3 size_m = Vector3::Zero();
};

struct RobotLink {
  std::string name;
  LinkInertial inertial;
  std::vector<CollisionBox> collision_boxes;  // the robot's only collision shapes
};

enum class RobotJointType : uint8_t { kFixed, kRevolute, kContinuous, kPrismatic };

struct RobotJoint {
  std::string name;
  RobotJointType type = RobotJointType::kFixed;
  int parent_link = -1;  // index in RobotDescription::links
  int child_link = -1;
  Isometry3 origin =
      Isometry3::Identity();  // joint frame in the parent link frame (= child link frame at q = 0)
  Vector3 axis = Vector3::UnitX();  // unit, joint-frame axes
  bool has_limit = false;
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
};

struct RobotDescription {
  std::string name;
  std::vector<RobotLink> links;    // empty: no robot
  std::vector<RobotJoint> joints;  // file order (the movable ones give the joint order)
  [[nodiscard]] bool empty() const { return links.empty(); }
};

}  // namespace sim
