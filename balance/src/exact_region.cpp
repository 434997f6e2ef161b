// Method 4 (exact): for acceleration a_j the moment equation involves c only through c x w_j,
// so the region for a_j is a prism along w_j over a polygon (its cross-section); the robust
// region is the intersection of the K prisms with the CoM bounds. Each cross-section is traced
// exactly by the shadow-vertex sweep and simplified from the inside to the tolerance, so the
// result is inside the true (linearised-cone) region and within the tolerance of it.
#include <Eigen/Geometry>
#include <cmath>

#include "cross_section.hpp"
#include "region_assembly.hpp"
#include "region_methods.hpp"

namespace balance::detail {

RegionStatus compute_exact_region(const RegionSettings& settings, BalanceData& data, Region& out) {
  const ScaledProblem& sp = data.scaled;
  const int bound_count = com_bound_vertices(data);
  if (bound_count == 0) return RegionStatus::kEmpty;
  if (bound_count < 0) return RegionStatus::kInvalidProblem;
  Halfspace3* planes = data.planes;
  int plane_count = 0;
  out.stats.max_support_gap_m = settings.tolerance_m;
  for (int j = 0; j < sp.accelerations; ++j) {
    Eigen::Vector3d e1, e2;
    if (sp.w[j].norm() < 1e-12) {
      e1 = Eigen::Vector3d::UnitX();
      e2 = Eigen::Vector3d::UnitY();
    } else {
      plane_basis(sp.w[j], &e1, &e2);
    }
    const SectionResult s =
        compute_cross_section(data, j, e1, e2, bound_count, settings.tolerance_m);
    out.stats.lp_solves += 1;
    out.stats.pivots += s.pivots;
    out.stats.iterations += s.exact_vertex_count;
    if (s.status != RegionStatus::kOk) return s.status;
    if (s.unconstrained) continue;
    const Eigen::Vector2d* poly = data.polygon;
    for (int k = 0; k < s.vertex_count; ++k) {
      const Eigen::Vector2d d = poly[(k + 1) % s.vertex_count] - poly[k];
      const Eigen::Vector2d n2 = Eigen::Vector2d(d.y(), -d.x()).normalized();
      if (plane_count >= kMaxRegionHalfspaces) return RegionStatus::kCapacityExceeded;
      planes[plane_count].normal = n2.x() * e1 + n2.y() * e2;
      planes[plane_count].offset = n2.dot(poly[k]);
      ++plane_count;
    }
  }
  for (const Halfspace3& b : sp.bounds) {
    if (plane_count >= kMaxRegionHalfspaces) return RegionStatus::kCapacityExceeded;
    planes[plane_count++] = b;
  }
  return intersect_halfspaces(planes, plane_count, sp.origin_m, data, out);
}

}  // namespace balance::detail
