// Dispatch and the static polygon; the 3D methods are in exact_region.cpp and
// projection_region.cpp.
#include "balance/balance_region.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>

#include "balance/workspace_memory.hpp"
#include "balance_data.hpp"
#include "cross_section.hpp"
#include "region_methods.hpp"

namespace balance {

// The workspace lives in the caller's memory and is never destroyed: dropping the memory is
// all it takes.
static_assert(std::is_trivially_destructible_v<BalanceData>);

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

namespace {

// Carves aligned pieces out of [cursor, ...): a counting pass (memsize) and the real one
// (create) run the same layout.
struct Carver {
  std::uintptr_t cursor;
  std::uintptr_t take(std::size_t bytes) {
    const std::uintptr_t start = align_workspace(cursor);
    cursor = start + bytes;
    return start;
  }
};

LpCapacity small_lp_capacity() {
  LpCapacity small;
  small.max_rows = 4 + kMaxComBoundRows;
  small.max_cols = kMaxRegionHalfspaces;
  small.max_nonzeros = 4 * kMaxRegionHalfspaces;
  return small;
}

constexpr HullCapacity kHullCapacity{kMaxHullPoints, 2 * kMaxHullPoints};

// Room for n T; with construct, the array of n value-initialised T there.
template <typename T>
T* carve_array(Carver& m, int n, bool construct) {
  const std::uintptr_t start = m.take(sizeof(T) * static_cast<std::size_t>(n));
  if (!construct) return nullptr;
  T* p = reinterpret_cast<T*>(start);
  for (int i = 0; i < n; ++i) new (p + i) T();
  return p;
}

// The one layout: the BalanceData object, the LP and hull workspaces, the scratch arrays.
// d == nullptr: count only. Returns false if an LP or hull workspace refuses its memory.
bool lay_out(Carver& m, BalanceData* d) {
  const bool construct = d != nullptr;
  struct LpPart {
    LpWorkspace* ws;
    LpCapacity capacity;
  };
  const LpPart lps[3] = {{construct ? &d->joint_lp : nullptr, detail::joint_lp_capacity()},
                         {construct ? &d->section_lp : nullptr, detail::section_lp_capacity()},
                         {construct ? &d->small_lp : nullptr, small_lp_capacity()}};
  bool ok = true;
  for (const LpPart& lp : lps) {
    const std::size_t bytes = lp_memsize(lp.capacity);
    const std::uintptr_t start = m.take(bytes);
    if (construct) {
      ok = ok &&
           lp_create(lp.capacity, reinterpret_cast<void*>(start), bytes, lp.ws) == LpStatus::kOk;
    }
  }
  for (int j = 0; j < kMaxAccelerations; ++j) {
    const LpCapacity capacity = detail::ray_lp_capacity();
    const std::size_t bytes = lp_memsize(capacity);
    const std::uintptr_t start = m.take(bytes);
    if (construct) {
      ok = ok && lp_create(capacity, reinterpret_cast<void*>(start), bytes, &d->ray_lp[j]) ==
                     LpStatus::kOk;
    }
  }
  ConvexHull3* hulls[3] = {construct ? &d->inner : nullptr, construct ? &d->outer : nullptr,
                           construct ? &d->cut : nullptr};
  for (ConvexHull3* hull : hulls) {
    const std::size_t bytes = hull_memsize(kHullCapacity);
    const std::uintptr_t start = m.take(bytes);
    if (construct) {
      ok = ok && hull_create(kHullCapacity, reinterpret_cast<void*>(start), bytes, hull) ==
                     HullStatus::kOk;
    }
  }
  auto carve = [&](auto BalanceData::*member, int n) {
    using T = std::remove_pointer_t<std::remove_reference_t<decltype(d->*member)>>;
    T* p = carve_array<T>(m, n, construct);
    if (construct) d->*member = p;
  };
  carve(&BalanceData::polygon, kMaxPolygonVertices);
  carve(&BalanceData::polygon_tmp, kMaxPolygonVertices + kMaxBoundVertices);
  carve(&BalanceData::section_polygons, kMaxAccelerations * kMaxPolygonVertices);
  carve(&BalanceData::stack, 4 * kMaxPolygonVertices);
  carve(&BalanceData::keep, kMaxPolygonVertices);
  carve(&BalanceData::bound_vertices, kMaxBoundVertices);
  carve(&BalanceData::planes, kMaxRegionHalfspaces);
  carve(&BalanceData::master_planes, kMaxRegionHalfspaces);
  carve(&BalanceData::block_hull, kMaxAccelerations * kMaxBlockHullVertices);
  carve(&BalanceData::dual_points, kMaxHullPoints);
  carve(&BalanceData::support_value, 2 * kMaxHullPoints);
  carve(&BalanceData::support_face, 2 * kMaxHullPoints);
  carve(&BalanceData::support_gen, 2 * kMaxHullPoints);
  carve(&BalanceData::support_inner_gen, 2 * kMaxHullPoints);
  carve(&BalanceData::int_scratch, 8 * kMaxHullPoints);
  carve(&BalanceData::vec_scratch, 2 * kMaxHullPoints);
  // The projection method's volume measure (projection_volume_measure.hpp).
  auto carve_volume = [&](auto detail::VolumeMeasureScratch::*member, int n) {
    using T = std::remove_pointer_t<std::remove_reference_t<decltype(d->volume.*member)>>;
    T* p = carve_array<T>(m, n, construct);
    if (construct) d->volume.*member = p;
  };
  constexpr int kFaces = kHullCapacity.max_faces;
  carve_volume(&detail::VolumeMeasureScratch::cut_volume, kFaces);
  carve_volume(&detail::VolumeMeasureScratch::cut_inner_gen, kFaces);
  carve_volume(&detail::VolumeMeasureScratch::face_mark, kFaces);
  carve_volume(&detail::VolumeMeasureScratch::point_mark, kHullCapacity.max_points);
  carve_volume(&detail::VolumeMeasureScratch::queue, kFaces);
  carve_volume(&detail::VolumeMeasureScratch::polygon, kFaces);
  carve_volume(&detail::VolumeMeasureScratch::clipped, kFaces + 1);
  if (construct) {
    d->volume.max_faces = kFaces;
    d->volume.max_points = kHullCapacity.max_points;
  }
  return ok;
}

}  // namespace

std::size_t balance_data_memsize() {
  Carver m{0};
  (void)m.take(sizeof(BalanceData));
  (void)lay_out(m, nullptr);
  return static_cast<std::size_t>(m.cursor) +
         kWorkspaceAlign;  // any alignment of the caller's pointer
}

// The memory is zeroed here so that every page is touched at configure time: otherwise the
// first compute_region() call pays the page faults (84 for the 17-point exact region, 254 for
// the projection method) and runs 30-50 % slower than the next ones.
BalanceData* balance_data_create(void* memory, std::size_t bytes) {
  if (memory == nullptr || bytes < balance_data_memsize()) return nullptr;
  std::memset(memory, 0, bytes);
  Carver m{reinterpret_cast<std::uintptr_t>(memory)};
  BalanceData* d = new (reinterpret_cast<void*>(m.take(sizeof(BalanceData)))) BalanceData;
  return lay_out(m, d) ? d : nullptr;
}

void BalanceDataDeleter::operator()(BalanceData* data) const {
  // make_balance_data() put the workspace at the start of its aligned block.
  free_workspace_memory(data);
}

BalanceDataPtr make_balance_data() {
  const std::size_t bytes = balance_data_memsize();
  void* memory = allocate_workspace_memory(bytes);
  if (memory == nullptr) return nullptr;
  BalanceData* d = balance_data_create(memory, bytes);
  if (d == nullptr) {
    free_workspace_memory(memory);
    return nullptr;
  }
  return BalanceDataPtr(d);  // d == memory: the block is aligned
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
  detail::SectionScratch scratch = detail::section_scratch(data);
  const detail::SectionResult s = detail::compute_cross_section(
      sp, data.bound_vertices, bound_count, scratch, 0, e1, e2, settings.tolerance_m);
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
