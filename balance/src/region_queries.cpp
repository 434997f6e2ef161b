#include "balance/region_queries.hpp"

#include <cmath>

#include "balance_data.hpp"
#include "region_assembly.hpp"

namespace balance {

double signed_margin_m(const Region& region, const Eigen::Vector3d& com_m) {
  Eigen::Vector3d c = com_m;
  if (region.dimension == 2) c.z() = 0.0;
  double margin = kInfinity;
  for (const Halfspace3& h : region.halfspaces)
    margin = std::fmin(margin, h.offset - h.normal.dot(c));
  return region.halfspaces.empty() ? -kInfinity : margin;
}

RegionStatus chebyshev_center(const Region& region, BalanceData& data, Ball* ball) {
  if (region.halfspaces.empty()) return RegionStatus::kEmpty;
  Eigen::Vector3d center;
  double radius = 0.0;
  const RegionStatus st = detail::chebyshev_ball(region.halfspaces.data(), region.halfspaces.size(),
                                                 data.small_lp, &center, &radius);
  if (st != RegionStatus::kOk) return st;
  if (region.dimension == 2) center.z() = 0.0;
  ball->center_m = center;
  ball->radius_m = radius;
  return RegionStatus::kOk;
}

}  // namespace balance
