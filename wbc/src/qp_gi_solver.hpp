#pragma once
// The Goldfarb-Idnani solver behind solve_qp() (private to wbc/src): its state, the kernels and
// the constants its parts share. Method (D. Goldfarb, A. Idnani, "A numerically stable dual
// method for solving strictly convex quadratic programs", Math. Programming 27, 1983):
//
// Every constraint is written as n^T x >= b (upper sides and upper bounds with n = -row) or
// n^T x = b. With H = L L^T and the working-set normals N (q columns), the solver keeps
//     J = L^-T Q,   L^-1 N = Q [R; 0],   R upper triangular (q x q),
// so that J1 = J(:, 0:q) and J2 = J(:, q:n) give the step directions
//     z = J2 J2^T n   (primal, in the null space of the working set, H-metric),
//     r = R^-1 J1^T n (change of the working-set multipliers per unit multiplier of n).
// Adding a constraint rotates the trailing columns of J with Givens rotations; dropping one
// removes a column of R and restores it to triangular form with Givens rotations on its rows
// (and the same rotations on the columns of J). Both cost O(n^2).
// Structure (the whole-body controller's H is block diagonal: a dense acceleration block and
// small force blocks): the Cholesky factor is computed on the row envelope of H, J = L^-T keeps
// its block structure, and each column of J carries the row range outside which it is zero, so
// products and rotations skip the zero blocks. The initial working set (equalities and the
// warm-start set) is built in one pass with one Householder reflector per constraint, narrowest
// normals first (they only mix columns of J inside their block), the wide ones (over more than
// half the variables, last) as one batch of reflectors in compact WY form, and x, u in closed
// form.
//
// Files: qp_factorization.cpp (Cholesky, J = L^-T, the rotations and reflectors of adds),
// qp_drop.cpp (drops), qp_initial_set.cpp (equalities and warm start), qp_solver.cpp (the
// active-set loop, statuses and results).
#include <Eigen/Core>
#include <cmath>
#ifdef EIGEN_VECTORIZE_SSE2
#ifndef EIGEN_VECTORIZE_AVX
#define WBC_QP_SSE2_DOT 1  // dot() below
#include <emmintrin.h>
#endif
#endif
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cstddef>
#include <cstdint>
#include <limits>

#include "wbc/qp_solver.hpp"

