#pragma once
// Small 2D convex-polygon tools over caller arrays (no allocation).
#include <Eigen/Core>

#include "balance/convex_hull2.hpp"
#include "balance/fixed_vector.hpp"
#include "balance/problem.hpp"

namespace balance::detail {

using balance::convex_hull_2d;  // public: balance/convex_hull2.hpp

// Signed area (positive for counter-clockwise).
double polygon_area(const Eigen::Vector2d* v, int count);

// Removes consecutive duplicates and vertices on the segment joining their neighbours
// (within eps). Returns the new count.
int remove_collinear(Eigen::Vector2d* v, int count, double eps);

// Inner simplification of a convex CCW polygon: keeps a subset of the vertices such that
// every removed vertex is within tolerance of the kept polygon (Douglas-Peucker on the closed
// chain, with an explicit stack). The result is inside the input. keep is scratch (count).
int simplify_convex_polygon(Eigen::Vector2d* v, int count, double tolerance, int* stack,
                            bool* keep);

// Vertices of the polytope {c : n_k . c <= h_k} by brute force over plane triples (for the
// small CoM-bounds polytope, at most kMaxComBoundRows planes). Returns the count; duplicates
// within eps merged.
int bounds_polytope_vertices(const Halfspace3* planes, int count, Eigen::Vector3d* out,
                             int capacity, double eps);

}  // namespace balance::detail
