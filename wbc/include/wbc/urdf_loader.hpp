#pragma once
// URDF loader (configure time only; uses tinyxml2 and may allocate). Builds the fixed-capacity
// Model: the root link is the floating base, revolute/continuous/prismatic joints become
// bodies in file order of the joints (the joint index is the order of the movable joints in
// the file), fixed joints are merged into their parent body (their links stay as frames).
// Geometry (visual / collision, meshes) is ignored: missing mesh files are not an error.
#include <cstdint>

#include "wbc/model.hpp"

namespace wbc {

enum class UrdfStatus : uint8_t {
  kOk,
  kFileNotFound,
  kXmlError,  // not well-formed XML
  kNoRobot,   // no <robot> element
  kNoLinks,
  kMissingInertia,  // a moving body whose (merged) mass or inertia is zero / not SPD
  kBadInertia,      // negative mass, non-symmetric or indefinite inertia, triangle inequality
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

[[nodiscard]] UrdfStatus load_urdf_file(const char* path, Model& model, UrdfError* error = nullptr);
[[nodiscard]] UrdfStatus load_urdf_string(const char* xml, Model& model,
                                          UrdfError* error = nullptr);

}  // namespace wbc
