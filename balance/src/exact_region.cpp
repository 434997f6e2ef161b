// Method 4 (exact): for acceleration a_j the moment equation involves c only through c x w_j,
// so the region for a_j is a prism along w_j over a polygon (its cross-section); the robust
// region is the intersection of the K prisms with the CoM bounds. Each cross-section is traced
// exactly by the shadow-vertex sweep and simplified from the inside to the tolerance, so the
// result is inside the true (linearised-cone) region and within the tolerance of it.
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>

#include "balance/section_thread.hpp"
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
  // The sections, on this thread or shared with the attached section thread, are merged below
  // in acceleration order either way (the same bits).
  SectionResult results[kMaxAccelerations];
  const SectionJob job{
      &sp, data.bound_vertices, bound_count, settings.tolerance_m, data.section_polygons, results};
  SectionScratch scratch = section_scratch(data);
  const bool shared = data.section_thread != nullptr && sp.accelerations > 1;
  if (shared) data.section_thread->run_job(job, sp.accelerations, scratch);
  for (int j = 0; j < sp.accelerations; ++j) {
    if (!shared) run_section(job, scratch, j);
    const SectionResult& s = results[j];
    out.stats.lp_solves += 1;
    out.stats.pivots += s.pivots;
    out.stats.iterations += s.exact_vertex_count;
    if (s.status != RegionStatus::kOk) return s.status;
    if (s.unconstrained) continue;
    Eigen::Vector3d e1, e2;
    section_basis(sp, j, &e1, &e2);
    const Eigen::Vector2d* poly =
        data.section_polygons + static_cast<std::ptrdiff_t>(j) * kMaxPolygonVertices;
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
