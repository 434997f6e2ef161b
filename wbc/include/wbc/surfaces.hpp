#pragma once
// Contact surfaces of a robot: planar polygons attached to model frames, read from mc_rtc's
// RSDF files (<planar_surface name link><origin xyz rpy/><points><point xy/>...), a format
// robot descriptions already ship (configure time; uses tinyxml2).
#include <cstdint>

#include "balance/fixed_vector.hpp"
#include "wbc/model.hpp"

namespace wbc {

inline constexpr int kMaxSurfaces = 16;
inline constexpr int kMaxSurfacePoints = 8;

// A planar surface. As in mc_rtc, its frame's z axis is the direction of the contact force
// the environment applies on the robot (a sole's z points up, into the foot).
struct Surface {
  Name name;
  int frame = -1;  // model frame at the surface origin (created by the loader: "<name>")
  balance::FixedVector<Eigen::Vector2d, kMaxSurfacePoints> points_m;  // polygon, surface frame
};

struct SurfaceSet {
  balance::FixedVector<Surface, kMaxSurfaces> surfaces;
  [[nodiscard]] int find(const char* name) const;  // -1 when absent
};

enum class SurfaceStatus : uint8_t {
  kOk,
  kFileNotFound,
  kXmlError,
  kUnknownLink,  // the surface's link is not a frame of the model
  kBadNumber,
  kTooManySurfaces,
  kTooManyPoints,
  kTooFewPoints,  // fewer than 3 points
  kDuplicateName,
  kTooManyFrames,  // the model has no room for the surface frame
};

[[nodiscard]] const char* to_string(SurfaceStatus status);

// Appends the planar surfaces of an RSDF file to `set`, adding one frame per surface to
// `model` (named as the surface). Other surface kinds (cylindrical, gripper) are skipped.
[[nodiscard]] SurfaceStatus load_rsdf_file(const char* path, Model& model, SurfaceSet& set,
                                           char* message = nullptr, int message_size = 0);

}  // namespace wbc
