#include "projection_volume_measure.hpp"

#include <cmath>

namespace balance::detail {
namespace {

Eigen::Vector3d primal_vertex(const HullFace& dual_face, const Eigen::Vector3d& x_in) {
  return x_in + dual_face.normal / dual_face.offset;
}

std::uint32_t next_stamp(VolumeMeasureScratch& s) {
  if (++s.stamp == 0) {  // wrapped: clear the marks once
    for (int f = 0; f < s.max_faces; ++f) s.face_mark[f] = 0;
    for (int p = 0; p < s.max_points; ++p) s.point_mark[p] = 0;
    s.stamp = 1;
  }
  return s.stamp;
}

// The primal facet of dual vertex p as its ring of primal vertices (in order); returns the count.
int facet_polygon(const ConvexHull3& outer, int p, const Eigen::Vector3d& x_in,
                  VolumeMeasureScratch& s) {
  const int first = outer.vertex_face[p];
  int f = first, n = 0;
  do {
    const HullFace& face = outer.faces[f];
    int i = 0;
    while (i < 3 && face.v[i] != p) ++i;
    if (i == 3 || n >= s.max_faces) return 0;  // broken ring: cannot happen on a valid hull
    s.polygon[n++] = primal_vertex(face, x_in);
    f = face.neighbor[i];  // across the edge (p, v[i + 1]): the next face around p
  } while (f != first && f >= 0);
  return n;
}

Eigen::Vector3d area_vector(const Eigen::Vector3d* q, int n) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int k = 1; k + 1 < n; ++k) a += (q[k] - q[0]).cross(q[k + 1] - q[0]);
  return 0.5 * a;
}

}  // namespace

double outer_polytope_volume(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                             VolumeMeasureScratch& s) {
  // Pyramids from x_in over each facet: (1/3) area x (h - a . x_in) = (1/3) area / |p|.
  double volume = 0.0;
  for (int p = 0; p < outer.point_count; ++p) {
    if (outer.vertex_face[p] < 0) continue;
    const int n = facet_polygon(outer, p, x_in, s);
    if (n < 3) continue;
    volume += area_vector(s.polygon, n).norm() / (3.0 * outer.points[p].norm());
  }
  return volume;
}

double outer_cut_volume(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                        const Eigen::Vector3d& normal, double offset, int start_face,
                        VolumeMeasureScratch& s) {
  if (start_face < 0 || !outer.faces[start_face].alive) return 0.0;
  auto height = [&](const Eigen::Vector3d& c) { return normal.dot(c) - offset; };
  if (height(primal_vertex(outer.faces[start_face], x_in)) <= 0.0) return 0.0;
  const std::uint32_t stamp = next_stamp(s);
  // Walk the outer vertices beyond the plane.
  int head = 0, tail = 0;
  s.queue[tail++] = start_face;
  s.face_mark[start_face] = stamp;
  while (head < tail) {
    const HullFace& face = outer.faces[s.queue[head++]];
    for (const int g : face.neighbor) {
      if (g < 0 || s.face_mark[g] == stamp) continue;
      if (height(primal_vertex(outer.faces[g], x_in)) <= 0.0) continue;
      s.face_mark[g] = stamp;
      if (tail >= s.max_faces) return 0.0;  // cannot happen: one entry per face slot
      s.queue[tail++] = g;
    }
  }
  // The facets they touch, each clipped to the part beyond the plane. A point r on the plane:
  // the cap contributes nothing.
  const Eigen::Vector3d r = x_in + normal * (offset - normal.dot(x_in));
  double volume = 0.0;
  for (int k = 0; k < tail; ++k) {
    for (const int p : outer.faces[s.queue[k]].v) {
      if (s.point_mark[p] == stamp) continue;
      s.point_mark[p] = stamp;
      const int n = facet_polygon(outer, p, x_in, s);
      int m = 0;
      for (int i = 0; i < n; ++i) {  // Sutherland-Hodgman against height >= 0
        const Eigen::Vector3d& a = s.polygon[i];
        const Eigen::Vector3d& b = s.polygon[(i + 1) % n];
        const double ha = height(a), hb = height(b);
        if (ha >= 0.0) s.clipped[m++] = a;
        if ((ha >= 0.0) != (hb >= 0.0)) s.clipped[m++] = a + (b - a) * (ha / (ha - hb));
      }
      if (m < 3) continue;
      const Eigen::Vector3d a = outer.points[p] / outer.points[p].norm();  // facet's unit normal
      const double h = 1.0 / outer.points[p].norm() - a.dot(r - x_in);     // facet's height over r
      volume += area_vector(s.clipped, m).norm() * h / 3.0;
    }
  }
  return volume;
}

bool outer_change_reaches(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                          const Eigen::Vector3d& normal, double offset) {
  for (int k = 0; k < outer.removed_count; ++k)
    if (normal.dot(primal_vertex(outer.removed_face_data[k], x_in)) > offset) return true;
  for (int k = 0; k < outer.new_count; ++k)
    if (normal.dot(primal_vertex(outer.faces[outer.new_faces[k]], x_in)) > offset) return true;
  return false;
}

}  // namespace balance::detail
