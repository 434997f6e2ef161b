// The insertion of one point into the 3D hull: the face it starts from, the visible region, the
// horizon loop and the cone of new faces over it (with hull_init's conflict lists).
#include <cstdint>
#include <limits>

#include "hull_internal.hpp"

namespace balance::hull_detail {
namespace {

// Mark values of one insertion (fresh_marks).
struct InsertionMarks {
  std::uint32_t visible, hidden, horizon_point, interior_point;
};

// A face p is farther than eps outside of and exactly above, or -1 (p is inside).
int find_start_face(const ConvexHull3& h, const Vec3& p, int hint) {
  if (hint >= 0 && hint < h.face_slots_used && h.faces[hint].alive &&
      face_distance(h, h.faces[hint], p) > h.eps && face_side(h, hint, p) > 0) {
    return hint;
  }
  int start = -1;
  double best = h.eps;
  for (int f = 0; f < h.face_slots_used; ++f) {
    if (!h.faces[f].alive) continue;
    const double d = face_distance(h, h.faces[f], p);
    if (d > best) {
      best = d;
      start = f;
    }
  }
  if (start < 0) return -1;
  if (face_side(h, start, p) <= 0) {
    // Only a thin face's rounded plane can disagree with the exact predicate.
    start = -1;
    for (int f = 0; f < h.face_slots_used && start < 0; ++f) {
      if (h.faces[f].alive && face_distance(h, h.faces[f], p) > h.eps && face_side(h, f, p) > 0) {
        start = f;
      }
    }
  }
  return start;
}

// Visible region: the connected faces p is exactly above (a disk on an exactly convex hull),
// breadth first from start into h.queue. Returns their count.
int mark_visible_region(ConvexHull3& h, const Vec3& p, int start, const InsertionMarks& m) {
  int visible = 0;
  h.queue[visible++] = start;
  h.face_mark[start] = m.visible;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      const int g = f.neighbor[i];
      if (h.face_mark[g] == m.visible || h.face_mark[g] == m.hidden) continue;
      if (face_side(h, g, p) > 0) {
        h.face_mark[g] = m.visible;
        h.queue[visible++] = g;
      } else {
        h.face_mark[g] = m.hidden;
      }
    }
  }
  return visible;
}

// p within eps of a vertex of the visible region: a duplicate.
bool near_visible_vertex(const ConvexHull3& h, const Vec3& p, int visible) {
  const double eps2 = h.eps * h.eps;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      if ((vertex(h, f, i) - p).squaredNorm() <= eps2) return true;
    }
  }
  return false;
}

// Horizon edges (visible face, hidden neighbour), linked by their start point into one loop in
// h.horizon_order; marks the region's other vertices interior. kOk, or kNumericalFailure if the
// horizon is not one simple loop or the region not a disk (Euler).
HullStatus trace_horizon(ConvexHull3& h, int visible, const InsertionMarks& m, int* horizon,
                         int* interior_points) {
  const int horizon_capacity = h.max_faces + 2;
  int hc = 0;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      if (h.face_mark[f.neighbor[i]] == m.visible) continue;
      const int a = f.v[i];
      if (h.point_mark[a] == m.horizon_point || hc >= horizon_capacity) {
        return HullStatus::kNumericalFailure;  // horizon not a simple loop
      }
      h.point_mark[a] = m.horizon_point;
      h.point_link[a] = hc;
      h.horizon_face[hc] = q;  // index into queue (= removed_faces order)
      h.horizon_edge[hc] = i;
      ++hc;
    }
  }
  if (hc < 3) return HullStatus::kNumericalFailure;
  int e = 0;
  for (int k = 0; k < hc; ++k) {
    if (k > 0 && e == 0) return HullStatus::kNumericalFailure;  // several loops
    h.horizon_order[k] = e;
    const HullFace& f = h.faces[h.queue[h.horizon_face[e]]];
    const int b = f.v[(h.horizon_edge[e] + 1) % 3];
    if (h.point_mark[b] != m.horizon_point) return HullStatus::kNumericalFailure;
    e = h.point_link[b];
  }
  if (e != 0) return HullStatus::kNumericalFailure;
  int interior = 0;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      const int v = f.v[i];
      if (h.point_mark[v] != m.horizon_point && h.point_mark[v] != m.interior_point) {
        h.point_mark[v] = m.interior_point;
        ++interior;
      }
    }
  }
  // Euler on the disk: visible = hc + 2 * interior - 2.
  if (visible != hc + 2 * interior - 2) return HullStatus::kNumericalFailure;
  *horizon = hc;
  *interior_points = interior;
  return HullStatus::kOk;
}

// Pending points (above index idx: lower ones are done) of the faces about to go, into
// h.conflict_gather. Returns their count.
int gather_conflicts(ConvexHull3& h, int idx, int visible) {
  int gathered = 0;
  for (int q = 0; q < visible; ++q) {
    for (int j = h.conflict_head[h.queue[q]]; j >= 0; j = h.conflict_next[j]) {
      if (j > idx) h.conflict_gather[gathered++] = j;
    }
  }
  return gathered;
}