namespace wbc::qp_detail {

constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kAtLower = 1;
constexpr std::uint8_t kAtUpper = 2;
// Cholesky pivots below this fraction of the diagonal entry count as "not positive definite".
constexpr double kPivotTolerance = 64.0 * std::numeric_limits<double>::epsilon();
// Components of d2 = J2^T n below this fraction of |d| are rounding noise (not rotated away).
constexpr double kNoiseTolerance = 64.0 * std::numeric_limits<double>::epsilon();
// Components of r below this fraction of max |r| are rounding noise (not a blocking constraint).
constexpr double kRatioTolerance = 1e-13;

inline bool is_inequality(QpConstraintKind kind) { return kind != QpConstraintKind::kEquality; }

inline bool is_bound(QpConstraintKind kind) {
  return kind == QpConstraintKind::kBoundLower || kind == QpConstraintKind::kBoundUpper;
}

using ConstMap = Eigen::Map<const Eigen::VectorXd>;
using MutMap = Eigen::Map<Eigen::VectorXd>;

// Vectorised kernels on raw column pieces (count > 0).
// With SSE2 packets (2 doubles) and no wider ones, dot() sums in exactly the order of Eigen's
// dot of two unaligned maps (Redux.h, LinearVectorizedTraversal: two packet accumulators over
// blocks of 4, one more packet, the two lanes, then the odd last product), so the results are
// Eigen's bit for bit, without the set-up Eigen pays per call (a third of the cost of the short
// dots here). Elsewhere Eigen's dot.
inline double dot(const double* a, const double* b, int count) {
#ifdef WBC_QP_SSE2_DOT
  if (count < 2) return count == 1 ? a[0] * b[0] : 0.0;
  const int end4 = count & ~3;
  const int end2 = count & ~1;
  __m128d p0 = _mm_mul_pd(_mm_loadu_pd(a), _mm_loadu_pd(b));
  if (end2 > 2) {
    __m128d p1 = _mm_mul_pd(_mm_loadu_pd(a + 2), _mm_loadu_pd(b + 2));
    for (int i = 4; i < end4; i += 4) {
      p0 = _mm_add_pd(p0, _mm_mul_pd(_mm_loadu_pd(a + i), _mm_loadu_pd(b + i)));
      p1 = _mm_add_pd(p1, _mm_mul_pd(_mm_loadu_pd(a + i + 2), _mm_loadu_pd(b + i + 2)));
    }
    p0 = _mm_add_pd(p0, p1);
    if (end2 > end4)
      p0 = _mm_add_pd(p0, _mm_mul_pd(_mm_loadu_pd(a + end4), _mm_loadu_pd(b + end4)));
  }
  double res = _mm_cvtsd_f64(_mm_add_sd(p0, _mm_unpackhi_pd(p0, p0)));
  if (end2 < count) res += a[end2] * b[end2];
  return res;
#else
  return ConstMap(a, count).dot(ConstMap(b, count));
#endif
}
inline void axpy(double alpha, const double* x, double* y, int count) {
  MutMap(y, count) += alpha * ConstMap(x, count);
}
// y += a0 x0 + a1 x1 + a2 x2 + a3 x3 (one fused loop).
inline void axpy4(double a0, const double* x0, double a1, const double* x1, double a2,
                  const double* x2, double a3, const double* x3, double* y, int count) {
  MutMap(y, count) += a0 * ConstMap(x0, count) + a1 * ConstMap(x1, count) +
                      a2 * ConstMap(x2, count) + a3 * ConstMap(x3, count);
}
// y_k += a_k x for four distinct columns y_k (x loaded once).
inline void rank1_update4(double a0, double* __restrict y0, double a1, double* __restrict y1,
                          double a2, double* __restrict y2, double a3, double* __restrict y3,
                          const double* __restrict x, int count) {
  for (int i = 0; i < count; ++i) {
    const double v = x[i];
    y0[i] += a0 * v;
    y1[i] += a1 * v;
    y2[i] += a2 * v;
    y3[i] += a3 * v;
  }
}

// Givens rotation taking (a, b) to (h, 0), h = |(a, b)|, with cs = a / h and sn = b / h.
// a * a + b * b underflows when |a| and |b| are both below ~1.5e-154 (h would come out as 0 or
// a few-bit subnormal, and cs, sn as NaN or wrong), and overflows above ~1.3e154. Such entries
// are real: rounding residues of updates whose exact value is 0 (J's structural zeros after
// many rotations, down to 1e-215 with FMA contraction, 1e-160 without), or rows scaled far
// from 1. Then the rotation is computed from (a, b) / max(|a|, |b|). Otherwise cs and sn keep
// the caller's form (division or multiplication by 1 / h) so that the usual path keeps its
// rounding.
struct Rotation {
  double cs, sn, h;
};
inline bool squared_norm_in_range(double sq) {
  return sq >= std::numeric_limits<double>::min() && sq <= std::numeric_limits<double>::max();
}
inline Rotation scaled_rotation(double a, double b) {
  const double scale = std::fmax(std::fabs(a), std::fabs(b));
  const double as = a / scale, bs = b / scale;
  const double r = std::sqrt(as * as + bs * bs);
  return {as / r, bs / r, scale * r};
}
// cs = a * (1 / h), sn = b * (1 / h).
inline Rotation rotation_by_inverse(double a, double b) {
  const double sq = a * a + b * b;
  if (!squared_norm_in_range(sq)) return scaled_rotation(a, b);
  const double h = std::sqrt(sq);
  const double inv = 1.0 / h;
  return {a * inv, b * inv, h};
}
// cs = a / h, sn = b / h.
inline Rotation rotation_by_division(double a, double b) {
  const double sq = a * a + b * b;
  if (!squared_norm_in_range(sq)) return scaled_rotation(a, b);
  const double h = std::sqrt(sq);
  return {a / h, b / h, h};
}

// Marks a warm-start candidate while the initial working set is built (deduplicates it).
constexpr std::uint8_t kPending = 3;

class GiSolver {
 public:
  GiSolver(const QpProblem& problem, const QpSettings& settings, QpWorkspace& w)
      : p_(problem), s_(settings), w_(w), n_(problem.n) {}

