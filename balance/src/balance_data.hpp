#pragma once
// The workspace behind compute_region(): every buffer the three methods use, laid over the
// caller's memory by balance_data_create() (the LP and hull workspaces inside it too).
#include <Eigen/Core>
#include <cstddef>

#include "balance/balance_region.hpp"
#include "balance/convex_hull3.hpp"
#include "balance/lp_solver.hpp"
#include "equilibrium_lp.hpp"
#include "projection_volume_measure.hpp"

namespace balance {

class SectionThread;

inline constexpr int kMaxClipEdges = 64;
inline constexpr int kMaxBoundVertices = 1024;
inline constexpr int kMaxBlockHullVertices = 256;

struct BalanceData {
  detail::ScaledProblem scaled;
  LpWorkspace joint_lp;    // projection method
  LpWorkspace section_lp;  // one acceleration's cross-section (exact and static methods)
  LpWorkspace small_lp;    // Chebyshev centre / boundedness checks; projection: master LP
  // Projection: the per-acceleration ray LPs of the decomposed support LP
  // (projection_support_lp.hpp), their interior point, and the master LP's planes.
  LpWorkspace ray_lp[kMaxAccelerations];
  Eigen::Vector3d ray_origin = Eigen::Vector3d::Zero();
  Halfspace3* master_planes = nullptr;  // kMaxRegionHalfspaces
  int master_count = 0;
  // Per acceleration j: the 2D convex hull (counter-clockwise) of known points of P_j
  // projected on the plane (block_e1, block_e2) orthogonal to w_j, kMaxBlockHullVertices each.
  Eigen::Vector2d* block_hull = nullptr;  // kMaxAccelerations * kMaxBlockHullVertices
  int block_hull_count[kMaxAccelerations] = {};
  Eigen::Vector3d block_e1[kMaxAccelerations];
  Eigen::Vector3d block_e2[kMaxAccelerations];
  ConvexHull3 inner;  // projection: hull of the support points
  ConvexHull3 outer;  // projection: dual hull of the support planes
  ConvexHull3 cut;    // exact: dual hull of all prisms' half-spaces
  // Scratch.
  Eigen::Vector2d* polygon = nullptr;          // kMaxPolygonVertices
  Eigen::Vector2d* polygon_tmp = nullptr;      // kMaxPolygonVertices + kMaxBoundVertices
  int* stack = nullptr;                        // 4 * kMaxPolygonVertices
  bool* keep = nullptr;                        // kMaxPolygonVertices
  Eigen::Vector3d* bound_vertices = nullptr;   // kMaxBoundVertices
  Halfspace3* planes = nullptr;                // kMaxRegionHalfspaces
  Eigen::Vector3d* dual_points = nullptr;      // kMaxHullPoints
  double* support_value = nullptr;             // per inner face slot (2 * kMaxHullPoints)
  int* support_face = nullptr;                 // per inner face slot: outer face slot
  std::uint32_t* support_gen = nullptr;        // generation of that outer face
  std::uint32_t* support_inner_gen = nullptr;  // generation of the inner face cached
  int* int_scratch = nullptr;                  // 8 * kMaxHullPoints
  Eigen::Vector3d* vec_scratch = nullptr;      // 2 * kMaxHullPoints
  detail::VolumeMeasureScratch volume;         // projection with the volume measure
  detail::HalfPlane clip[kMaxClipEdges];
  // Exact method: the simplified cross-sections, kMaxPolygonVertices per acceleration, and the
  // optional thread that computes some of them (attach_section_thread; not owned).
  Eigen::Vector2d* section_polygons = nullptr;  // kMaxAccelerations * kMaxPolygonVertices
  SectionThread* section_thread = nullptr;
};

}  // namespace balance
