// The 3D hull's workspace (memsize / create over caller memory), its construction from a point
// set and the public queries. The insertion of a point is in hull_insertion.cpp, the exact
// predicates in hull_predicates.cpp, the planar facets in hull_facets.cpp, the validation in
// hull_check.cpp.
#include "balance/convex_hull3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>

#include "hull_internal.hpp"

namespace balance {
namespace {

using hull_detail::assign_conflict;
using hull_detail::compute_plane;
using hull_detail::edge_index;
using hull_detail::face_distance;
using hull_detail::finite;
using hull_detail::insert_point;
using hull_detail::orient;
using hull_detail::take_face_slot;
using hull_detail::triangle_normal;
using hull_detail::Vec3;
using hull_detail::vertex;

void link_neighbors(ConvexHull3& h, const int* faces, int count) {
  for (int x = 0; x < count; ++x) {
    HullFace& f = h.faces[faces[x]];
    for (int i = 0; i < 3; ++i) {
      const int a = f.v[i], b = f.v[(i + 1) % 3];
      for (int y = 0; y < count; ++y) {
        if (y != x && edge_index(h.faces[faces[y]], b, a) >= 0) f.neighbor[i] = faces[y];
      }
    }
  }
}

struct Carver {
  std::uintptr_t cursor;
  std::uintptr_t end;
  template <typename T>
  T* take(std::size_t count) {
    const std::uintptr_t start = (cursor + 63u) & ~static_cast<std::uintptr_t>(63u);
    cursor = start + count * sizeof(T);
    return reinterpret_cast<T*>(start);
  }
};

template <typename T>
void construct(T* p, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) new (p + i) T();
}

bool valid_capacity(const HullCapacity& c) {
  // Upper bound keeps every size computation far from int overflow.
  return c.max_points >= 4 && c.max_faces >= 4 && c.max_points <= (1 << 24) &&
         c.max_faces <= (1 << 24);
}

// The layout, shared by memsize and create.
std::uintptr_t lay_out(const HullCapacity& c, std::uintptr_t base, ConvexHull3* h) {
  const auto np = static_cast<std::size_t>(c.max_points);
  const auto nf = static_cast<std::size_t>(c.max_faces);
  Carver m{base, 0};
  ConvexHull3 tmp;
  ConvexHull3& o = h != nullptr ? *h : tmp;
  o.points = m.take<Vec3>(np);
  o.vertex_face = m.take<int>(np);
  o.faces = m.take<HullFace>(nf);
  o.free_faces = m.take<int>(nf);
  o.removed_faces = m.take<int>(nf);
  o.removed_face_data = m.take<HullFace>(nf);
  o.new_faces = m.take<int>(nf + 2);
  o.facet_of_face = m.take<int>(nf);
  o.facet_face_start = m.take<int>(nf + 1);
  o.facet_faces = m.take<int>(nf);
  o.facet_loop_start = m.take<int>(nf + 1);
  o.facet_loop = m.take<int>(3 * nf);
  o.facet_normal = m.take<Vec3>(nf);
  o.facet_offset = m.take<double>(nf);
  o.face_mark = m.take<std::uint32_t>(nf);
  o.point_mark = m.take<std::uint32_t>(np);
  o.queue = m.take<int>(3 * nf + 3);
  o.horizon_face = m.take<int>(nf + 2);
  o.horizon_edge = m.take<int>(nf + 2);
  o.horizon_order = m.take<int>(nf + 2);
  o.point_link = m.take<int>(np);
  o.point_degree = m.take<int>(np);
  o.face_key = m.take<double>(nf);
  o.conflict_face = m.take<int>(np);
  o.conflict_next = m.take<int>(np);
  o.conflict_head = m.take<int>(nf);
  o.conflict_gather = m.take<int>(np);
  return m.cursor;
}

// Four well-spread points, deterministic (first index wins ties): the minimum along the widest
// bounding-box axis, the farthest from it, the farthest from that line, the farthest from that
// plane. tv = (a, b, c, d) with d below the counter-clockwise base (a, b, c). False if the
// points lie within eps of a line or plane.
bool choose_tetrahedron(const Vec3* points, int count, const Vec3& box, double eps, int tv[4]) {
  int axis = 0;
  box.maxCoeff(&axis);
  int i0 = 0;
  for (int i = 1; i < count; ++i) {
    if (points[i][axis] < points[i0][axis]) i0 = i;
  }
  const Vec3 p0 = points[i0];
  int i1 = i0;
  double best = 0.0;
  for (int i = 0; i < count; ++i) {
    const double d = (points[i] - p0).squaredNorm();
    if (d > best) {
      best = d;
      i1 = i;
    }
  }
  if (!(std::sqrt(best) > eps)) return false;
  const Vec3 u = (points[i1] - p0).normalized();
  int i2 = i0;
  best = 0.0;
  for (int i = 0; i < count; ++i) {
    const double d = (points[i] - p0).cross(u).squaredNorm();
    if (d > best) {
      best = d;
      i2 = i;
    }
  }
  Vec3 n, base;
  if (!(std::sqrt(best) > eps) || !triangle_normal(p0, points[i1], points[i2], &n, &base)) {
    return false;
  }
  int i3 = i0;
  best = 0.0;
  for (int i = 0; i < count; ++i) {
    const double d = std::abs(n.dot(points[i] - base));
    if (d > best) {
      best = d;
      i3 = i;
    }
  }
  const double o = orient(p0, points[i1], points[i2], points[i3]);
  if (!(best > eps) || o == 0.0) return false;
  if (o > 0.0) std::swap(i1, i2);  // the fourth point must be below the base face
  tv[0] = i0;
  tv[1] = i1;
  tv[2] = i2;
  tv[3] = i3;
  return true;
}

// The hull of the tetrahedron tv (choose_tetrahedron), with empty conflict lists.
void build_tetrahedron(ConvexHull3& h, const int tv[4]) {
  // Base (a, b, c) seen from outside, d below it.
  const int a = tv[0], b = tv[1], c = tv[2], d = tv[3];
  const int faces[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
  int slots[4];
  for (int k = 0; k < 4; ++k) {
    slots[k] = take_face_slot(h);
    HullFace& f = h.faces[slots[k]];
    for (int i = 0; i < 3; ++i) f.v[i] = faces[k][i];
  }
  link_neighbors(h, slots, 4);
  for (int k = 0; k < 4; ++k) {
    compute_plane(h, h.faces[slots[k]], Vec3::UnitZ());
    for (int i = 0; i < 3; ++i) h.vertex_face[faces[k][i]] = slots[k];
  }
  h.alive_face_count = 4;
  h.vertex_count = 4;
  h.built = true;
  for (int k = 0; k < 4; ++k) h.new_faces[k] = slots[k];
  h.new_count = 4;
  h.removed_count = 0;
  h.last_point = std::max(std::max(a, b), std::max(c, d));
  for (int k = 0; k < 4; ++k) h.conflict_head[slots[k]] = -1;
}

}  // namespace

const char* to_string(HullStatus status) {
  switch (status) {
    case HullStatus::kOk:
      return "ok";
    case HullStatus::kInside:
      return "inside";
    case HullStatus::kDegenerate:
      return "degenerate";
    case HullStatus::kCapacityExceeded:
      return "capacity exceeded";
    case HullStatus::kInvalidInput:
      return "invalid input";
    case HullStatus::kNumericalFailure:
      return "numerical failure";
  }
  return "unknown";
}

std::size_t hull_memsize(const HullCapacity& capacity) {
  if (!valid_capacity(capacity)) return 0;
  // Worst-case alignment padding of the caller's pointer included.
  return static_cast<std::size_t>(lay_out(capacity, 0, nullptr)) + 64;
}

HullStatus hull_create(const HullCapacity& capacity, void* memory, std::size_t bytes,
                       ConvexHull3* hull) {
  if (hull == nullptr || memory == nullptr || !valid_capacity(capacity) ||
      bytes < hull_memsize(capacity)) {
    return HullStatus::kInvalidInput;
  }
  *hull = ConvexHull3{};
  ConvexHull3& h = *hull;
  h.max_points = capacity.max_points;
  h.max_faces = capacity.max_faces;
  lay_out(capacity, reinterpret_cast<std::uintptr_t>(memory), &h);
  const auto np = static_cast<std::size_t>(h.max_points);
  const auto nf = static_cast<std::size_t>(h.max_faces);
  construct(h.points, np);
  construct(h.faces, nf);
  construct(h.removed_face_data, nf);
  construct(h.facet_normal, nf);
  std::fill(h.face_mark, h.face_mark + nf, 0u);
  std::fill(h.point_mark, h.point_mark + np, 0u);
  std::fill(h.point_degree, h.point_degree + np, 0);
  std::fill(h.vertex_face, h.vertex_face + np, -1);
  hull_reset(h);
  return HullStatus::kOk;
}

void hull_reset(ConvexHull3& h) {
  for (int f = 0; f < h.face_slots_used; ++f) h.faces[f].alive = false;
  h.extent = 0.0;
  h.eps = 0.0;
  h.built = false;
  h.point_count = 0;
  h.vertex_count = 0;
  h.face_slots_used = 0;
  h.alive_face_count = 0;
  h.free_count = 0;
  h.last_point = -1;
  h.removed_count = 0;
  h.new_count = 0;
  h.facet_count = 0;
  h.horizon_count = 0;
}

HullStatus hull_init(ConvexHull3& h, const Vec3* points, int count, double relative_eps) {
  if (h.points == nullptr) return HullStatus::kInvalidInput;
  hull_reset(h);
  if (count < 0 || (points == nullptr && count > 0) || !std::isfinite(relative_eps) ||
      relative_eps < 0.0) {
    return HullStatus::kInvalidInput;
  }
  for (int i = 0; i < count; ++i) {
    if (!finite(points[i])) return HullStatus::kInvalidInput;
  }
  if (count > h.max_points) return HullStatus::kCapacityExceeded;
  if (count < 4) return HullStatus::kDegenerate;

  Vec3 lo = points[0], hi = points[0];
  for (int i = 0; i < count; ++i) {
    h.points[i] = points[i];
    h.vertex_face[i] = -1;
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  h.point_count = count;
  h.relative_eps = relative_eps;
  h.extent = (hi - lo).norm();
  h.eps = relative_eps * h.extent;
  int tv[4];
  if (!(h.extent > 0.0) || !choose_tetrahedron(points, count, hi - lo, h.eps, tv)) {
    hull_reset(h);
    return HullStatus::kDegenerate;
  }
  build_tetrahedron(h, tv);
  for (int i = 0; i < count; ++i) {
    if (i == tv[0] || i == tv[1] || i == tv[2] || i == tv[3]) continue;
    assign_conflict(h, i, h.new_faces, 4);
  }
  for (int i = 0; i < count; ++i) {
    if (i == tv[0] || i == tv[1] || i == tv[2] || i == tv[3]) continue;
    const HullStatus s = insert_point(h, h.points[i], i, -1, true);
    if (s != HullStatus::kOk && s != HullStatus::kInside) {
      hull_reset(h);
      return s;
    }
  }
  return HullStatus::kOk;
}

HullStatus hull_add_point(ConvexHull3& h, const Vec3& p, int hint_face, int* index) {
  if (!h.built) return HullStatus::kInvalidInput;
  if (!finite(p)) return HullStatus::kInvalidInput;
  const Vec3 point = p;  // p may alias storage the insertion writes
  const int idx = h.point_count < h.max_points ? h.point_count : -1;
  const HullStatus s = insert_point(h, point, idx, hint_face, false);
  if (s == HullStatus::kOk) {
    ++h.point_count;
    if (index != nullptr) *index = idx;
  }
  return s;
}

void hull_set_eps(ConvexHull3& h, double eps) {
  if (std::isfinite(eps) && eps >= 0.0) h.eps = eps;
}

double hull_face_distance(const ConvexHull3& h, int face, const Vec3& p) {
  return face_distance(h, h.faces[face], p);
}

bool hull_is_vertex(const ConvexHull3& h, int point) {
  return point >= 0 && point < h.point_count && h.vertex_face[point] >= 0;
}

double face_area(const ConvexHull3& h, int face) {
  const HullFace& f = h.faces[face];
  const Vec3& a = vertex(h, f, 0);
  return 0.5 * (vertex(h, f, 1) - a).cross(vertex(h, f, 2) - a).norm();
}

double hull_volume(const ConvexHull3& h) {
  if (!h.built) return 0.0;
  // Relative to a hull vertex: smaller terms than relative to the origin.
  int ref = -1;
  for (int f = 0; f < h.face_slots_used && ref < 0; ++f) {
    if (h.faces[f].alive) ref = h.faces[f].v[0];
  }
  if (ref < 0) return 0.0;
  const Vec3 r = h.points[ref];
  double six_volume = 0.0;
  for (int f = 0; f < h.face_slots_used; ++f) {
    const HullFace& face = h.faces[f];
    if (!face.alive) continue;
    const Vec3 a = vertex(h, face, 0) - r, b = vertex(h, face, 1) - r, c = vertex(h, face, 2) - r;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace balance
