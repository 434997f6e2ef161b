#pragma once
// Internal to wbc_loaders: what the URDF reader and the Model builder share
// (urdf_document.cpp, urdf_loader.cpp): the failure report and the inertia tolerance.
// Configure time only.
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "wbc/urdf_document.hpp"

namespace wbc::detail {

// Tolerance on the principal moments (sign and triangle inequality): relative to their sum,
// plus an absolute floor of 1e-6 kg m^2 (1 kg at 1 mm, negligible for a humanoid). Exported
// files round to a few digits and can be slightly indefinite: HRP-4C's wrist roll links are
// (principal moments -7e-8, 2.8e-7, 3.1e-7 kg m^2). Such values are kept as the file gives them.
inline double inertia_tolerance(const Vector3& principal_moments) {
  constexpr double kInertiaRelTol = 1e-6;
  constexpr double kInertiaAbsTol_kgm2 = 1e-6;
  return kInertiaRelTol * std::abs(principal_moments.sum()) + kInertiaAbsTol_kgm2;
}

// Fills `error` (when given) with the status, the line and "status (line N): what"; returns the
// status so callers can `return urdf_fail(...)`.
__attribute__((format(printf, 4, 5))) inline UrdfStatus urdf_fail(UrdfError* error, UrdfStatus s,
                                                                  int line, const char* fmt, ...) {
  if (error != nullptr) {
    error->status = s;
    error->line = line;
    va_list args;
    va_start(args, fmt);
    char body[200];
    std::vsnprintf(body, sizeof body, fmt, args);
    va_end(args);
    std::snprintf(error->message, sizeof error->message, "%s (line %d): %s", to_string(s), line,
                  body);
  }
  return s;
}

}  // namespace wbc::detail
