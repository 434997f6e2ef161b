// Debug validation of the 3D hull (tests): links, vertex stars, Euler, connectivity, exact local
// convexity and the stored points' containment.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hull_internal.hpp"

namespace balance {
namespace {

using hull_detail::edge_index;
using hull_detail::face_distance;
using hull_detail::face_orient;
using hull_detail::vertex;

constexpr HullStatus kBad = HullStatus::kNumericalFailure;

// Slot bookkeeping: alive count, free list. Writes the alive count.
bool slots_consistent(const ConvexHull3& h, int* alive_faces) {
  if (h.face_slots_used > h.max_faces || h.point_count > h.max_points) return false;
  int alive = 0;
  for (int f = 0; f < h.face_slots_used; ++f) alive += h.faces[f].alive ? 1 : 0;
  if (alive != h.alive_face_count || alive + h.free_count != h.face_slots_used) return false;
  for (int i = 0; i < h.free_count; ++i) {
    const int f = h.free_faces[i];
    if (f < 0 || f >= h.face_slots_used || h.faces[f].alive) return false;
  }
  *alive_faces = alive;
  return true;
}

// Each alive face: valid vertices, reciprocal neighbours, the neighbour's far vertex exactly
// not above it (local convexity), a unit normal and a finite offset.
bool faces_consistent(const ConvexHull3& h) {
  for (int f = 0; f < h.face_slots_used; ++f) {
    const HullFace& face = h.faces[f];
    if (!face.alive) continue;
    for (int i = 0; i < 3; ++i) {
      const int v = face.v[i];
      const int g = face.neighbor[i];
      if (v < 0 || v >= h.point_count || v == face.v[(i + 1) % 3] || g < 0 ||
          g >= h.face_slots_used || g == f || !h.faces[g].alive) {
        return false;
      }
      const HullFace& across = h.faces[g];
      const int j = edge_index(across, face.v[(i + 1) % 3], v);
      if (j < 0 || across.neighbor[j] != f) return false;
      // Exact local convexity: the far vertex of the neighbour is not above this face.
      if (hull_detail::orient(vertex(h, face, 0), vertex(h, face, 1), vertex(h, face, 2),
                              h.points[across.v[(j + 2) % 3]]) > 0.0) {
        return false;
      }
    }
    if (!std::isfinite(face.offset) || !(std::abs(face.normal.norm() - 1.0) <= 1e-9)) return false;
  }
  return true;
}

// Vertex stars: each a single cycle of all faces around the vertex; vertex_face consistent.
// Writes the number of vertices. Uses point_degree as scratch (restored to 0).
bool vertex_stars_consistent(const ConvexHull3& h, int* vertex_total) {
  // The scratch arrays are mutable workspace even for a const hull.
  int* degree = h.point_degree;
  for (int f = 0; f < h.face_slots_used; ++f) {
    if (!h.faces[f].alive) continue;
    for (int i = 0; i < 3; ++i) degree[h.faces[f].v[i]]++;
  }
  bool ok = true;
  int vertices = 0;
  for (int v = 0; v < h.point_count && ok; ++v) {
    const int vf = h.vertex_face[v];
    if (degree[v] == 0) {
      if (vf != -1) ok = false;
      continue;
    }
    ++vertices;
    if (vf < 0 || vf >= h.face_slots_used || !h.faces[vf].alive) {
      ok = false;
      break;
    }
    int t = vf, steps = 0;
    do {
      const HullFace& face = h.faces[t];
      int i = 0;
      while (i < 3 && face.v[i] != v) ++i;
      if (i == 3) {
        ok = false;
        break;
      }
      t = face.neighbor[i];
      ++steps;
    } while (t != vf && steps <= degree[v]);
    if (steps != degree[v]) ok = false;
  }
  std::fill(degree, degree + h.point_count, 0);
  *vertex_total = vertices;
  return ok;
}

// The alive faces form one connected surface. Uses face_mark and queue as scratch.
bool connected(const ConvexHull3& h, int alive) {
  std::uint32_t* seen = h.face_mark;  // stale marks may hold any value: clear first
  std::fill(seen, seen + h.face_slots_used, 0u);
  int* queue = h.queue;
  int first = 0;
  while (!h.faces[first].alive) ++first;
  int qn = 0;
  queue[qn++] = first;
  seen[first] = 1;
  for (int q = 0; q < qn; ++q) {
    for (int i = 0; i < 3; ++i) {
      const int g = h.faces[queue[q]].neighbor[i];
      if (seen[g] != 1) {
        seen[g] = 1;
        queue[qn++] = g;
      }
    }
  }
  for (int q = 0; q < qn; ++q) seen[queue[q]] = 0;
  return qn == alive;
}

// Accepted points are exactly inside; rejected ones were within eps when rejected and may
// drift a little beyond it near sharp vertices, hence 2 eps.
bool points_inside(const ConvexHull3& h) {
  const double rounding = 64.0 * hull_detail::kUnitRoundoff * h.extent;
  for (int f = 0; f < h.face_slots_used; ++f) {
    const HullFace& face = h.faces[f];
    if (!face.alive) continue;
    for (int v = 0; v < h.point_count; ++v) {
      const double d = face_distance(h, face, h.points[v]);
      if (d <= rounding) continue;
      if (face_orient(h, f, h.points[v]) <= 0.0) continue;
      if (h.vertex_face[v] >= 0 || d > 2.0 * h.eps + rounding) return false;
    }
  }
  return true;
}

}  // namespace

HullStatus hull_check(const ConvexHull3& h, bool check_points) {
  if (!h.built) return h.alive_face_count == 0 ? HullStatus::kOk : kBad;
  int alive = 0, vertices = 0;
  if (!slots_consistent(h, &alive) || !faces_consistent(h)) return kBad;
  if (!vertex_stars_consistent(h, &vertices) || vertices != h.vertex_count) return kBad;
  // Euler (closed, genus 0): V - E + F = 2 with E = 3F / 2.
  if (alive % 2 != 0 || vertices - 3 * alive / 2 + alive != 2) return kBad;
  if (!connected(h, alive)) return kBad;
  if (check_points && !points_inside(h)) return kBad;
  return HullStatus::kOk;
}

}  // namespace balance
