#pragma once
// Internal to the controller (controller.cpp, controller_build_qp.cpp).
#include "wbc/controller.hpp"

namespace wbc::detail {

// Writes the safe hold into `out` with `status`; returns `status`.
ControllerStatus fail(ControllerStatus status, const Model& model, const ControllerData& data,
                      const ControllerInput& input, bool dynamics_valid, ControllerOutput& out);

[[nodiscard]] ControllerStatus check_input(const Model& model, const ControllerInput& in);

// Wrench at the surface frame origin of a unit weight on edge `e` of the friction pyramid of
// the point `point_m` (surface xy): edges n + mu (+-t1, +-t2), so n . edge = 1. World axes.
inline Vector6 unit_edge_wrench(const Matrix3& rot, const Eigen::Vector2d& point_m, double friction,
                                int e) {
  const Vector3 tangent = (e < 2 ? rot.col(0) : rot.col(1)) * ((e % 2 == 0) ? 1.0 : -1.0);
  const Vector3 edge = rot.col(2) + friction * tangent;
  const Vector3 r = rot * Vector3(point_m.x(), point_m.y(), 0.0);
  Vector6 wrench;
  wrench.head<3>() = edge;  // (not a comma initializer: GCC 12 -Warray-bounds with AVX)
  wrench.tail<3>() = r.cross(edge);
  return wrench;
}

}  // namespace wbc::detail
