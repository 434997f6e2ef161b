#pragma once
// Shadow-vertex (parametric-cost) simplex: traces the exact boundary of the projection of an
// LP's feasible set onto two of its columns, with about one pivot per polygon vertex.
//
// The objective max cos(t) x_a + sin(t) x_b is rotated through a full turn. A basis stays
// optimal over an interval of t because the reduced costs are linear in (cos t, sin t); at the
// end of the interval the variable whose reduced cost changes sign enters the basis. The
// optimal vertices visited are the polygon's vertices, counter-clockwise.
#include <Eigen/Core>

#include "balance/lp_solver.hpp"

namespace balance {

struct ProjectionSweepInfo {
  LpStatus status = LpStatus::kNotSolved;  // kOptimal: the polygon is complete
  int pivots = 0;                          // all pivots, including the initial solve
  int vertex_count = 0;
  bool overflow = false;  // more vertices than max_vertices (status kCapacityExceeded)
};

// The LP must be built (lp_end called); its costs are overwritten. The projection must be
// bounded (kUnbounded otherwise). Vertices are written counter-clockwise, consecutive
// duplicates removed (collinear boundary points may remain).
[[nodiscard]] ProjectionSweepInfo lp_sweep_projection(LpWorkspace& ws, int col_a, int col_b,
                                                      Eigen::Vector2d* vertices, int max_vertices,
                                                      const LpSettings& settings = LpSettings{});

}  // namespace balance
