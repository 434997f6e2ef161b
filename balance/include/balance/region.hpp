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

// How the projection method measures the gap between its inner and outer polytopes (the next
// direction, and the stopping measure with stop_on_measure).
enum class ProjectionMeasure : std::uint8_t {
  kSupportFunction,  // the paper: support function s_i per inner face; measure sum s_i A_i / 3
  kVolume,  // Audren et al. (the paper's Table I baseline): the outer volume each inner face cuts
            // off; the largest one's face is next (direction_rule ignored); measure
            // V(outer) - V(inner)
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
  ProjectionMeasure measure = ProjectionMeasure::kSupportFunction;
  // Projection: when set, the phases of the iterations are timed with this clock (microseconds,
  // any epoch; the caller picks wall or CPU time) into stats. For benchmarks: never used for a
  // decision.
  double (*phase_clock_us)() = nullptr;
};

struct RegionStats {
  RegionMethod method = RegionMethod::kExact;
  int lp_solves = 0;
  int iterations = 0;              // projection: directions searched; exact: cross-section vertices
  long pivots = 0;                 // simplex pivots and bound flips, all LPs
  double measure = 0.0;            // projection: sum s_i A_i / 3 (m^3); exact: 0 (within tolerance)
  double max_support_gap_m = 0.0;  // projection: max s_i; exact: the tolerance used
  double time_us = 0.0;            // filled by callers that time it (not used for any decision)
  // Projection with phase_clock_us: the paper's Table I rows. solve: the LPs; measure: the support
  // functions or cut-off volumes and the stopping measure; update: the inner and outer hulls.
  double solve_us = 0.0;
  double measure_us = 0.0;
  double update_us = 0.0;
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
