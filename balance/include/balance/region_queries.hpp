#pragma once
// Queries a controller needs in the loop: membership with a signed margin and the Chebyshev
// centre. Allocation-free; the margin is O(faces).
#include <Eigen/Core>

#include "balance/balance_region.hpp"
#include "balance/region.hpp"

namespace balance {

// min_k (b_k - a_k . c) over the unit-normal half-spaces (for a 2D region only c.x, c.y
// count). Inside: the distance to the nearest face plane, which is the distance to the
// boundary. Outside: minus the largest violation, a lower bound of the distance (negative).
// -infinity for a region without half-spaces (empty).
[[nodiscard]] double signed_margin_m(const Region& region, const Eigen::Vector3d& com_m);

[[nodiscard]] inline bool contains(const Region& region, const Eigen::Vector3d& com_m,
                                   double margin_m = 0.0) {
  return signed_margin_m(region, com_m) >= margin_m;
}

struct Ball {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

// Centre and radius of the largest ball (disc in 2D) inside the region, by an LP in the
// workspace. kEmpty for a region without half-spaces.
[[nodiscard]] RegionStatus chebyshev_center(const Region& region, BalanceData& data, Ball* ball);

}  // namespace balance
