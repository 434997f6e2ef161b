#pragma once
// Status codes and basic types of the simulator library.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

enum class Status : uint8_t {
  kOk,
  kFileError,         // URDF file missing or not XML
  kParseError,        // malformed URDF element
  kUnsupportedModel,  // a joint type or FT layout this simulator does not handle
  kBadConfig,         // a configured frame is missing, or a parameter is out of range
  kOdeUnavailable,    // ODE is not the double-precision build, or dInitODE2 failed
  kCapacityExceeded,  // more joints / sensors than the fixed capacities
  kNotReady,          // create() / reset() not (successfully) called
  kInvalidArgument,   // wrong size, unknown index, non-finite number
  kFault,             // ODE reported an error or the state became non-finite
};

[[nodiscard]] const char* to_string(Status status);

}  // namespace sim
