#include "cross_section.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>

#include "balance/lp_projection_sweep.hpp"
#include "polygon2.hpp"

namespace balance::detail {

void plane_basis(const Eigen::Vector3d& w, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d u = w.normalized();
  *e1 = default_tangent(u);
  *e2 = u.cross(*e1);
}

int com_bound_vertices(BalanceData& data) {
  const ScaledProblem& sp = data.scaled;
  // Bounded iff max and min of every coordinate are finite: an unbounded polytope has a
  // recession direction d != 0, and the coordinate where d is non-zero is then unbounded.
  LpWorkspace& ws = data.small_lp;
  const int m = sp.bounds.size();
  if (lp_begin(ws, m, 3) != LpStatus::kOk) return -1;
  for (int a = 0; a < 3; ++a) {
    int rows[kMaxComBoundRows];
    double vals[kMaxComBoundRows];
    int c = 0;
    for (int k = 0; k < m; ++k) {
      if (sp.bounds[k].normal[a] == 0.0) continue;
      rows[c] = k;
      vals[c++] = sp.bounds[k].normal[a];
    }
    if (lp_add_column(ws, -kLpInfinity, kLpInfinity, 0.0, c, rows, vals) != LpStatus::kOk)
      return -1;
  }
  for (int k = 0; k < m; ++k)
    if (lp_set_row_bounds(ws, k, -kLpInfinity, sp.bounds[k].offset) != LpStatus::kOk) return -1;
  if (lp_end(ws) != LpStatus::kOk) return -1;
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 3; ++b) (void)lp_set_cost(ws, b, 0.0);
    (void)lp_set_cost(ws, a / 2, (a % 2 == 0) ? 1.0 : -1.0);
    const LpInfo info = lp_solve(ws);
    if (info.status == LpStatus::kInfeasible) return 0;
    if (info.status != LpStatus::kOptimal) return -1;
  }
  return bounds_polytope_vertices(sp.bounds.data(), m, data.bound_vertices, kMaxBoundVertices,
                                  1e-9);
}

namespace {

// Half-planes of the projection of the bounds polytope on (e1, e2).
bool build_clip(const Eigen::Vector3d* bound_vertices, int bound_count, SectionScratch& scratch,
                const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Eigen::Vector2d* pts = scratch.polygon_tmp;
  Eigen::Vector2d* hull = scratch.polygon;
  for (int k = 0; k < bound_count; ++k)
    pts[k] = Eigen::Vector2d(e1.dot(bound_vertices[k]), e2.dot(bound_vertices[k]));
  const int h = convex_hull_2d(pts, bound_count, hull, 1e-12);
  if (h < 3 || h > kMaxClipEdges) return false;
  scratch.clip_count = 0;
  for (int k = 0; k < h; ++k) {
    const Eigen::Vector2d d = hull[(k + 1) % h] - hull[k];
    const Eigen::Vector2d n = Eigen::Vector2d(d.y(), -d.x()).normalized();
    scratch.clip[scratch.clip_count++] = HalfPlane{n, n.dot(hull[k])};
  }
  return true;
}

}  // namespace

SectionScratch section_scratch(BalanceData& data) {
  SectionScratch s;
  s.lp = &data.section_lp;
  s.polygon = data.polygon;
  s.polygon_tmp = data.polygon_tmp;
  s.stack = data.stack;
  s.keep = data.keep;
  s.clip = data.clip;
  return s;
}

SectionResult compute_cross_section(const ScaledProblem& sp, const Eigen::Vector3d* bound_vertices,
                                    int bound_count, SectionScratch& scratch, int j,
                                    const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                    double tolerance_m) {
  SectionResult out;
  if (!build_clip(bound_vertices, bound_count, scratch, e1, e2)) {
    out.status = RegionStatus::kNoInterior;  // the CoM bounds are flat along this projection
    return out;
  }
  LpWorkspace& ws = *scratch.lp;
  int p_col = 0;
  const LpStatus built =
      build_section_lp(sp, j, e1, e2, scratch.clip, scratch.clip_count, ws, &p_col);
  if (built != LpStatus::kOk) {
    out.status = built == LpStatus::kCapacityExceeded ? RegionStatus::kCapacityExceeded
                                                      : RegionStatus::kSolverFailure;
    return out;
  }
  if (sp.w[j].norm() < 1e-12) {
    // Free fall: the moment equation does not involve c; only feasibility matters.
    const LpInfo info = lp_solve(ws);
    out.pivots = info.iterations;
    if (info.status == LpStatus::kOptimal)
      out.unconstrained = true;
    else
      out.status = info.status == LpStatus::kInfeasible ? RegionStatus::kEmpty
                                                        : RegionStatus::kSolverFailure;
    return out;
  }
  const ProjectionSweepInfo sweep =
      lp_sweep_projection(ws, p_col, p_col + 1, scratch.polygon, kMaxPolygonVertices);
  out.pivots = sweep.pivots;
  if (sweep.status != LpStatus::kOptimal) {
    switch (sweep.status) {
      case LpStatus::kInfeasible:
        out.status = RegionStatus::kEmpty;
        break;
      case LpStatus::kCapacityExceeded:
        out.status = RegionStatus::kCapacityExceeded;
        break;
      case LpStatus::kIterationLimit:
        out.status = RegionStatus::kIterationLimit;
        break;
      default:
        out.status = RegionStatus::kSolverFailure;
        break;
    }
    return out;
  }
  // Every swept point is an optimum for some direction, so it lies on the polygon's boundary:
  // their convex hull is the polygon. Taking it makes the result immune to the sweep revisiting
  // part of the first edge near the end of the turn (its normal is within rounding of t = 0).
  Eigen::Vector2d* poly = scratch.polygon;
  Eigen::Vector2d* tmp = scratch.polygon_tmp;
  for (int k = 0; k < sweep.vertex_count; ++k) tmp[k] = poly[k];
  int n = convex_hull_2d(tmp, sweep.vertex_count, poly, 0.0);
  n = remove_collinear(poly, n, 1e-10);
  out.exact_vertex_count = n;
  if (n < 3 || polygon_area(poly, n) <= 1e-12) {
    out.status = RegionStatus::kNoInterior;
    return out;
  }
  n = simplify_convex_polygon(poly, n, tolerance_m, scratch.stack, scratch.keep);
  out.vertex_count = n;
  return out;
}

void section_basis(const ScaledProblem& sp, int j, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  if (sp.w[j].norm() < 1e-12) {
    *e1 = Eigen::Vector3d::UnitX();
    *e2 = Eigen::Vector3d::UnitY();
  } else {
    plane_basis(sp.w[j], e1, e2);
  }
}

void run_section(const SectionJob& job, SectionScratch& scratch, int j) {
  Eigen::Vector3d e1, e2;
  section_basis(*job.sp, j, &e1, &e2);
  const SectionResult r = compute_cross_section(*job.sp, job.bound_vertices, job.bound_count,
                                                scratch, j, e1, e2, job.tolerance_m);
  Eigen::Vector2d* out = job.polygons + static_cast<std::ptrdiff_t>(j) * kMaxPolygonVertices;
  for (int k = 0; k < r.vertex_count; ++k) out[k] = scratch.polygon[k];
  job.results[j] = r;
}

}  // namespace balance::detail
