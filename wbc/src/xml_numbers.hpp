#pragma once
// Internal to wbc_loaders: the number and orientation syntax the URDF (urdf_document.cpp) and
// RSDF (surfaces.cpp) readers share. Configure time only.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>

#include "wbc/model.hpp"

namespace wbc::detail {

// Parses exactly `n` whitespace-separated finite numbers (trailing whitespace allowed).
inline bool parse_numbers(const char* text, double* out, int n) {
  if (text == nullptr) return false;
  const char* p = text;
  for (int i = 0; i < n; ++i) {
    char* end = nullptr;
    out[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(out[i])) return false;
    p = end;
  }
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
  return *p == '\0';
}

// URDF roll-pitch-yaw: fixed axes x, then y, then z (R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Matrix3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace wbc::detail
