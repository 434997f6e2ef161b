#pragma once
// Status codes and basic types of the simulator library.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace sim {

// The same names as wbc:: and hal:: (one spelling of the Eigen types across the project).
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Isometry3 = Eigen::Isometry3d;
using Quaternion = Eigen::Quaterniond;

enum class Status : uint8_t {
  kOk,
  kBadDescription,    // the robot description is not a tree (link indices, parents, root)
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