  QpStatus run(int warm_count);

 private:
  double* jcol(int j) { return w_.J.data() + static_cast<std::ptrdiff_t>(j) * n_; }
  double* rcol(int j) { return w_.R.data() + static_cast<std::ptrdiff_t>(j) * n_; }
  // Column j of J is zero outside rows [jfirst(j), jend(j)). J starts as the inverse of the
  // (envelope-structured) Cholesky factor; combining columns gives both the union of the ranges.
  int jfirst(int j) const { return w_.j_first[j]; }
  int jend(int j) const { return w_.j_rows[j]; }
  void merge_rows(int a, int b) {
    const int lo = w_.j_first[a] < w_.j_first[b] ? w_.j_first[a] : w_.j_first[b];
    const int hi = w_.j_rows[a] > w_.j_rows[b] ? w_.j_rows[a] : w_.j_rows[b];
    w_.j_first[a] = lo;
    w_.j_first[b] = lo;
    w_.j_rows[a] = hi;
    w_.j_rows[b] = hi;
  }

  // qp_solver.cpp: the active-set loop (run = start, initial_working_set, iterate).
  QpStatus start();
  QpStatus initial_working_set(int warm_count);
  QpStatus iterate();
  // qp_factorization.cpp: H = L L^T, J = L^-T Q and R under adds and drops.
  QpStatus factorize();
  void invert_factor();
  void unconstrained_minimiser();
  // qp_solver.cpp: constraint data.
  double rhs(QpActiveConstraint c) const;
  double dot_normal(QpActiveConstraint c, const double* v) const;
  int support_width(QpActiveConstraint c, int* first_column) const;
  void compute_d(QpActiveConstraint c, double* d);
  void compute_d(QpActiveConstraint c) { compute_d(c, w_.d.data()); }
  // compute_d with the normal's nonzero columns known to lie in [first, end).
  void compute_d_in(QpActiveConstraint c, double* d, int first, int end);
  bool prepare_step(QpActiveConstraint c, double* d2sq);
  void rotate_trailing();
  void take_step(double t, double* u_plus);
  void add(QpActiveConstraint c, double multiplier);
  void add_householder(QpActiveConstraint c, double d2sq);
  void swap_columns(int a, int b);
  void drop(int k);
  void set_state(QpActiveConstraint c, std::uint8_t state);
  std::uint8_t state(QpActiveConstraint c) const;
  // qp_initial_set.cpp: equalities and the warm-start set.
  bool usable_warm(QpActiveConstraint c) const;
  bool block_initial_set(int warm_count);
  double initial_residual(QpActiveConstraint c) const;
  bool add_wide_batch(const QpActiveConstraint* batch, const int* first, const int* width,
                      int count, double* res);
  QpStatus sequential_initial_set(int warm_count);
  // qp_solver.cpp: the iterations.
  bool select_violated(QpActiveConstraint* c);
  int blocking_constraint(double* t1) const;
  void fill_results(const QpActiveConstraint* pending, double pending_multiplier);

  const QpProblem& p_;
  const QpSettings& s_;
  QpWorkspace& w_;
  const int n_;
  int q_ = 0;
  int violated_calls_ = 0;  // select_violated() calls in this solve
};

}  // namespace wbc::qp_detail
