#pragma once
// The workspace behind compute_region(): every buffer the three methods use, allocated once.
#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/convex_hull3.hpp"
#include "balance/lp_solver.hpp"
#include "equilibrium_lp.hpp"
#include "projection_volume_measure.hpp"

namespace balance {

inline constexpr int kMaxClipEdges = 64;
inline constexpr int kMaxBoundVertices = 1024;

// An LP workspace together with the memory it lives in.
struct OwnedLp {
  std::unique_ptr<std::byte[]> memory;
  LpWorkspace ws;
  [[nodiscard]] bool create(const LpCapacity& capacity);
};

struct OwnedHull {
  std::unique_ptr<std::byte[]> memory;
  ConvexHull3 hull;
  [[nodiscard]] bool create(const HullCapacity& capacity);
};

struct BalanceData {
  detail::ScaledProblem scaled;
  OwnedLp joint_lp;    // projection method
  OwnedLp section_lp;  // one acceleration's cross-section (exact and static methods)
  OwnedLp small_lp;    // Chebyshev centre / boundedness checks
  OwnedHull inner;     // projection: hull of the support points
  OwnedHull outer;     // projection: dual hull of the support planes
  OwnedHull cut;       // exact: dual hull of all prisms' half-spaces
  // Scratch.
  std::unique_ptr<Eigen::Vector2d[]> polygon;          // kMaxPolygonVertices
  std::unique_ptr<Eigen::Vector2d[]> polygon_tmp;      // kMaxPolygonVertices
  std::unique_ptr<int[]> stack;                        // 4 * kMaxPolygonVertices
  std::unique_ptr<bool[]> keep;                        // kMaxPolygonVertices
  std::unique_ptr<Eigen::Vector3d[]> bound_vertices;   // kMaxBoundVertices
  std::unique_ptr<Halfspace3[]> planes;                // kMaxRegionHalfspaces
  std::unique_ptr<Eigen::Vector3d[]> dual_points;      // kMaxRegionHalfspaces
  std::unique_ptr<double[]> support_value;             // per inner face slot
  std::unique_ptr<int[]> support_face;                 // per inner face slot: outer face slot
  std::unique_ptr<std::uint32_t[]> support_gen;        // generation of that outer face
  std::unique_ptr<std::uint32_t[]> support_inner_gen;  // generation of the inner face cached
  std::unique_ptr<int[]> int_scratch;                  // 4 * kMaxHullPoints
  std::unique_ptr<Eigen::Vector3d[]> vec_scratch;      // kMaxHullPoints
  detail::VolumeMeasureScratch volume;                 // projection with the volume measure
  detail::HalfPlane clip[kMaxClipEdges];
  int clip_count = 0;
};

}  // namespace balance
