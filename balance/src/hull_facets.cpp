// Planar facets of the 3D hull: coplanar triangles grown into simply connected facets from the
// largest remaining triangle, their boundary loops and supporting planes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hull_internal.hpp"

namespace balance {
namespace {

using hull_detail::Vec3;
using hull_detail::vertex;

// Distance from p to the segment ab.
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0.0 ? (p - a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Removes, in place, loop points within eps of the segment between their kept neighbours.
// Returns the new length (>= 3 unless the loop was shorter).
int drop_collinear_points(const ConvexHull3& h, int* loop, int n, double eps) {
  if (n <= 3) return n;
  // Start from the point farthest from its neighbours' chord: a corner for any convex polygon.
  int start = 0;
  double far = -1.0;
  for (int i = 0; i < n; ++i) {
    const double d = segment_distance(h.points[loop[i]], h.points[loop[(i + n - 1) % n]],
                                      h.points[loop[(i + 1) % n]]);
    if (d > far) {
      far = d;
      start = i;
    }
  }
  if (!(far > eps)) return n;  // nothing reliable to anchor on
  std::rotate(loop, loop + start, loop + n);
  // Greedy: point i is dropped if it and every point dropped since the last kept one lie within
  // eps of the segment (last kept, i + 1).
  int kept = 1;  // loop[0] kept
  int anchor = 0;
  for (int i = 1; i < n; ++i) {
    const int next = (i + 1) % n;
    bool drop = true;
    for (int j = anchor + 1; j <= i && drop; ++j) {
      drop =
          segment_distance(h.points[loop[j]], h.points[loop[anchor]], h.points[loop[next]]) <= eps;
    }
    if (!drop) {
      // In-place compaction: writes go to index kept - 1 <= i, so loop[anchor..n) still holds
      // the original points the next tests read.
      loop[kept++] = loop[i];
      anchor = i;
    }
  }
  return kept;
}

// Whether triangle g may join facet k grown from a seed with normal sn through sp.
bool joins_facet(const ConvexHull3& h, int k, int g, const Vec3& sn, const Vec3& sp,
                 double cos_tolerance) {
  const double eps = h.eps;
  if (h.facet_of_face[g] >= 0) return false;
  const HullFace& gf = h.faces[g];
  bool planar = true;
  for (int i = 0; i < 3 && planar; ++i) {
    planar = std::abs(sn.dot(h.points[gf.v[i]] - sp)) <= eps;
  }
  if (!planar) return false;
  if (gf.normal.dot(sn) < cos_tolerance) {
    // Thin triangles (height <= eps) have no meaningful normal at this resolution.
    double longest = 0.0;
    for (int i = 0; i < 3; ++i) {
      longest = std::max(longest, (vertex(h, gf, (i + 1) % 3) - vertex(h, gf, i)).norm());
    }
    if (!(2.0 * h.face_key[g] <= eps * longest)) return false;
  }
  int shared = 0;
  for (int i = 0; i < 3; ++i) shared += h.facet_of_face[gf.neighbor[i]] == k ? 1 : 0;
  if (shared == 3) return false;  // would close the surface
  if (shared == 1) {
    // The vertex opposite the shared edge must not already be on the boundary (pinch).
    int opposite = -1;
    for (int i = 0; i < 3; ++i) {
      if (h.facet_of_face[gf.neighbor[i]] == k) opposite = gf.v[(i + 2) % 3];
    }
    if (h.point_degree[opposite] != 0) return false;  // may become addable later
  }
  return true;
}

// Grows facet k as a disk from the seed triangle, appending its triangles to facet_faces from
// *face_out on. point_degree counts the facet's boundary edges at each point (0 or 2).
void grow_facet(ConvexHull3& h, int k, int seed, double cos_tolerance, int* face_out) {
  const HullFace& sf = h.faces[seed];
  const Vec3 sn = sf.normal;
  const Vec3 sp = h.points[sf.v[0]];
  h.facet_of_face[seed] = k;
  h.facet_faces[(*face_out)++] = seed;
  for (int i = 0; i < 3; ++i) h.point_degree[sf.v[i]] += 2;
  int qn = 0;
  for (int i = 0; i < 3; ++i) h.queue[qn++] = sf.neighbor[i];
  for (int q = 0; q < qn; ++q) {
    const int g = h.queue[q];
    if (!joins_facet(h, k, g, sn, sp, cos_tolerance)) continue;
    const HullFace& gf = h.faces[g];
    h.facet_of_face[g] = k;
    h.facet_faces[(*face_out)++] = g;
    for (int i = 0; i < 3; ++i) {
      const int a = gf.v[i], b = gf.v[(i + 1) % 3];
      const int delta = h.facet_of_face[gf.neighbor[i]] == k ? -1 : 1;
      h.point_degree[a] += delta;
      h.point_degree[b] += delta;
    }
    for (int i = 0; i < 3; ++i) {
      const int nb = gf.neighbor[i];
      if (h.facet_of_face[nb] < 0 && qn < 3 * h.max_faces + 3) h.queue[qn++] = nb;
    }
  }
}

// Boundary loop of facet k (triangles facet_faces[first, face_out)) into facet_loop from
// loop_out on: boundary edges linked by their start point. Also the facet's area vector.
// Returns the loop's length, or -1 if the boundary is not one simple loop.
int facet_boundary(ConvexHull3& h, int k, int first, int face_out, int loop_out,
                   Vec3* area_vector) {
  int boundary = 0, start_edge = -1;
  *area_vector = Vec3::Zero();
  for (int x = first; x < face_out; ++x) {
    const int f = h.facet_faces[x];
    const HullFace& face = h.faces[f];
    *area_vector += face.normal * h.face_key[f];
    for (int i = 0; i < 3; ++i) {
      if (h.facet_of_face[face.neighbor[i]] == k) continue;
      h.point_link[face.v[i]] = 3 * f + i;
      if (start_edge < 0) start_edge = 3 * f + i;
      ++boundary;
    }
  }
  int edge = start_edge;
  bool ok = boundary >= 3;
  for (int step = 0; step < boundary && ok; ++step) {
    const HullFace& face = h.faces[edge / 3];
    h.facet_loop[loop_out + step] = face.v[edge % 3];
    edge = h.point_link[face.v[(edge % 3 + 1) % 3]];
    ok = step + 1 == boundary ? edge == start_edge : edge != start_edge;
  }
  for (int x = first; x < face_out; ++x) {
    const HullFace& face = h.faces[h.facet_faces[x]];
    for (int i = 0; i < 3; ++i) h.point_degree[face.v[i]] = 0;
  }
  return ok ? boundary : -1;
}

// Seeds by decreasing area (ties: lower slot) into h.horizon_order, so each facet's plane comes
// from its best conditioned triangle. Returns the number of alive triangles.
int order_seeds(ConvexHull3& h) {
  int* order = h.horizon_order;
  int alive = 0;
  for (int f = 0; f < h.face_slots_used; ++f) {
    h.facet_of_face[f] = -1;
    if (!h.faces[f].alive) continue;
    h.face_key[f] = face_area(h, f);
    order[alive++] = f;
  }
  std::sort(order, order + alive, [&h](int x, int y) {
    return h.face_key[x] > h.face_key[y] || (h.face_key[x] == h.face_key[y] && x < y);
  });
  return alive;
}

}  // namespace

HullStatus hull_facets(ConvexHull3& h, double angle_tolerance, bool drop_collinear) {
  h.facet_count = 0;
  if (!h.built) return HullStatus::kInvalidInput;
  if (!std::isfinite(angle_tolerance) || angle_tolerance < 0.0) return HullStatus::kInvalidInput;
  const double cos_tolerance = std::cos(std::min(angle_tolerance, 3.14159265358979323846));
  const double eps = h.eps;

  const int alive = order_seeds(h);
  const int* order = h.horizon_order;
  int face_out = 0, loop_out = 0;
  for (int s = 0; s < alive; ++s) {
    const int seed = order[s];
    if (h.facet_of_face[seed] >= 0) continue;
    const int k = h.facet_count++;
    const int first = face_out;
    h.facet_face_start[k] = face_out;
    h.facet_loop_start[k] = loop_out;
    grow_facet(h, k, seed, cos_tolerance, &face_out);

    Vec3 area_vector;
    int n = facet_boundary(h, k, first, face_out, loop_out, &area_vector);
    if (n < 0) {
      h.facet_count = 0;
      return HullStatus::kNumericalFailure;
    }
    if (drop_collinear) n = drop_collinear_points(h, h.facet_loop + loop_out, n, eps);
    // Area-weighted mean normal, with the largest offset over the facet's vertices.
    const Vec3 normal = area_vector.norm() > 0.0 ? area_vector.normalized() : h.faces[seed].normal;
    double offset = -std::numeric_limits<double>::infinity();
    for (int x = first; x < face_out; ++x) {
      const HullFace& face = h.faces[h.facet_faces[x]];
      for (int i = 0; i < 3; ++i) offset = std::max(offset, normal.dot(vertex(h, face, i)));
    }
    h.facet_normal[k] = normal;
    h.facet_offset[k] = offset;
    loop_out += n;
  }
  h.facet_face_start[h.facet_count] = face_out;
  h.facet_loop_start[h.facet_count] = loop_out;
  return HullStatus::kOk;
}

}  // namespace balance
