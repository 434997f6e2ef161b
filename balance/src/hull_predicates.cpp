#include "hull_predicates.hpp"

#include <cmath>

namespace balance::hull_detail {
namespace {

// two_product uses fma, so it stays exact even if the compiler contracts the other operations.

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

}  // namespace

double expansion_estimate(const double* e, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += e[i];
  return s;
}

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

}  // namespace balance::hull_detail
