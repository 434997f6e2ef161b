#pragma once
// Turns hulls into Region's V- and H-representations.
#include <Eigen/Core>

#include "balance/convex_hull3.hpp"
#include "balance/region.hpp"
#include "balance_data.hpp"

namespace balance::detail {

// Region = convex hull of hull.points (a primal hull), translated by `shift`.
[[nodiscard]] RegionStatus region_from_primal_hull(ConvexHull3& hull, const Eigen::Vector3d& shift,
                                                   BalanceData& data, Region& out);

// Region = {c : planes[k].normal . c <= planes[k].offset} (translated by `shift`): the
// Chebyshev centre gives an interior point x0, each plane becomes the dual point
// n / (h - n . x0), and the dual hull's facets are the region's vertices, its vertices the
// region's faces (redundant planes fall inside the dual hull).
[[nodiscard]] RegionStatus intersect_halfspaces(const Halfspace3* planes, int count,
                                                const Eigen::Vector3d& shift, BalanceData& data,
                                                Region& out);

// Largest ball {|c - center| <= radius} inside the half-spaces, by the 4-row dual LP
// min h.y s.t. sum y_k n_k = 0, sum y_k |n_k| = 1, y >= 0 (its row duals are the centre and
// radius). kEmpty if the radius is negative.
[[nodiscard]] RegionStatus chebyshev_ball(const Halfspace3* planes, int count, LpWorkspace& ws,
                                          Eigen::Vector3d* center, double* radius);

}  // namespace balance::detail
