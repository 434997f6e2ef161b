// Factorisations of the Goldfarb-Idnani solver (see qp_gi_solver.hpp): the envelope Cholesky
// of H, J = L^-T, the step directions from J, and J, R kept under adds (Givens rotations, or one
// Householder reflector in the initial working set; drops: qp_drop.cpp).
#include <cmath>
#include <cstring>
#include <limits>

#include "qp_gi_solver.hpp"

namespace wbc::qp_detail {
namespace {

// Where the normal n of a general constraint c is stored (its row of A_eq or C, column-major:
// entry i at src[i * stride]) and its sign (an upper bound's normal is the row negated).
struct NormalSource {
  const double* src;
  std::ptrdiff_t stride;
  double sign;
};
NormalSource normal_source(const QpProblem& p, QpActiveConstraint c) {
  const bool eq = c.kind == QpConstraintKind::kEquality;
  return {eq ? p.A_eq.data() + c.index : p.C.data() + c.index, eq ? p.me : p.mi,
          c.kind == QpConstraintKind::kUpper ? -1.0 : 1.0};
}

}  // namespace

QpStatus GiSolver::factorize() {
  // Envelope of the lower triangle of H: row i starts at column l_first[i], column j ends at
  // row h_col_end[j] - 1. The Cholesky factor keeps the row envelope (no fill before the first
  // nonzero of a row), so block-diagonal H costs the sum of its blocks' factorisations.
  const int n = n_;
  int* lf = w_.l_first;
  int* ce = w_.h_col_end;
  const double* hd = p_.H.data();
  // H is zero outside its declared diagonal blocks (QpProblem::h_block_end): only they are
  // scanned.
  const bool blocked = p_.h_blocks >= 1 && p_.h_blocks <= n && p_.h_block_end[p_.h_blocks - 1] == n;
  int block = 0;
  for (int i = 0; i < n; ++i) lf[i] = i;
  for (int j = 0; j < n; ++j) {
    const double* col = hd + static_cast<std::ptrdiff_t>(j) * n;
    if (blocked)
      while (p_.h_block_end[block] <= j) ++block;
    const int block_end = blocked ? p_.h_block_end[block] : n;
    int last = j;
    for (int i = j + 1; i < block_end; ++i) {
      if (col[i] != 0.0) {
        last = i;
        if (lf[i] == i) lf[i] = j;
      }
    }
    ce[j] = last + 1;
  }
  // Cholesky H = U^T U in dot-product form on the upper triangle of U = L^T (stored in w_.L):
  //   U_ij = (H_ij - U(:, i) . U(:, j)) / U_ii over the common envelope, contiguous column dots.
  // H is read from its lower triangle. Only the envelope of U is written (nothing reads the rest).
  w_.L.resize(n, n);
  double* U = w_.L.data();
  w_.inv_diag.resize(n);
  double* inv_diag = w_.inv_diag.data();  // 1 / U_ii: multiplications instead of divisions
  for (int j = 0; j < n; ++j) {
    double* uj = U + static_cast<std::ptrdiff_t>(j) * n;
    const int fj = lf[j];
    for (int i = fj; i < j; ++i) {
      const double* ui = U + static_cast<std::ptrdiff_t>(i) * n;
      const int lo = fj > lf[i] ? fj : lf[i];
      const double s = i > lo ? dot(ui + lo, uj + lo, i - lo) : 0.0;
      uj[i] = (p_.H(j, i) - s) * inv_diag[i];
    }
    const double pivot = p_.H(j, j) - (j > fj ? ConstMap(uj + fj, j - fj).squaredNorm() : 0.0);
    if (!(pivot > kPivotTolerance * std::fabs(p_.H(j, j))) || !(pivot > 0.0)) {
      return QpStatus::kNotPositiveDefinite;
    }
    uj[j] = std::sqrt(pivot);
    inv_diag[j] = 1.0 / uj[j];
  }
  w_.R.resize(n, n);
  w_.J.resize(n, n);
  invert_factor();
  return QpStatus::kOptimal;
}

// J = L^-T = U^-1 (upper triangular), column j by back substitution U y = e_j. The nonzero
// rows of y grow from j towards the first rows of the envelopes reached. Four consecutive
// columns at a time: each step k updates the columns that reach it with the same column of U
// (loaded once for the four when all four do); each column sees exactly the operations of its
// own back substitution, in the same order.
void GiSolver::invert_factor() {
  const double* U = w_.L.data();
  const double* inv_diag = w_.inv_diag.data();
  const int* lf = w_.l_first;
  const int n = n_;
  for (int j0 = 0; j0 < n; j0 += 4) {
    const int m = n - j0 < 4 ? n - j0 : 4;
    double* y[4] = {};
    double a[4] = {};
    int lo[4] = {};
    bool active[4] = {};
    for (int c = 0; c < m; ++c) {
      y[c] = jcol(j0 + c);
      std::memset(y[c], 0, sizeof(double) * static_cast<std::size_t>(n));
      y[c][j0 + c] = 1.0;
      lo[c] = j0 + c;
    }
    int lo_all = j0;
    for (int k = j0 + m - 1; k >= lo_all; --k) {
      const int f = lf[k];
      int count = 0;
      for (int c = 0; c < m; ++c) {
        active[c] = false;
        if (k > j0 + c || k < lo[c]) continue;
        const double v = y[c][k] * inv_diag[k];
        y[c][k] = v;
        if (v == 0.0) continue;
        active[c] = true;
        a[c] = -v;
        ++count;
        if (f < lo[c]) lo[c] = f;
      }
      if (k > f) {
        const double* uk = U + static_cast<std::ptrdiff_t>(k) * n + f;
        if (count == 4) {
          rank1_update4(a[0], y[0] + f, a[1], y[1] + f, a[2], y[2] + f, a[3], y[3] + f, uk, k - f);
        } else {
          for (int c = 0; c < m; ++c)
            if (active[c]) axpy(a[c], uk, y[c] + f, k - f);
        }
      }
      lo_all = lo[0];
      for (int c = 1; c < m; ++c) lo_all = lo[c] < lo_all ? lo[c] : lo_all;
    }
    for (int c = 0; c < m; ++c) {
      w_.j_first[j0 + c] = lo[c];
      w_.j_rows[j0 + c] = j0 + c + 1;
    }
  }
}

// x = -J J^T g.
void GiSolver::unconstrained_minimiser() {
  double* t = w_.x_scratch.data();
  const double* g = p_.g.data();
  for (int j = 0; j < n_; ++j) {
    const int lo = jfirst(j), hi = jend(j);
    t[j] = hi > lo ? dot(jcol(j) + lo, g + lo, hi - lo) : 0.0;
  }
  double* x = w_.x.data();
  for (int i = 0; i < n_; ++i) x[i] = 0.0;
  for (int j = 0; j < n_; ++j) {
    const int lo = jfirst(j), hi = jend(j);
    if (hi > lo) axpy(-t[j], jcol(j) + lo, x + lo, hi - lo);
  }
}

// d = J^T n for the normal n of c (a row gather plus n dot products over the rows where both
// the column of J and n may be nonzero, or one row of J for a bound).
void GiSolver::compute_d(QpActiveConstraint c, double* d) {
  if (is_bound(c.kind)) {
    const double sign = c.kind == QpConstraintKind::kBoundLower ? 1.0 : -1.0;
    for (int j = 0; j < n_; ++j) d[j] = sign * w_.J(c.index, j);
    return;
  }
  double* np = w_.s_scratch.data();
  const NormalSource ns = normal_source(p_, c);
  int first = n_, end = 0;
  for (int i = 0; i < n_; ++i) {
    const double v = ns.sign * ns.src[i * ns.stride];
    np[i] = v;
    if (v != 0.0) {
      if (first == n_) first = i;
      end = i + 1;
    }
  }
  for (int j = 0; j < n_; ++j) {
    const int lo = jfirst(j) > first ? jfirst(j) : first;
    const int hi = jend(j) < end ? jend(j) : end;
    d[j] = hi > lo ? dot(jcol(j) + lo, np + lo, hi - lo) : 0.0;
  }
}

// As compute_d, gathering the normal over [first, end) only (the same products: the dots
// never read the normal outside its nonzero columns).
void GiSolver::compute_d_in(QpActiveConstraint c, double* d, int first, int end) {
  if (is_bound(c.kind)) {
    compute_d(c, d);
    return;
  }
  double* np = w_.s_scratch.data();
  const NormalSource ns = normal_source(p_, c);
  for (int i = first; i < end; ++i) np[i] = ns.sign * ns.src[i * ns.stride];
  for (int j = 0; j < n_; ++j) {
    const int lo = jfirst(j) > first ? jfirst(j) : first;
    const int hi = jend(j) < end ? jend(j) : end;
    d[j] = hi > lo ? dot(jcol(j) + lo, np + lo, hi - lo) : 0.0;
  }
}

// From d = J^T n: r = R^-1 d1, |d2|^2 and whether n depends on the working set. If not, the
// columns q.. of J are rotated so that d2 = (h, 0, ..., 0) (a change of basis of the null
// space, valid whether n is added next or not; it is the rotation an add needs anyway), and
// z = J2 d2 = h J(:, q).
bool GiSolver::prepare_step(QpActiveConstraint c, double* d2sq) {
  compute_d(c);
  double* d = w_.d.data();
  double* z = w_.z_step.data();
  double* r = w_.r_step.data();
  const double s1 = q_ > 0 ? ConstMap(d, q_).squaredNorm() : 0.0;
  const double s2 = q_ < n_ ? ConstMap(d + q_, n_ - q_).squaredNorm() : 0.0;
  *d2sq = s2;
  // Column-oriented back substitution.
  for (int i = 0; i < q_; ++i) r[i] = d[i];
  for (int j = q_ - 1; j >= 0; --j) {
    const double* rj = rcol(j);
    const double v = r[j] / rj[j];
    r[j] = v;
    if (j > 0) axpy(-v, rj, r, j);  // r_i - v rj_i, exactly
  }
  const double tol = s_.dependency_tolerance;
  if (!(s2 > tol * tol * (s1 + s2)) || s2 == 0.0) {
    for (int i = 0; i < n_; ++i) z[i] = 0.0;
    return false;
  }
  // Entries of d2 at rounding level (|d_j| <= 64 eps |d|) are noise, not directions: after a
  // drop, the dropped constraint's d2 is (h, 0, ..., 0) but for them, and rotating them away
  // would cost a full pass over the trailing columns of J for a change below the rounding.
  const double noise = kNoiseTolerance * std::sqrt(s1 + s2);
  for (int j = q_ + 1; j < n_; ++j)
    if (std::fabs(d[j]) <= noise) d[j] = 0.0;
  rotate_trailing();
  const double h = d[q_];
  const double* jq = jcol(q_);
  const int lo = jfirst(q_), end = jend(q_);
  for (int i = 0; i < lo; ++i) z[i] = 0.0;
  for (int i = lo; i < end; ++i) z[i] = h * jq[i];
  for (int i = end; i < n_; ++i) z[i] = 0.0;
  return true;
}

// The rotations (j-1, j), j = n-1 .. q+1, that take d2 to (h, 0, ..., 0), applied to the
// columns q.. of J. Rotation j is found from d alone and acts on rows [lo_j, hi_j) of columns
// j-1 and j (their merged row ranges): column j-1 is still the original there, column j has
// had rotation j+1. So along a run of consecutive rotations on the same rows, each row takes
// the whole run at once, its entry of column j carried from one rotation to the next in a
// register: every entry is loaded and stored once (not twice per rotation), with exactly the
// operations of the rotations one after the other. Runs follow one another in order.
void GiSolver::rotate_trailing() {
  double* d = w_.d.data();
  double* cs = w_.rot_cs;
  double* sn = w_.rot_sn;
  int* rlo = w_.rot_lo;
  int* rhi = w_.rot_hi;
  std::uint8_t* applied = w_.rot_applied;
  for (int j = n_ - 1; j > q_; --j) {
    applied[j] = 0;
    const double b = d[j];
    if (b == 0.0) continue;
    const Rotation rot = rotation_by_inverse(d[j - 1], b);
    d[j - 1] = rot.h;
    d[j] = 0.0;
    merge_rows(j - 1, j);
    cs[2 * j] = cs[2 * j + 1] = rot.cs;
    sn[2 * j] = sn[2 * j + 1] = rot.sn;
    rlo[j] = jfirst(j);
    rhi[j] = jend(j);
    applied[j] = 1;
  }
  const std::ptrdiff_t stride = n_;
  int top = n_ - 1;
  while (top > q_) {
    if (!applied[top]) {
      --top;
      continue;
    }
    // The run top, top - 1, ..., bottom: applied, on rows [lo, hi).
    const int lo = rlo[top], hi = rhi[top];
    int bottom = top;
    while (bottom - 1 > q_ && applied[bottom - 1] && rlo[bottom - 1] == lo && rhi[bottom - 1] == hi)
      --bottom;
    double* first_col = jcol(top);
    double* end_col = jcol(bottom - 1);
    int i = lo;
#ifdef __SSE2__
    // Eight rows per pass (the rotation's packets loaded once for four row pairs), then four.
    for (; i + 8 <= hi; i += 8) {
      __m128d c0 = _mm_loadu_pd(first_col + i), c1 = _mm_loadu_pd(first_col + i + 2);
      __m128d c2 = _mm_loadu_pd(first_col + i + 4), c3 = _mm_loadu_pd(first_col + i + 6);
      double* col = first_col + i;  // column j, row i
      const double* c_j = cs + 2 * top;
      const double* s_j = sn + 2 * top;
      for (int j = top; j >= bottom; --j, col -= stride, c_j -= 2, s_j -= 2) {
        const double* prev = col - stride;  // column j - 1
        const __m128d c = _mm_load_pd(c_j), s = _mm_load_pd(s_j);
        const __m128d a0 = _mm_loadu_pd(prev), a1 = _mm_loadu_pd(prev + 2);
        const __m128d a2 = _mm_loadu_pd(prev + 4), a3 = _mm_loadu_pd(prev + 6);
        _mm_storeu_pd(col, _mm_sub_pd(_mm_mul_pd(c, c0), _mm_mul_pd(s, a0)));
        _mm_storeu_pd(col + 2, _mm_sub_pd(_mm_mul_pd(c, c1), _mm_mul_pd(s, a1)));
        _mm_storeu_pd(col + 4, _mm_sub_pd(_mm_mul_pd(c, c2), _mm_mul_pd(s, a2)));
        _mm_storeu_pd(col + 6, _mm_sub_pd(_mm_mul_pd(c, c3), _mm_mul_pd(s, a3)));
        c0 = _mm_add_pd(_mm_mul_pd(c, a0), _mm_mul_pd(s, c0));
        c1 = _mm_add_pd(_mm_mul_pd(c, a1), _mm_mul_pd(s, c1));
        c2 = _mm_add_pd(_mm_mul_pd(c, a2), _mm_mul_pd(s, c2));
        c3 = _mm_add_pd(_mm_mul_pd(c, a3), _mm_mul_pd(s, c3));
      }
      _mm_storeu_pd(end_col + i, c0);
      _mm_storeu_pd(end_col + i + 2, c1);
      _mm_storeu_pd(end_col + i + 4, c2);
      _mm_storeu_pd(end_col + i + 6, c3);
    }
    for (; i + 4 <= hi; i += 4) {
      __m128d c0 = _mm_loadu_pd(first_col + i), c1 = _mm_loadu_pd(first_col + i + 2);
      double* col = first_col;  // column j
      for (int j = top; j >= bottom; --j, col -= stride) {
        const double* prev = col - stride;  // column j - 1
        const __m128d a0 = _mm_loadu_pd(prev + i), a1 = _mm_loadu_pd(prev + i + 2);
        const __m128d c = _mm_load_pd(cs + 2 * j), s = _mm_load_pd(sn + 2 * j);
        _mm_storeu_pd(col + i, _mm_sub_pd(_mm_mul_pd(c, c0), _mm_mul_pd(s, a0)));
        _mm_storeu_pd(col + i + 2, _mm_sub_pd(_mm_mul_pd(c, c1), _mm_mul_pd(s, a1)));
        c0 = _mm_add_pd(_mm_mul_pd(c, a0), _mm_mul_pd(s, c0));
        c1 = _mm_add_pd(_mm_mul_pd(c, a1), _mm_mul_pd(s, c1));
      }
      _mm_storeu_pd(end_col + i, c0);
      _mm_storeu_pd(end_col + i + 2, c1);
    }
#endif
    for (; i < hi; ++i) {
      double carry = first_col[i];
      double* col = first_col;
      for (int j = top; j >= bottom; --j, col -= stride) {
        const double a = col[i - stride];
        col[i] = cs[2 * j] * carry - sn[2 * j] * a;
        carry = cs[2 * j] * a + sn[2 * j] * carry;
      }
      end_col[i] = carry;
    }
    top = bottom - 1;
  }
}

// x += t z, u -= t r, u_plus += t.
void GiSolver::take_step(double t, double* u_plus) {
  double* x = w_.x.data();
  const double* z = w_.z_step.data();
  for (int i = 0; i < n_; ++i) x[i] += t * z[i];
  double* u = w_.u_mult.data();
  const double* r = w_.r_step.data();
  for (int i = 0; i < q_; ++i) u[i] -= t * r[i];
  *u_plus += t;
}

// Appends c to the working set after prepare_step(c) returned true (d = (d1, h, 0...)):
// R(:, q) = d(0:q+1).
void GiSolver::add(QpActiveConstraint c, double multiplier) {
  const double* d = w_.d.data();
  double* rq = rcol(q_);
  for (int i = 0; i <= q_; ++i) rq[i] = d[i];
  w_.active[q_] = c;
  w_.u_mult[q_] = multiplier;
  const bool lower_side =
      c.kind == QpConstraintKind::kLower || c.kind == QpConstraintKind::kBoundLower;
  set_state(c, lower_side ? kAtLower : kAtUpper);
  ++q_;
}

void GiSolver::swap_columns(int a, int b) {
  const int lo = jfirst(a) < jfirst(b) ? jfirst(a) : jfirst(b);
  const int hi = jend(a) > jend(b) ? jend(a) : jend(b);
  double* ja = jcol(a);
  double* jb = jcol(b);
  for (int i = lo; i < hi; ++i) {
    const double t = ja[i];
    ja[i] = jb[i];
    jb[i] = t;
  }
  int t = w_.j_first[a];
  w_.j_first[a] = w_.j_first[b];
  w_.j_first[b] = t;
  t = w_.j_rows[a];
  w_.j_rows[a] = w_.j_rows[b];
  w_.j_rows[b] = t;
  double* d = w_.d.data();
  const double td = d[a];
  d[a] = d[b];
  d[b] = td;
}

// Appends c given d = J^T n with |d2|^2 = d2sq > 0: moves the largest entry of d2 to position
// q (a column swap of J), then one Householder reflector P (d2 -> alpha e_q) applied to the
// columns of J where d2 is nonzero (J <- J P), so that columns of J untouched by n keep their
// zero rows. The multiplier is set later (block_initial_set).
void GiSolver::add_householder(QpActiveConstraint c, double d2sq) {
  double* d = w_.d.data();
  // One pass: the largest entry of d2 and the support of d2 (ascending).
  int* support = w_.support;
  int count = 0;
  int p = q_;
  double best = std::fabs(d[q_]);
  if (d[q_] != 0.0) support[count++] = q_;
  for (int j = q_ + 1; j < n_; ++j) {
    const double v = d[j];
    if (v == 0.0) continue;
    support[count++] = j;
    if (std::fabs(v) > best) {
      best = std::fabs(v);
      p = j;
    }
  }
  if (p != q_) {
    // After the swap, q is in the support (it holds the largest entry), and p is when the old
    // entry q was nonzero: otherwise p leaves the list and q enters at its front.
    if (d[q_] == 0.0) {
      int k = count - 1;
      for (; support[k] != p; --k) {
      }
      for (; k > 0; --k) support[k] = support[k - 1];
      support[0] = q_;
    }
    swap_columns(q_, p);
  }
  const double x1 = d[q_];
  const double norm = std::sqrt(d2sq);
  const double alpha = x1 > 0.0 ? -norm : norm;
  // P = I - tau v v^T, v = d2 - alpha e_q, tau = 2 / |v|^2 = 1 / (alpha (alpha - x1)).
  const double tau = 1.0 / (alpha * (alpha - x1));
  d[q_] = x1 - alpha;  // d2 now holds v (x1 - alpha != 0: alpha has the opposite sign)
  // The rows the columns of J in the support of v span.
  int lo = n_, hi = 0;
  for (int k = 0; k < count; ++k) {
    const int j = support[k];
    if (jfirst(j) < lo) lo = jfirst(j);
    if (jend(j) > hi) hi = jend(j);
  }
  if (hi > lo) {
    // w = J v over rows [lo, hi) (each column over its own rows), then J(:, j) -= tau v_j w.
    // Four columns per pass where their rows agree (w is loaded and stored once per pass).
    double* wv = w_.z_step.data();
    for (int i = lo; i < hi; ++i) wv[i] = 0.0;
    int k = 0;
    while (k < count) {
      const int j = support[k];
      const int a = jfirst(j), b = jend(j);
      if (k + 3 < count) {
        const int j1 = support[k + 1], j2 = support[k + 2], j3 = support[k + 3];
        if (jfirst(j1) == a && jfirst(j2) == a && jfirst(j3) == a && jend(j1) == b &&
            jend(j2) == b && jend(j3) == b) {
          axpy4(d[j], jcol(j) + a, d[j1], jcol(j1) + a, d[j2], jcol(j2) + a, d[j3], jcol(j3) + a,
                wv + a, b - a);
          k += 4;
          continue;
        }
      }
      if (b > a) axpy(d[j], jcol(j) + a, wv + a, b - a);
      ++k;
    }
    k = 0;
    for (; k + 3 < count; k += 4) {
      const int j0 = support[k], j1 = support[k + 1], j2 = support[k + 2], j3 = support[k + 3];
      rank1_update4(-tau * d[j0], jcol(j0) + lo, -tau * d[j1], jcol(j1) + lo, -tau * d[j2],
                    jcol(j2) + lo, -tau * d[j3], jcol(j3) + lo, wv + lo, hi - lo);
    }
    for (; k < count; ++k) {
      const int j = support[k];
      axpy(-tau * d[j], wv + lo, jcol(j) + lo, hi - lo);
    }
    for (k = 0; k < count; ++k) {
      w_.j_first[support[k]] = lo;
      w_.j_rows[support[k]] = hi;
    }
  }
  for (int k = 0; k < count; ++k) d[support[k]] = 0.0;
  // Positive diagonal of R: flip the sign of column q of J if needed.
  double h = alpha;
  if (h < 0.0) {
    h = -h;
    double* jq = jcol(q_);
    for (int i = jfirst(q_); i < jend(q_); ++i) jq[i] = -jq[i];
  }
  d[q_] = h;
  add(c, 0.0);
}

}  // namespace wbc::qp_detail
