// Dispatch and the static polygon; the 3D methods are in exact_region.cpp and
// projection_region.cpp.
#include "balance/balance_region.hpp"

#include <cmath>
#include <new>

#include "balance_data.hpp"
#include "cross_section.hpp"
#include "region_methods.hpp"

namespace balance {

const char* to_string(RegionMethod method) {
  switch (method) {
    case RegionMethod::kStaticPolygon:
      return "static";
    case RegionMethod::kProjection:
      return "projection";
    case RegionMethod::kExact:
      return "exact";
  }
  return "unknown";
}

const char* to_string(RegionStatus status) {
  switch (status) {
    case RegionStatus::kOk:
      return "ok";
    case RegionStatus::kInvalidProblem:
      return "invalid problem";
    case RegionStatus::kEmpty:
      return "empty: no CoM position is in equilibrium";
    case RegionStatus::kNoInterior:
      return "flat region without interior";
    case RegionStatus::kIterationLimit:
      return "iteration limit";
    case RegionStatus::kSolverFailure:
      return "solver failure";
    case RegionStatus::kCapacityExceeded:
      return "capacity exceeded";
  }
  return "unknown";
}

// The workspaces are zeroed here so that every page is touched at configure time: otherwise
// the first compute_region() call pays the page faults (84 for the 17-point exact region,
// 254 for the projection method) and runs 30-50 % slower than the next ones.
bool OwnedLp::create(const LpCapacity& capacity) {
  const std::size_t bytes = lp_memsize(capacity);
  memory.reset(new (std::nothrow) std::byte[bytes]());
  return memory != nullptr && lp_create(capacity, memory.get(), bytes, &ws) == LpStatus::kOk;
}

bool OwnedHull::create(const HullCapacity& capacity) {
  const std::size_t bytes = hull_memsize(capacity);
  memory.reset(new (std::nothrow) std::byte[bytes]());
  return memory != nullptr && hull_create(capacity, memory.get(), bytes, &hull) == HullStatus::kOk;
}

namespace {
template <typename T>
bool make_array(std::unique_ptr<T[]>& p, int n) {
  p.reset(new (std::nothrow) T[static_cast<std::size_t>(n)]());  // value-initialised
  return p != nullptr;
}
}  // namespace

void BalanceDataDeleter::operator()(BalanceData* data) const { delete data; }

BalanceDataPtr make_balance_data() {
  BalanceDataPtr d(new (std::nothrow) BalanceData);
  if (!d) return nullptr;
  LpCapacity small;
  small.max_rows = 4 + kMaxComBoundRows;
  small.max_cols = kMaxRegionHalfspaces;
  small.max_nonzeros = 4 * kMaxRegionHalfspaces;
  HullCapacity inner{kMaxHullPoints, 2 * kMaxHullPoints};
  bool ok = d->joint_lp.create(detail::joint_lp_capacity()) &&
            d->section_lp.create(detail::section_lp_capacity()) && d->small_lp.create(small) &&
            d->inner.create(inner) && d->outer.create(inner) && d->cut.create(inner);
  ok = ok && make_array(d->polygon, kMaxPolygonVertices) &&
       make_array(d->polygon_tmp, kMaxPolygonVertices + kMaxBoundVertices) &&
       make_array(d->stack, 4 * kMaxPolygonVertices) && make_array(d->keep, kMaxPolygonVertices) &&
       make_array(d->bound_vertices, kMaxBoundVertices) &&
       make_array(d->planes, kMaxRegionHalfspaces) && make_array(d->dual_points, kMaxHullPoints) &&
       make_array(d->support_value, 2 * kMaxHullPoints) &&
       make_array(d->support_face, 2 * kMaxHullPoints) &&
       make_array(d->support_gen, 2 * kMaxHullPoints) &&
       make_array(d->support_inner_gen, 2 * kMaxHullPoints) &&
       make_array(d->int_scratch, 8 * kMaxHullPoints) &&
       make_array(d->vec_scratch, 2 * kMaxHullPoints) &&
       d->volume.create(inner.max_faces, inner.max_points);
  if (!ok) return nullptr;
  return d;
}

ProblemCheck check_region_inputs(const BalanceProblem& problem, RegionMethod method) {
  ProblemCheck check = check_problem(problem);
  if (!check.ok()) return check;
  if (method == RegionMethod::kStaticPolygon) {
    const Eigen::Vector3d& g = problem.gravity_mps2;
    if (std::fabs(g.x()) > 1e-12 * g.norm() || std::fabs(g.y()) > 1e-12 * g.norm() || g.z() >= 0.0)
      return ProblemCheck{ProblemError::kGravityNotVertical, -1};
  }
  return check;
}

namespace {

RegionStatus compute_static_polygon(const RegionSettings& settings, BalanceData& data,
                                    Region& out) {
  const detail::ScaledProblem& sp = data.scaled;
  const int bound_count = detail::com_bound_vertices(data);
  if (bound_count == 0) return RegionStatus::kEmpty;
  if (bound_count < 0) return RegionStatus::kInvalidProblem;
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY();
  const detail::SectionResult s =
      detail::compute_cross_section(data, 0, e1, e2, bound_count, settings.tolerance_m);
  out.stats.lp_solves = 1;
  out.stats.pivots = s.pivots;
  out.stats.iterations = s.exact_vertex_count;
  out.stats.max_support_gap_m = settings.tolerance_m;
  if (s.status != RegionStatus::kOk) return s.status;
  const Eigen::Vector2d origin(sp.origin_m.x(), sp.origin_m.y());
  for (int k = 0; k < s.vertex_count; ++k) {
    const Eigen::Vector2d v = data.polygon[k] + origin;
    if (!out.vertices.push_back(Eigen::Vector3d(v.x(), v.y(), 0.0)))
      return RegionStatus::kCapacityExceeded;
  }
  for (int k = 0; k < s.vertex_count; ++k) {
    const Eigen::Vector3d& a = out.vertices[k];
    const Eigen::Vector3d& b = out.vertices[(k + 1) % s.vertex_count];
    const Eigen::Vector3d d = b - a;
    Halfspace3 h;
    h.normal = Eigen::Vector3d(d.y(), -d.x(), 0.0).normalized();
    h.offset = h.normal.dot(a);
    if (!out.halfspaces.push_back(h)) return RegionStatus::kCapacityExceeded;
  }
  return RegionStatus::kOk;
}

}  // namespace

RegionStatus compute_region(const BalanceProblem& problem, RegionMethod method,
                            const RegionSettings& settings, BalanceData& data, Region& out) {
  out.vertices.clear();
  out.halfspaces.clear();
  out.face_start.clear();
  out.face_indices.clear();
  out.stats = RegionStats{};
  out.stats.method = method;
  out.dimension = method == RegionMethod::kStaticPolygon ? 2 : 3;
  RegionStatus status = RegionStatus::kOk;
  if (!check_region_inputs(problem, method).ok() || !std::isfinite(settings.tolerance_m) ||
      settings.tolerance_m < 0.0 || settings.max_iterations < 0) {
    status = RegionStatus::kInvalidProblem;
  } else {
    detail::scale_problem(problem, method == RegionMethod::kStaticPolygon, &data.scaled);
    switch (method) {
      case RegionMethod::kStaticPolygon:
        status = compute_static_polygon(settings, data, out);
        break;
      case RegionMethod::kExact:
        status = detail::compute_exact_region(settings, data, out);
        break;
      case RegionMethod::kProjection:
        status = detail::compute_projection_region(settings, data, out);
        break;
    }
  }
  if (status != RegionStatus::kOk && status != RegionStatus::kIterationLimit) {
    out.vertices.clear();
    out.halfspaces.clear();
    out.face_start.clear();
    out.face_indices.clear();
  }
  out.status = status;
  return status;
}

}  // namespace balance
