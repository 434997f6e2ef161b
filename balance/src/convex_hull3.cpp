#include "balance/convex_hull3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <new>

namespace balance {
namespace {

using Vec3 = Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// Exact orientation predicate (Shewchuk's expansion arithmetic, with a static filter first).
// two_product uses fma, so it stays exact even if the compiler contracts the other operations.

constexpr double kUnitRoundoff = 1.1102230246251565e-16;  // 2^-53
// Shewchuk's orient3d error bound A is (7 + 56 u) u; a little slack costs nothing.
constexpr double kOrientBound = (8.0 + 64.0 * kUnitRoundoff) * kUnitRoundoff;

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

inline void fast_two_sum(double a, double b, double& x, double& y) {  // needs |a| >= |b|
  x = a + b;
  y = b - (x - a);
}

inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Expansions: non-overlapping components in increasing magnitude, zeros eliminated, length >= 1.
// h = e + b; h may alias e (writes never overtake reads).
int grow_expansion(const double* e, int elen, double b, double* h) {
  double q = b;
  int n = 0;
  for (int i = 0; i < elen; ++i) {
    double sum = 0.0, err = 0.0;
    two_sum(q, e[i], sum, err);
    q = sum;
    if (err != 0.0) h[n++] = err;
  }
  if (q != 0.0 || n == 0) h[n++] = q;
  return n;
}

// h += f in place (h has room for hlen + flen components).
int add_expansion(double* h, int hlen, const double* f, int flen) {
  for (int j = 0; j < flen; ++j) hlen = grow_expansion(h, hlen, f[j], h);
  return hlen;
}

// h = e * b (h must not alias e, room for 2 * elen).
int scale_expansion(const double* e, int elen, double b, double* h) {
  int n = 0;
  double q = 0.0, hh = 0.0;
  two_product(e[0], b, q, hh);
  if (hh != 0.0) h[n++] = hh;
  for (int i = 1; i < elen; ++i) {
    double p1 = 0.0, p0 = 0.0, sum = 0.0;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, sum, hh);
    if (hh != 0.0) h[n++] = hh;
    fast_two_sum(p1, sum, q, hh);
    if (hh != 0.0) h[n++] = hh;
  }
  if (q != 0.0 || n == 0) h[n++] = q;
  return n;
}

// h = e * f (room for 2 * elen * flen; scratch for 2 * elen).
int multiply_expansion(const double* e, int elen, const double* f, int flen, double* h,
                       double* scratch) {
  h[0] = 0.0;
  int n = 1;
  for (int j = 0; j < flen; ++j) {
    const int s = scale_expansion(e, elen, f[j], scratch);
    n = add_expansion(h, n, scratch, s);
  }
  return n;
}

int difference_expansion(double a, double b, double* h) {
  double x = 0.0, y = 0.0;
  two_diff(a, b, x, y);
  int n = 0;
  if (y != 0.0) h[n++] = y;
  if (x != 0.0 || n == 0) h[n++] = x;
  return n;
}

double expansion_estimate(const double* e, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += e[i];
  return s;
}

struct Diff {
  double c[2];
  int n;
};

Diff exact_difference(double a, double b) {
  Diff d{};
  d.n = difference_expansion(a, b, d.c);
  return d;
}

// Exact 2x2 minor m = a * d - b * c of two-component differences (<= 16 components).
int exact_minor(const Diff& a, const Diff& d, const Diff& b, const Diff& c, double* m) {
  double ad[8], bc[8], scratch[4];
  const int nad = multiply_expansion(a.c, a.n, d.c, d.n, ad, scratch);
  int nbc = multiply_expansion(b.c, b.n, c.c, c.n, bc, scratch);
  for (int i = 0; i < nbc; ++i) bc[i] = -bc[i];
  for (int i = 0; i < nad; ++i) m[i] = ad[i];
  return add_expansion(m, nad, bc, nbc);
}

// Exact cross product components of (b - a) x (c - a), as expansions.
struct ExactCross {
  double c[3][16];
  int n[3];
};

void exact_cross(const Vec3& a, const Vec3& b, const Vec3& c, ExactCross& out) {
  const Diff ux = exact_difference(b.x(), a.x()), uy = exact_difference(b.y(), a.y()),
             uz = exact_difference(b.z(), a.z());
  const Diff vx = exact_difference(c.x(), a.x()), vy = exact_difference(c.y(), a.y()),
             vz = exact_difference(c.z(), a.z());
  out.n[0] = exact_minor(uy, vz, uz, vy, out.c[0]);
  out.n[1] = exact_minor(uz, vx, ux, vz, out.c[1]);
  out.n[2] = exact_minor(ux, vy, uy, vx, out.c[2]);
}

double orient_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  ExactCross cr;
  exact_cross(a, b, c, cr);
  const Diff w[3] = {exact_difference(p.x(), a.x()), exact_difference(p.y(), a.y()),
                     exact_difference(p.z(), a.z())};
  double det[192], term[64], scratch[32];
  det[0] = 0.0;
  int n = 1;
  for (int k = 0; k < 3; ++k) {
    const int t = multiply_expansion(cr.c[k], cr.n[k], w[k].c, w[k].n, term, scratch);
    n = add_expansion(det, n, term, t);
  }
  return det[n - 1];  // the largest component carries the sign
}

