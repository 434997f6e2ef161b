#pragma once
// The CoM balance region: what every method returns, and the settings they take.
#include <Eigen/Core>
#include <cstdint>

#include "balance/capacity.hpp"
#include "balance/fixed_vector.hpp"
#include "balance/problem.hpp"

namespace balance {

inline constexpr int kMaxRegionVertices = 2 * kMaxRegionHalfspaces;
inline constexpr int kMaxRegionFaceIndices = 6 * kMaxRegionHalfspaces;

enum class RegionMethod : std::uint8_t { kStaticPolygon, kProjection, kExact };
[[nodiscard]] const char* to_string(RegionMethod method);

enum class RegionStatus : std::uint8_t {
  kOk,
  kInvalidProblem,    // see check_problem()
  kEmpty,             // no CoM position is in equilibrium for every acceleration
  kNoInterior,        // the region is not empty but flat (no interior): unusable as a constraint
  kIterationLimit,    // max_iterations reached before the tolerance (result still valid, coarser)
  kSolverFailure,     // an LP ended numerically failed / unbounded where it cannot be
  kCapacityExceeded,  // more vertices or faces than the compiled capacity
};
[[nodiscard]] const char* to_string(RegionStatus status);

// How the projection method picks the next search direction.
enum class DirectionRule : std::uint8_t {
  kLargestGap,        // the paper: the inner face with the largest support function
  kNewestFacesFirst,  // the largest gap among the faces the last support point created, if
                      // above tolerance, else the paper's rule (keeps LP warm starts local)
};

struct RegionSettings {
  // Exact method: Hausdorff tolerance of each cross-section (m). Projection: the largest
  // support gap s_i left between inner and outer polytopes (m), unless stop_on_measure.
  double tolerance_m = 1e-5;
  int max_iterations = 2000;     // projection: LP directions after the initial ones
  bool stop_on_measure = false;  // projection: stop when sum s_i A_i / 3 <= measure_tolerance_m3
  double measure_tolerance_m3 = 1e-9;
  // Projection: start the support LPs from the previous call's basis when the LP has the same
  // shape (contacts moved a little). Off by default so one call's output depends on its inputs
  // only.
  bool warm_start = false;
  DirectionRule direction_rule = DirectionRule::kNewestFacesFirst;
};

struct RegionStats {
  RegionMethod method = RegionMethod::kExact;
  int lp_solves = 0;
  int iterations = 0;              // projection: directions searched; exact: cross-section vertices
  long pivots = 0;                 // simplex pivots and bound flips, all LPs
  double measure = 0.0;            // projection: sum s_i A_i / 3 (m^3); exact: 0 (within tolerance)
  double max_support_gap_m = 0.0;  // projection: max s_i; exact: the tolerance used
  double time_us = 0.0;            // filled by callers that time it (not used for any decision)
};

// V- and H-representation. At the compiled capacities a Region is about 440 KB: allocate it
// once at configure time (e.g. std::make_unique), not on a stack. dimension 2: x, y in the plane orthogonal to (vertical) gravity,
// vertices' z = 0 and halfspace normals' z = 0, vertices counter-clockwise.
// dimension 3: faces are vertex-index loops, counter-clockwise seen from outside.
struct Region {
  RegionStatus status = RegionStatus::kEmpty;
  int dimension = 3;
  FixedVector<Eigen::Vector3d, kMaxRegionVertices> vertices;
  FixedVector<Halfspace3, kMaxRegionHalfspaces> halfspaces;  // unit normals, a . c <= b
  // Face f of a 3D region: face_indices[face_start[f] .. face_start[f+1]), halfspace f.
  FixedVector<int, kMaxRegionHalfspaces + 1> face_start;
  FixedVector<int, kMaxRegionFaceIndices> face_indices;
  RegionStats stats;
};

}  // namespace balance