// Removes the visible faces (keeping a copy in removed_face_data) and their interior vertices.
void remove_visible_faces(ConvexHull3& h, int visible, int interior, const InsertionMarks& m) {
  h.removed_count = visible;
  for (int q = 0; q < visible; ++q) {
    const int f = h.queue[q];
    h.removed_faces[q] = f;
    h.removed_face_data[q] = h.faces[f];
    h.faces[f].alive = false;
  }
  // Pushed in reverse so that the cone reuses the removed slots in removal order.
  for (int q = visible - 1; q >= 0; --q) h.free_faces[h.free_count++] = h.queue[q];
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.removed_face_data[q];
    for (int i = 0; i < 3; ++i) {
      if (h.point_mark[f.v[i]] == m.interior_point) {
        h.point_mark[f.v[i]] = 0;
        h.vertex_face[f.v[i]] = -1;
      }
    }
  }
  h.vertex_count -= interior;
}

// The cone of new faces from the horizon loop (hc edges) to point idx, linked to each other
// and to the hidden faces across the horizon.
void build_cone(ConvexHull3& h, int idx, int hc) {
  for (int k = 0; k < hc; ++k) h.new_faces[k] = take_face_slot(h);
  for (int k = 0; k < hc; ++k) {
    const int edge = h.horizon_order[k];
    const HullFace& old = h.removed_face_data[h.horizon_face[edge]];
    const int i = h.horizon_edge[edge];
    const int a = old.v[i], b = old.v[(i + 1) % 3], g = old.neighbor[i];
    const int t = h.new_faces[k];
    HullFace& face = h.faces[t];
    face.v[0] = a;
    face.v[1] = b;
    face.v[2] = idx;
    face.neighbor[0] = g;
    face.neighbor[1] = h.new_faces[(k + 1) % hc];
    face.neighbor[2] = h.new_faces[(k + hc - 1) % hc];
    HullFace& across = h.faces[g];
    const int j = edge_index(across, b, a);
    across.neighbor[j] = t;
    compute_plane(h, face, across.normal);
    h.vertex_face[a] = t;
  }
  h.vertex_face[idx] = h.new_faces[0];
  h.vertex_count += 1;
  h.new_count = hc;
  h.last_point = idx;
}

}  // namespace

void compute_plane(const ConvexHull3& h, HullFace& f, const Vec3& fallback) {
  Vec3 n, base;
  if (triangle_normal(vertex(h, f, 0), vertex(h, f, 1), vertex(h, f, 2), &n, &base)) {
    f.normal = n;
    f.offset = n.dot(base);
  } else {
    f.normal = fallback;
    f.offset = fallback.dot(vertex(h, f, 0));
  }
}

void assign_conflict(ConvexHull3& h, int j, const int* faces, int count) {
  const Vec3& p = h.points[j];
  int face = -1;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const int t = faces[k];
    const double d = face_distance(h, h.faces[t], p);
    if (d > best && face_side(h, t, p) > 0) {
      best = d;
      face = t;
    }
  }
  h.conflict_face[j] = face;
  if (face >= 0) {
    h.conflict_next[j] = h.conflict_head[face];
    h.conflict_head[face] = j;
  }
}

HullStatus insert_point(ConvexHull3& h, const Vec3& p, int idx, int hint, bool conflicts) {
  if (conflicts) {
    // A point that sees no face exactly is inside for good (the hull only grows).
    const int cf = h.conflict_face[idx];
    if (cf < 0) return HullStatus::kInside;
    hint = cf;
  }
  const int start = find_start_face(h, p, hint);
  if (start < 0) return HullStatus::kInside;

  const std::uint32_t mark = fresh_marks(h, 4);
  const InsertionMarks marks{mark, mark + 1, mark + 2, mark + 3};
  const int visible = mark_visible_region(h, p, start, marks);
  if (near_visible_vertex(h, p, visible)) return HullStatus::kInside;
  int hc = 0, interior = 0;
  const HullStatus horizon = trace_horizon(h, visible, marks, &hc, &interior);
  if (horizon != HullStatus::kOk) return horizon;
  if (idx < 0 || h.alive_face_count - visible + hc > h.max_faces) {
    return HullStatus::kCapacityExceeded;
  }
  // Pending points of the faces about to go: redistributed over the cone below.
  const int gathered = conflicts ? gather_conflicts(h, idx, visible) : 0;

  // Commit: remove the visible faces, build the cone over the horizon.
  h.points[idx] = p;
  remove_visible_faces(h, visible, interior, marks);
  build_cone(h, idx, hc);
  h.alive_face_count += hc - visible;
  if (conflicts) {
    // A pending point that saw a removed face and is still outside sees a new face.
    for (int k = 0; k < hc; ++k) h.conflict_head[h.new_faces[k]] = -1;
    for (int g = 0; g < gathered; ++g) assign_conflict(h, h.conflict_gather[g], h.new_faces, hc);
  }
  return HullStatus::kOk;
}

}  // namespace balance::hull_detail
