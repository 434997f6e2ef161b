#include "polygon2.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace balance::detail {
namespace {

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (p - a).norm();
  double t = (p - a).dot(ab) / len2;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

double polygon_area(const Eigen::Vector2d* v, int count) {
  double a = 0.0;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d& p = v[i];
    const Eigen::Vector2d& q = v[(i + 1) % count];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

int remove_collinear(Eigen::Vector2d* v, int count, double eps) {
  bool changed = true;
  while (changed && count >= 3) {
    changed = false;
    for (int i = 0; i < count && count >= 3; ++i) {
      const Eigen::Vector2d& prev = v[(i + count - 1) % count];
      const Eigen::Vector2d& next = v[(i + 1) % count];
      if ((v[i] - prev).norm() <= eps || point_segment_distance(v[i], prev, next) <= eps) {
        for (int k = i; k + 1 < count; ++k) v[k] = v[k + 1];
        --count;
        changed = true;
        --i;
      }
    }
  }
  return count;
}

int simplify_convex_polygon(Eigen::Vector2d* v, int count, double tolerance, int* stack,
                            bool* keep) {
  if (count <= 3 || tolerance <= 0.0) return count;
  // Anchors: vertex 0 and the vertex farthest from it split the closed chain in two.
  int far = 0;
  double best = -1.0;
  for (int i = 1; i < count; ++i) {
    const double d = (v[i] - v[0]).squaredNorm();
    if (d > best) {
      best = d;
      far = i;
    }
  }
  for (int i = 0; i < count; ++i) keep[i] = false;
  keep[0] = keep[far] = true;
  int top = 0;
  // Chains (a, b) with a < b as indices into the closed sequence (b may be count = vertex 0).
  stack[top++] = 0;
  stack[top++] = far;
  stack[top++] = far;
  stack[top++] = count;
  while (top > 0) {
    const int b = stack[--top];
    const int a = stack[--top];
    if (b - a < 2) continue;
    const Eigen::Vector2d& pa = v[a % count];
    const Eigen::Vector2d& pb = v[b % count];
    int worst = -1;
    double worst_d = tolerance;
    for (int i = a + 1; i < b; ++i) {
      const double d = point_segment_distance(v[i], pa, pb);
      if (d > worst_d) {
        worst_d = d;
        worst = i;
      }
    }
    if (worst < 0) continue;
    keep[worst] = true;
    stack[top++] = a;
    stack[top++] = worst;
    stack[top++] = worst;
    stack[top++] = b;
  }
  int n = 0;
  for (int i = 0; i < count; ++i)
    if (keep[i]) v[n++] = v[i];
  return n;
}

int bounds_polytope_vertices(const Halfspace3* planes, int count, Eigen::Vector3d* out,
                             int capacity, double eps) {
  int n = 0;
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) {
      for (int c = b + 1; c < count; ++c) {
        Eigen::Matrix3d m;
        m.row(0) = planes[a].normal.transpose();
        m.row(1) = planes[b].normal.transpose();
        m.row(2) = planes[c].normal.transpose();
        const double det = m.determinant();
        if (std::fabs(det) < 1e-12) continue;
        const Eigen::Vector3d rhs(planes[a].offset, planes[b].offset, planes[c].offset);
        const Eigen::Vector3d x = m.inverse() * rhs;
        bool inside = true;
        for (int k = 0; k < count && inside; ++k)
          inside = planes[k].normal.dot(x) <= planes[k].offset + eps;
        if (!inside) continue;
        bool dup = false;
        for (int k = 0; k < n && !dup; ++k) dup = (out[k] - x).norm() <= eps;
        if (dup) continue;
        if (n >= capacity) return -1;
        out[n++] = x;
      }
    }
  }
  return n;
}

}  // namespace balance::detail

namespace balance {

int convex_hull_2d(Eigen::Vector2d* points, int count, Eigen::Vector2d* out, double eps) {
  if (count <= 0) return 0;
  std::sort(points, points + count, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  int k = 0;
  for (int i = 0; i < count; ++i) {
    while (k >= 2 && detail::cross2(out[k - 2], out[k - 1], points[i]) <= eps) --k;
    out[k++] = points[i];
  }
  for (int i = count - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && detail::cross2(out[k - 2], out[k - 1], points[i]) <= eps) --k;
    out[k++] = points[i];
  }
  return k > 1 ? k - 1 : k;
}

}  // namespace balance