// Sign of ((b - a) x (c - a)) . (p - a): > 0 if p is above the counter-clockwise triangle abc.
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
  const double vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
  const double wx = p.x() - a.x(), wy = p.y() - a.y(), wz = p.z() - a.z();
  const double uyvz = uy * vz, uzvy = uz * vy;
  const double uzvx = uz * vx, uxvz = ux * vz;
  const double uxvy = ux * vy, uyvx = uy * vx;
  const double det = wx * (uyvz - uzvy) + wy * (uzvx - uxvz) + wz * (uxvy - uyvx);
  const double permanent = std::abs(wx) * (std::abs(uyvz) + std::abs(uzvy)) +
                           std::abs(wy) * (std::abs(uzvx) + std::abs(uxvz)) +
                           std::abs(wz) * (std::abs(uxvy) + std::abs(uyvx));
  const double bound = kOrientBound * permanent;
  if (det > bound || -det > bound) return det;
  return orient_exact(a, b, c, p);
}

// ---------------------------------------------------------------------------------------------
// Helpers on the hull.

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

// Unit normal of the counter-clockwise triangle abc: cross product of the two shortest edges
// (they meet at the vertex opposite the longest edge), recomputed exactly for thin triangles
// where the rounded cross product would lose its direction. Returns false if it vanishes.
bool triangle_normal(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec3* normal, Vec3* base) {
  const Vec3* q[3] = {&p0, &p1, &p2};
  const double l0 = (p1 - p0).squaredNorm();  // opposite p2
  const double l1 = (p2 - p1).squaredNorm();  // opposite p0
  const double l2 = (p0 - p2).squaredNorm();  // opposite p1
  int b = 0;                                  // base vertex, opposite the longest edge
  if (l0 >= l1 && l0 >= l2) {
    b = 2;
  } else if (l1 >= l0 && l1 >= l2) {
    b = 0;
  } else {
    b = 1;
  }
  const Vec3& a = *q[b];
  const Vec3& bb = *q[(b + 1) % 3];
  const Vec3& c = *q[(b + 2) % 3];
  const Vec3 e1 = bb - a, e2 = c - a;
  Vec3 n = e1.cross(e2);
  // Rounded cross products have an absolute error of ~4 ulps of |e1| |e2|: below a sine of
  // 1e-3 that is more than 5e-13 of direction, so use the exact product.
  if (!(n.squaredNorm() > 1e-6 * e1.squaredNorm() * e2.squaredNorm())) {
    ExactCross cr;
    exact_cross(a, bb, c, cr);
    n = Vec3(expansion_estimate(cr.c[0], cr.n[0]), expansion_estimate(cr.c[1], cr.n[1]),
             expansion_estimate(cr.c[2], cr.n[2]));
  }
  const double m = n.norm();
  if (!(m > 0.0) || !std::isfinite(m)) {
    // Tiny components may underflow in the squared norm: rescale first.
    const double s = n.cwiseAbs().maxCoeff();
    if (!(s > 0.0) || !std::isfinite(s)) return false;
    n /= s;
    n.normalize();
  } else {
    n /= m;
  }
  *normal = n;
  *base = a;
  return true;
}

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

