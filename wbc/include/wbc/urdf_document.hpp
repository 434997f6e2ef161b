#pragma once
// The URDF reader (configure time only; tinyxml2, allocates). One reader for the whole project:
// the controller's Model is built from its document (wbc/urdf_loader.hpp), and the programs fill
// the simulator's robot description from the same document. The document is the file as
// written, in file order: links (inertial with its origin, collision boxes; other geometry and
// meshes are ignored, a missing mesh file is not an error) and joints (type, parent and child,
// origin, axis, the <limit> attributes as written). It is checked as the Model needs it:
// numbers, names, a tree with one root, physically valid link inertias, joint limits, and the
// Model's capacities (wbc/capacity.hpp). Every failure names the culprit and the XML line.
#include <cstdint>
#include <string>
#include <vector>

#include "wbc/model.hpp"

namespace wbc {

enum class UrdfStatus : uint8_t {
  kOk,
  kFileNotFound,
  kXmlError,  // not well-formed XML
  kNoRobot,   // no <robot> element
  kNoLinks,
  kMissingInertia,  // <inertial> without <mass> / <inertia>, or a moving body whose (merged)
                    // mass or inertia is zero (or indefinite)
  kBadInertia,      // negative mass, indefinite inertia, triangle inequality (beyond tolerance)
  kBadNumber,       // an attribute that does not parse as the numbers it must hold
  kUnknownLink,     // a joint names a parent or child link that does not exist
  kDuplicateName,
  kMultipleParents,       // a link is the child of two joints
  kLoop,                  // the joint graph has a cycle
  kMultipleRoots,         // more than one link without a parent
  kUnsupportedJointType,  // floating, planar, or unknown
  kBadAxis,               // zero axis
  kTooManyJoints,         // exceeds kMaxJoints
  kTooManyFrames,         // exceeds kMaxFrames
  kNameTooLong,           // exceeds kMaxNameLength - 1
  kBadLimits,             // lower > upper, negative velocity or effort
};

[[nodiscard]] const char* to_string(UrdfStatus status);

struct UrdfError {
  UrdfStatus status = UrdfStatus::kOk;
  int line = 0;            // XML line of the offending element when known
  char message[256] = {};  // human-readable: what and where (link / joint name)
};

struct UrdfInertial {
  bool present = false;  // no <inertial>: a massless link (legal URDF)
  double mass_kg = 0.0;
  Isometry3 origin = Isometry3::Identity();  // inertial frame in the link frame
  Matrix3 inertia_kgm2 = Matrix3::Zero();    // about the CoM, inertial-frame axes
};

struct UrdfCollisionBox {
  Isometry3 origin = Isometry3::Identity();  // box centre and axes in the link frame
  Vector3 size_m = Vector3::Zero();          // positive
};

struct UrdfLink {
  std::string name;
  int line = 0;
  UrdfInertial inertial;
  std::vector<UrdfCollisionBox> collision_boxes;  // <collision><geometry><box>, file order
  int parent_joint = -1;                          // -1: the root
};

enum class UrdfJointType : uint8_t { kRevolute, kContinuous, kPrismatic, kFixed };

struct UrdfJoint {
  std::string name;
  int line = 0;
  UrdfJointType type = UrdfJointType::kFixed;
  int parent_link = -1;  // index in UrdfDocument::links
  int child_link = -1;
  Isometry3 origin = Isometry3::Identity();  // joint frame in the parent link frame
  Vector3 axis = Vector3::UnitX();           // unit, joint-frame axes (movable joints)
  // The <limit> element as written (movable joints; absent attributes are 0, as in URDF).
  bool has_limit = false;
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
  int index = -1;  // movable joint index (file order of the movable joints), -1 when fixed
  [[nodiscard]] bool movable() const { return type != UrdfJointType::kFixed; }
};

struct UrdfDocument {
  std::string robot_name;
  std::vector<UrdfLink> links;    // file order
  std::vector<UrdfJoint> joints;  // file order
  int root_link = -1;
  int n_movable = 0;
  [[nodiscard]] int find_link(const char* name) const;  // -1 when absent
};

[[nodiscard]] UrdfStatus read_urdf_file(const char* path, UrdfDocument& document,
                                        UrdfError* error = nullptr);
[[nodiscard]] UrdfStatus read_urdf_string(const char* xml, UrdfDocument& document,
                                          UrdfError* error = nullptr);

}  // namespace wbc
