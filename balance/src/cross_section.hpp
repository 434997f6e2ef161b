#pragma once
// One acceleration's balance cross-section: the polygon P_j such that the region for a_j is
// the prism {c : (e1 . c, e2 . c) in P_j} along w_j (the moment equation involves c only
// through c x w_j). Computed exactly by the shadow-vertex sweep, then simplified to a
// Hausdorff tolerance from the inside.
#include <Eigen/Core>

#include "balance/region.hpp"
#include "balance_data.hpp"

namespace balance::detail {

struct SectionResult {
  RegionStatus status = RegionStatus::kOk;
  bool unconstrained = false;  // |w_j| = 0 (free fall) and feasible: no constraint on c
  int vertex_count = 0;        // simplified polygon in scratch.polygon (CCW, p coordinates)
  int exact_vertex_count = 0;
  int pivots = 0;
};

// The buffers one cross-section is computed in: BalanceData's own (section_scratch()) or a
// section thread's (section_thread.hpp). A cross-section's result depends only on its inputs,
// not on which scratch computed it nor on what that scratch computed before.
struct SectionScratch {
  LpWorkspace* lp = nullptr;
  Eigen::Vector2d* polygon = nullptr;      // kMaxPolygonVertices
  Eigen::Vector2d* polygon_tmp = nullptr;  // kMaxPolygonVertices + kMaxBoundVertices
  int* stack = nullptr;                    // 4 * kMaxPolygonVertices
  bool* keep = nullptr;                    // kMaxPolygonVertices
  HalfPlane* clip = nullptr;               // kMaxClipEdges
  int clip_count = 0;
};
[[nodiscard]] SectionScratch section_scratch(BalanceData& data);

// Plane basis orthogonal to w (the contract's tangent convention applied to w / |w|).
void plane_basis(const Eigen::Vector3d& w, Eigen::Vector3d* e1, Eigen::Vector3d* e2);

// Vertices of the CoM-bounds polytope (relative to the scaled problem's origin) into
// data.bound_vertices; returns the count, 0 if empty, -1 if unbounded or too many.
int com_bound_vertices(BalanceData& data);

// Cross-section of acceleration j clipped by the projection of the CoM bounds (the
// bound_count vertices bound_vertices, relative to the scaled problem's origin).
[[nodiscard]] SectionResult compute_cross_section(const ScaledProblem& sp,
                                                  const Eigen::Vector3d* bound_vertices,
                                                  int bound_count, SectionScratch& scratch, int j,
                                                  const Eigen::Vector3d& e1,
                                                  const Eigen::Vector3d& e2, double tolerance_m);

// The exact method's cross-sections as one job that two threads may share
// (section_thread.hpp): section j in plane_basis(w_j), its simplified polygon copied to
// polygons + j * kMaxPolygonVertices and its result to results[j]. Everything it reads is
// constant while the job runs.
struct SectionJob {
  const ScaledProblem* sp = nullptr;
  const Eigen::Vector3d* bound_vertices = nullptr;
  int bound_count = 0;
  double tolerance_m = 0.0;
  Eigen::Vector2d* polygons = nullptr;
  SectionResult* results = nullptr;
};
void run_section(const SectionJob& job, SectionScratch& scratch, int j);
// The basis run_section uses for acceleration j.
void section_basis(const ScaledProblem& sp, int j, Eigen::Vector3d* e1, Eigen::Vector3d* e2);

}  // namespace balance::detail
