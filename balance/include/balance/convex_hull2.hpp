#pragma once
// Convex hull of points in the plane (Andrew's monotone chain), over caller arrays: no
// allocation. Used by the region's cross-sections and by the firmware's region snapshots.
#include <Eigen/Core>

namespace balance {

// Counter-clockwise hull of points[0..count), points whose turn is <= eps (collinear ones, with
// eps = 0) dropped. `points` is sorted in place; the hull is written to `out` (capacity >=
// count + 1). Returns the hull size.
int convex_hull_2d(Eigen::Vector2d* points, int count, Eigen::Vector2d* out, double eps);

}  // namespace balance