// Marks: fresh values strictly above every value stored so far; 0 is never a live mark, so
// setting a mark to 0 is always safe.
std::uint32_t fresh_marks(ConvexHull3& h, std::uint32_t n) {
  if (h.stamp > std::numeric_limits<std::uint32_t>::max() - n - 1) {
    std::fill(h.face_mark, h.face_mark + h.max_faces, 0u);
    std::fill(h.point_mark, h.point_mark + h.max_points, 0u);
    h.stamp = 0;
  }
  const std::uint32_t first = h.stamp + 1;
  h.stamp += n;
  return first;
}

int take_face_slot(ConvexHull3& h) {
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

int edge_index(const HullFace& f, int a, int b) {  // i with (v[i], v[i+1]) == (a, b), or -1
  for (int i = 0; i < 3; ++i) {
    if (f.v[i] == a && f.v[(i + 1) % 3] == b) return i;
  }
  return -1;
}

bool finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

// Links pending point j to the face of `faces` it sees exactly with the largest distance, or
// marks it inside (-1).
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

// Inserts p as point index idx (idx < 0: no room left, reported only if p is accepted).
// conflicts: hull_init mode, the conflict lists give the start face and are maintained.
HullStatus insert_point(ConvexHull3& h, const Vec3& p, int idx, int hint, bool conflicts) {
  // 1. A face p is farther than eps outside of, exactly visible too.
  int start = -1;
  if (conflicts) {
    // A point that sees no face exactly is inside for good (the hull only grows).
    const int cf = h.conflict_face[idx];
    if (cf < 0) return HullStatus::kInside;
    hint = cf;
  }
  if (hint >= 0 && hint < h.face_slots_used && h.faces[hint].alive &&
      face_distance(h, h.faces[hint], p) > h.eps && face_side(h, hint, p) > 0) {
    start = hint;
  }
  if (start < 0) {
    double best = h.eps;
    for (int f = 0; f < h.face_slots_used; ++f) {
      if (!h.faces[f].alive) continue;
      const double d = face_distance(h, h.faces[f], p);
      if (d > best) {
        best = d;
        start = f;
      }
    }
    if (start < 0) return HullStatus::kInside;
    if (face_side(h, start, p) <= 0) {
      // Only a thin face's rounded plane can disagree with the exact predicate.
      start = -1;
      for (int f = 0; f < h.face_slots_used && start < 0; ++f) {
        if (h.faces[f].alive && face_distance(h, h.faces[f], p) > h.eps && face_side(h, f, p) > 0) {
          start = f;
        }
      }
      if (start < 0) return HullStatus::kInside;
    }
  }

  // 2. Visible region: connected faces p is exactly above (a disk on an exactly convex hull).
  const std::uint32_t mark = fresh_marks(h, 4);
  const std::uint32_t kVisible = mark, kHidden = mark + 1, kHorizonPoint = mark + 2,
                      kInteriorPoint = mark + 3;
  int visible = 0;
  h.queue[visible++] = start;
  h.face_mark[start] = kVisible;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      const int g = f.neighbor[i];
      if (h.face_mark[g] == kVisible || h.face_mark[g] == kHidden) continue;
      if (face_side(h, g, p) > 0) {
        h.face_mark[g] = kVisible;
        h.queue[visible++] = g;
      } else {
        h.face_mark[g] = kHidden;
      }
    }
  }

  // 3. p within eps of a vertex it sees: a duplicate, rejected.
  const double eps2 = h.eps * h.eps;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      if ((vertex(h, f, i) - p).squaredNorm() <= eps2) return HullStatus::kInside;
    }
  }

  // 4. Horizon edges (visible face, hidden neighbour), linked by their start point into a loop.
  const int horizon_capacity = h.max_faces + 2;
  int hc = 0;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      if (h.face_mark[f.neighbor[i]] == kVisible) continue;
      const int a = f.v[i];
      if (h.point_mark[a] == kHorizonPoint || hc >= horizon_capacity) {
        return HullStatus::kNumericalFailure;  // horizon not a simple loop
      }
      h.point_mark[a] = kHorizonPoint;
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
    if (h.point_mark[b] != kHorizonPoint) return HullStatus::kNumericalFailure;
    e = h.point_link[b];
  }
  if (e != 0) return HullStatus::kNumericalFailure;
  int interior = 0;
  for (int q = 0; q < visible; ++q) {
    const HullFace& f = h.faces[h.queue[q]];
    for (int i = 0; i < 3; ++i) {
      const int v = f.v[i];
      if (h.point_mark[v] != kHorizonPoint && h.point_mark[v] != kInteriorPoint) {
        h.point_mark[v] = kInteriorPoint;
        ++interior;
      }
    }
  }
  // Euler on the disk: visible = hc + 2 * interior - 2.
  if (visible != hc + 2 * interior - 2) return HullStatus::kNumericalFailure;
  if (idx < 0 || h.alive_face_count - visible + hc > h.max_faces) {
    return HullStatus::kCapacityExceeded;
  }

  // Pending points of the faces about to go: redistributed over the cone below.
  int gathered = 0;
  if (conflicts) {
    for (int q = 0; q < visible; ++q) {
      for (int j = h.conflict_head[h.queue[q]]; j >= 0; j = h.conflict_next[j]) {
        if (j > idx) h.conflict_gather[gathered++] = j;  // lower indices are done
      }
    }
  }

  // 5. Commit: remove the visible faces (keeping a copy), build the cone over the horizon.
  h.points[idx] = p;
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
      if (h.point_mark[f.v[i]] == kInteriorPoint) {
        h.point_mark[f.v[i]] = 0;
        h.vertex_face[f.v[i]] = -1;
      }
    }
  }
  h.vertex_count -= interior;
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
  h.alive_face_count += hc - visible;
  h.new_count = hc;
  h.last_point = idx;
  if (conflicts) {
    // A pending point that saw a removed face and is still outside sees a new face.
    for (int k = 0; k < hc; ++k) h.conflict_head[h.new_faces[k]] = -1;
    for (int g = 0; g < gathered; ++g) assign_conflict(h, h.conflict_gather[g], h.new_faces, hc);
  }
  return HullStatus::kOk;
}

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
  const double eps = h.eps;
  if (!(h.extent > 0.0)) {
    hull_reset(h);
    return HullStatus::kDegenerate;
  }

  // Four well-spread points, deterministic (first index wins ties).
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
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
  if (!(std::sqrt(best) > eps)) {
    hull_reset(h);
    return HullStatus::kDegenerate;
  }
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
    hull_reset(h);
    return HullStatus::kDegenerate;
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
  if (!(best > eps) || o == 0.0) {
    hull_reset(h);
    return HullStatus::kDegenerate;
  }
  if (o > 0.0) std::swap(i1, i2);  // the fourth point must be below the base face

  // Tetrahedron: base (a, b, c) seen from outside, d below it.
  const int a = i0, b = i1, c = i2, d = i3;
  const int tv[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
  int slots[4];
  for (int k = 0; k < 4; ++k) {
    slots[k] = take_face_slot(h);
    HullFace& f = h.faces[slots[k]];
    for (int i = 0; i < 3; ++i) f.v[i] = tv[k][i];
  }
  link_neighbors(h, slots, 4);
  for (int k = 0; k < 4; ++k) {
    compute_plane(h, h.faces[slots[k]], Vec3::UnitZ());
    for (int i = 0; i < 3; ++i) h.vertex_face[tv[k][i]] = slots[k];
  }
  h.alive_face_count = 4;
  h.vertex_count = 4;
  h.built = true;
  for (int k = 0; k < 4; ++k) h.new_faces[k] = slots[k];
  h.new_count = 4;
  h.removed_count = 0;
  h.last_point = std::max(std::max(a, b), std::max(c, d));

  for (int k = 0; k < 4; ++k) h.conflict_head[slots[k]] = -1;
  for (int i = 0; i < count; ++i) {
    if (i == a || i == b || i == c || i == d) continue;
    assign_conflict(h, i, slots, 4);
  }
  for (int i = 0; i < count; ++i) {
    if (i == a || i == b || i == c || i == d) continue;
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

// ---------------------------------------------------------------------------------------------
// Facets.

namespace {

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

}  // namespace

HullStatus hull_facets(ConvexHull3& h, double angle_tolerance, bool drop_collinear) {
  h.facet_count = 0;
  if (!h.built) return HullStatus::kInvalidInput;
  if (!std::isfinite(angle_tolerance) || angle_tolerance < 0.0) return HullStatus::kInvalidInput;
  const double cos_tolerance = std::cos(std::min(angle_tolerance, 3.14159265358979323846));
  const double eps = h.eps;

  // Seeds by decreasing area (ties: lower slot), so each facet's plane comes from its best
  // conditioned triangle.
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

  int face_out = 0, loop_out = 0;
  for (int s = 0; s < alive; ++s) {
    const int seed = order[s];
    if (h.facet_of_face[seed] >= 0) continue;
    const int k = h.facet_count++;
    h.facet_face_start[k] = face_out;
    h.facet_loop_start[k] = loop_out;
    const HullFace& sf = h.faces[seed];
    const Vec3 sn = sf.normal;
    const Vec3 sp = h.points[sf.v[0]];

    // Grow a disk: point_degree counts the facet's boundary edges at each point (0 or 2).
    h.facet_of_face[seed] = k;
    h.facet_faces[face_out++] = seed;
    for (int i = 0; i < 3; ++i) h.point_degree[sf.v[i]] += 2;
    int qn = 0;
    for (int i = 0; i < 3; ++i) h.queue[qn++] = sf.neighbor[i];
    for (int q = 0; q < qn; ++q) {
      const int g = h.queue[q];
      if (h.facet_of_face[g] >= 0) continue;
      const HullFace& gf = h.faces[g];
      bool planar = true;
      for (int i = 0; i < 3 && planar; ++i) {
        planar = std::abs(sn.dot(h.points[gf.v[i]] - sp)) <= eps;
      }
      if (!planar) continue;
      if (gf.normal.dot(sn) < cos_tolerance) {
        // Thin triangles (height <= eps) have no meaningful normal at this resolution.
        double longest = 0.0;
        for (int i = 0; i < 3; ++i) {
          longest = std::max(longest, (vertex(h, gf, (i + 1) % 3) - vertex(h, gf, i)).norm());
        }
        if (!(2.0 * h.face_key[g] <= eps * longest)) continue;
      }
      int shared = 0;
      for (int i = 0; i < 3; ++i) shared += h.facet_of_face[gf.neighbor[i]] == k ? 1 : 0;
      if (shared == 3) continue;  // would close the surface
      if (shared == 1) {
        // The vertex opposite the shared edge must not already be on the boundary (pinch).
        int opposite = -1;
        for (int i = 0; i < 3; ++i) {
          if (h.facet_of_face[gf.neighbor[i]] == k) opposite = gf.v[(i + 2) % 3];
        }
        if (h.point_degree[opposite] != 0) continue;  // may become addable later
      }
      h.facet_of_face[g] = k;
      h.facet_faces[face_out++] = g;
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

    // Boundary loop: link boundary edges by their start point.
    const int first = h.facet_face_start[k];
    int boundary = 0, start_edge = -1;
    Vec3 area_vector = Vec3::Zero();
    for (int x = first; x < face_out; ++x) {
      const int f = h.facet_faces[x];
      const HullFace& face = h.faces[f];
      area_vector += face.normal * h.face_key[f];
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
    if (!ok) {
      h.facet_count = 0;
      return HullStatus::kNumericalFailure;
    }
    int n = boundary;
    if (drop_collinear) n = drop_collinear_points(h, h.facet_loop + loop_out, n, eps);
    const Vec3 normal = area_vector.norm() > 0.0 ? area_vector.normalized() : sn;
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

// ---------------------------------------------------------------------------------------------
// Validation.

HullStatus hull_check(const ConvexHull3& h, bool check_points) {
  constexpr HullStatus kBad = HullStatus::kNumericalFailure;
  if (!h.built) return h.alive_face_count == 0 ? HullStatus::kOk : kBad;
  if (h.face_slots_used > h.max_faces || h.point_count > h.max_points) return kBad;
  int alive = 0;
  for (int f = 0; f < h.face_slots_used; ++f) alive += h.faces[f].alive ? 1 : 0;
  if (alive != h.alive_face_count || alive + h.free_count != h.face_slots_used) return kBad;
  for (int i = 0; i < h.free_count; ++i) {
    const int f = h.free_faces[i];
    if (f < 0 || f >= h.face_slots_used || h.faces[f].alive) return kBad;
  }

  // The scratch arrays are mutable workspace even for a const hull; restored to 0 below.
  int* degree = h.point_degree;
  HullStatus status = HullStatus::kOk;
  for (int f = 0; f < h.face_slots_used && status == HullStatus::kOk; ++f) {
    const HullFace& face = h.faces[f];
    if (!face.alive) continue;
    for (int i = 0; i < 3; ++i) {
      const int v = face.v[i];
      const int g = face.neighbor[i];
      if (v < 0 || v >= h.point_count || v == face.v[(i + 1) % 3] || g < 0 ||
          g >= h.face_slots_used || g == f || !h.faces[g].alive) {
        status = kBad;
        break;
      }
      const HullFace& across = h.faces[g];
      const int j = edge_index(across, face.v[(i + 1) % 3], v);
      if (j < 0 || across.neighbor[j] != f) {
        status = kBad;
        break;
      }
      // Exact local convexity: the far vertex of the neighbour is not above this face.
      if (orient(vertex(h, face, 0), vertex(h, face, 1), vertex(h, face, 2),
                 h.points[across.v[(j + 2) % 3]]) > 0.0) {
        status = kBad;
        break;
      }
    }
    if (!std::isfinite(face.offset) || !(std::abs(face.normal.norm() - 1.0) <= 1e-9)) {
      status = kBad;
    }
  }
  if (status != HullStatus::kOk) return status;

  // Vertex stars: each a single cycle of all faces around the vertex.
  for (int f = 0; f < h.face_slots_used; ++f) {
    if (!h.faces[f].alive) continue;
    for (int i = 0; i < 3; ++i) degree[h.faces[f].v[i]]++;
  }
  int vertices = 0;
  for (int v = 0; v < h.point_count && status == HullStatus::kOk; ++v) {
    const int vf = h.vertex_face[v];
    if (degree[v] == 0) {
      if (vf != -1) status = kBad;
      continue;
    }
    ++vertices;
    if (vf < 0 || vf >= h.face_slots_used || !h.faces[vf].alive) {
      status = kBad;
      break;
    }
    int t = vf, steps = 0;
    do {
      const HullFace& face = h.faces[t];
      int i = 0;
      while (i < 3 && face.v[i] != v) ++i;
      if (i == 3) {
        status = kBad;
        break;
      }
      t = face.neighbor[i];
      ++steps;
    } while (t != vf && steps <= degree[v]);
    if (steps != degree[v]) status = kBad;
  }
  std::fill(degree, degree + h.point_count, 0);
  if (status != HullStatus::kOk) return status;
  if (vertices != h.vertex_count) return kBad;
  // Euler (closed, genus 0): V - E + F = 2 with E = 3F / 2.
  if (alive % 2 != 0 || vertices - 3 * alive / 2 + alive != 2) return kBad;

  // Connected.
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
  if (qn != alive) return kBad;

  if (check_points) {
    // Accepted points are exactly inside; rejected ones were within eps when rejected and may
    // drift a little beyond it near sharp vertices, hence 2 eps.
    const double rounding = 64.0 * kUnitRoundoff * h.extent;
    for (int f = 0; f < h.face_slots_used; ++f) {
      const HullFace& face = h.faces[f];
      if (!face.alive) continue;
      for (int v = 0; v < h.point_count; ++v) {
        const double d = face_distance(h, face, h.points[v]);
        if (d <= rounding) continue;
        if (face_orient(h, f, h.points[v]) <= 0.0) continue;
        if (h.vertex_face[v] >= 0 || d > 2.0 * h.eps + rounding) return kBad;
      }
    }
  }
  return HullStatus::kOk;
}

}  // namespace balance
