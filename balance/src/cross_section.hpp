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
  int vertex_count = 0;        // simplified polygon in data.polygon (CCW, p coordinates)
  int exact_vertex_count = 0;
  int pivots = 0;
};

// Plane basis orthogonal to w (the contract's tangent convention applied to w / |w|).
void plane_basis(const Eigen::Vector3d& w, Eigen::Vector3d* e1, Eigen::Vector3d* e2);

// Vertices of the CoM-bounds polytope (relative to the scaled problem's origin) into
// data.bound_vertices; returns the count, 0 if empty, -1 if unbounded or too many.
int com_bound_vertices(BalanceData& data);

// Cross-section of acceleration j clipped by the projection of the CoM bounds
// (bound_count vertices already in data.bound_vertices).
[[nodiscard]] SectionResult compute_cross_section(BalanceData& data, int j,
                                                  const Eigen::Vector3d& e1,
                                                  const Eigen::Vector3d& e2, int bound_count,
                                                  double tolerance_m);

}  // namespace balance::detail
