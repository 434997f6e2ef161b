#pragma once
// Internals of the 3D hull shared by its translation units (not a public header): face helpers,
// marks and slots, and the insertion of one point that hull_init and hull_add_point share.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "balance/convex_hull3.hpp"
#include "hull_predicates.hpp"

namespace balance::hull_detail {

inline const Vec3& vertex(const ConvexHull3& h, const HullFace& f, int i) {
  return h.points[f.v[i]];
}

inline double face_orient(const ConvexHull3& h, int face, const Vec3& p) {
  const HullFace& f = h.faces[face];
  return orient(vertex(h, f, 0), vertex(h, f, 1), vertex(h, f, 2), p);
}

inline double face_distance(const ConvexHull3& h, const HullFace& f, const Vec3& p) {
  // Relative to a vertex, so far-from-origin data keeps its accuracy.
  return f.normal.dot(p - vertex(h, f, 0));
}

// Exact side of p w.r.t. a face (> 0 above, < 0 below, 0 on the plane). Face normals are
// accurate to ~5e-13 in direction (exact products for thin triangles), so the rounded distance
// decides whenever it exceeds 1e-11 |p - a|; otherwise the exact predicate does.
inline int face_side(const ConvexHull3& h, int face, const Vec3& p) {
  const HullFace& f = h.faces[face];
  const Vec3 w = p - vertex(h, f, 0);
  const double d = f.normal.dot(w);
  const double bound = 1e-11 * (std::abs(w.x()) + std::abs(w.y()) + std::abs(w.z()));
  if (d > bound) return 1;
  if (d < -bound) return -1;
  const double o = face_orient(h, face, p);
  return o > 0.0 ? 1 : (o < 0.0 ? -1 : 0);
}

// Marks: fresh values strictly above every value stored so far; 0 is never a live mark, so
// setting a mark to 0 is always safe.
inline std::uint32_t fresh_marks(ConvexHull3& h, std::uint32_t n) {
  if (h.stamp > std::numeric_limits<std::uint32_t>::max() - n - 1) {
    std::fill(h.face_mark, h.face_mark + h.max_faces, 0u);
    std::fill(h.point_mark, h.point_mark + h.max_points, 0u);
    h.stamp = 0;
  }
  const std::uint32_t first = h.stamp + 1;
  h.stamp += n;
  return first;
}

inline int take_face_slot(ConvexHull3& h) {
  int slot = 0;
  if (h.free_count > 0) {
    slot = h.free_faces[--h.free_count];
  } else {
    slot = h.face_slots_used++;
  }
  h.faces[slot].generation++;
  h.faces[slot].alive = true;
  return slot;
}

// i with (v[i], v[i + 1]) == (a, b), or -1.
inline int edge_index(const HullFace& f, int a, int b) {
  for (int i = 0; i < 3; ++i) {
    if (f.v[i] == a && f.v[(i + 1) % 3] == b) return i;
  }
  return -1;
}

inline bool finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

// Plane of a face from its vertices (triangle_normal); fallback normal if the triangle vanishes.
void compute_plane(const ConvexHull3& h, HullFace& f, const Vec3& fallback);

// Links pending point j to the face of `faces` it sees exactly with the largest distance, or
// marks it inside (-1).
void assign_conflict(ConvexHull3& h, int j, const int* faces, int count);

// Inserts p as point index idx (idx < 0: no room left, reported only if p is accepted).
// conflicts: hull_init mode, the conflict lists give the start face and are maintained.
HullStatus insert_point(ConvexHull3& h, const Vec3& p, int idx, int hint, bool conflicts);

}  // namespace balance::hull_detail
