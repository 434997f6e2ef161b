#include "firmware/sim_robot_description.hpp"

namespace firmware {
namespace {

sim::RobotJointType to_sim(wbc::UrdfJointType type) {
  switch (type) {
    case wbc::UrdfJointType::kRevolute:
      return sim::RobotJointType::kRevolute;
    case wbc::UrdfJointType::kContinuous:
      return sim::RobotJointType::kContinuous;
    case wbc::UrdfJointType::kPrismatic:
      return sim::RobotJointType::kPrismatic;
    case wbc::UrdfJointType::kFixed:
      break;
  }
  return sim::RobotJointType::kFixed;
}

}  // namespace

sim::RobotDescription to_sim_robot(const wbc::UrdfDocument& document) {
  sim::RobotDescription robot;
  robot.name = document.robot_name;
  robot.links.reserve(document.links.size());
  for (const wbc::UrdfLink& l : document.links) {
    sim::RobotLink link;
    link.name = l.name;
    link.inertial.present = l.inertial.present;
    link.inertial.mass_kg = l.inertial.mass_kg;
    link.inertial.origin = l.inertial.origin;
    link.inertial.inertia = l.inertial.inertia_kgm2;
    for (const wbc::UrdfCollisionBox& b : l.collision_boxes)
      link.collision_boxes.push_back(sim::CollisionBox{b.origin, b.size_m});
    robot.links.push_back(std::move(link));
  }
  robot.joints.reserve(document.joints.size());
  for (const wbc::UrdfJoint& j : document.joints) {
    sim::RobotJoint joint;
    joint.name = j.name;
    joint.type = to_sim(j.type);
    joint.parent_link = j.parent_link;
    joint.child_link = j.child_link;
    joint.origin = j.origin;
    joint.axis = j.axis;
    joint.has_limit = j.has_limit;
    joint.lower = j.lower;
    joint.upper = j.upper;
    joint.effort = j.effort;
    joint.velocity = j.velocity;
    robot.joints.push_back(std::move(joint));
  }
  return robot;
}

wbc::UrdfStatus read_sim_robot(const char* urdf_path, sim::RobotDescription& out,
                               wbc::UrdfError* error) {
  wbc::UrdfDocument document;
  const wbc::UrdfStatus s = wbc::read_urdf_file(urdf_path, document, error);
  if (s == wbc::UrdfStatus::kOk) out = to_sim_robot(document);
  return s;
}

}  // namespace firmware
