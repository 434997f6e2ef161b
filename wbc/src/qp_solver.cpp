// Goldfarb-Idnani dual active-set QP solver (D. Goldfarb, A. Idnani, "A numerically stable dual
// method for solving strictly convex quadratic programs", Math. Programming 27, 1983).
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
// normals first (they only mix columns of J inside their block), and x, u in closed form.
#include "wbc/qp_solver.hpp"

#include <cmath>
#include <limits>

namespace wbc {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNanInput:
      return "non-finite input";
    case QpStatus::kNotPositiveDefinite:
      return "H not positive definite";
    case QpStatus::kBadDimensions:
      return "bad dimensions";
    case QpStatus::kInconsistentBounds:
      return "inconsistent bounds";
    case QpStatus::kDependentEqualities:
      return "dependent inconsistent equalities";
  }
  return "unknown";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool QpProblem::resize(int n_variables, int n_equalities, int n_inequalities) {
  if (n_variables < 0 || n_variables > kQpMaxVariables || n_equalities < 0 ||
      n_equalities > kQpMaxEqualities || n_inequalities < 0 ||
      n_inequalities > kQpMaxInequalities) {
    return false;
  }
  n = n_variables;
  me = n_equalities;
  mi = n_inequalities;
  H.setZero(n, n);
  g.setZero(n);
  A_eq.setZero(me, n);
  b_eq.setZero(me);
  C.setZero(mi, n);
  l.setConstant(mi, -kInf);
  u.setConstant(mi, kInf);
  x_lower.setConstant(n, -kInf);
  x_upper.setConstant(n, kInf);
  return true;
}

namespace {

constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kAtLower = 1;
constexpr std::uint8_t kAtUpper = 2;
// Cholesky pivots below this fraction of the diagonal entry count as "not positive definite".
constexpr double kPivotTolerance = 64.0 * std::numeric_limits<double>::epsilon();
// Components of r below this fraction of max |r| are rounding noise (not a blocking constraint).
constexpr double kRatioTolerance = 1e-13;

// x * 0 is 0 for finite x and NaN for +-inf or NaN: one vectorised sum instead of a branch per
// entry.
bool all_finite(const double* p, int count) {
  if (count <= 0) return true;
  return (Eigen::Map<const Eigen::ArrayXd>(p, count) * 0.0).sum() == 0.0;
}

bool any_nan(const double* p, int count) {
  for (int i = 0; i < count; ++i) {
    if (std::isnan(p[i])) return true;
  }
  return false;
}

bool is_inequality(QpConstraintKind kind) { return kind != QpConstraintKind::kEquality; }

bool is_bound(QpConstraintKind kind) {
  return kind == QpConstraintKind::kBoundLower || kind == QpConstraintKind::kBoundUpper;
}

using ConstMap = Eigen::Map<const Eigen::VectorXd>;
using MutMap = Eigen::Map<Eigen::VectorXd>;

// Vectorised kernels on raw column pieces (count > 0).
double dot(const double* a, const double* b, int count) {
  return ConstMap(a, count).dot(ConstMap(b, count));
}
void axpy(double alpha, const double* x, double* y, int count) {
  MutMap(y, count) += alpha * ConstMap(x, count);
}
// y += a0 x0 + a1 x1 + a2 x2 + a3 x3 (one fused loop).
void axpy4(double a0, const double* x0, double a1, const double* x1, double a2, const double* x2,
           double a3, const double* x3, double* y, int count) {
  MutMap(y, count) += a0 * ConstMap(x0, count) + a1 * ConstMap(x1, count) +
                      a2 * ConstMap(x2, count) + a3 * ConstMap(x3, count);
}
// y_k += a_k x for four distinct columns y_k (x loaded once).
void rank1_update4(double a0, double* __restrict y0, double a1, double* __restrict y1, double a2,
                   double* __restrict y2, double a3, double* __restrict y3,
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
bool squared_norm_in_range(double sq) {
  return sq >= std::numeric_limits<double>::min() && sq <= std::numeric_limits<double>::max();
}
Rotation scaled_rotation(double a, double b) {
  const double scale = std::fmax(std::fabs(a), std::fabs(b));
  const double as = a / scale, bs = b / scale;
  const double r = std::sqrt(as * as + bs * bs);
  return {as / r, bs / r, scale * r};
}
// cs = a * (1 / h), sn = b * (1 / h).
Rotation rotation_by_inverse(double a, double b) {
  const double sq = a * a + b * b;
  if (!squared_norm_in_range(sq)) return scaled_rotation(a, b);
  const double h = std::sqrt(sq);
  const double inv = 1.0 / h;
  return {a * inv, b * inv, h};
}
// cs = a / h, sn = b / h.
Rotation rotation_by_division(double a, double b) {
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

  QpStatus factorize();
  void invert_factor();
  void unconstrained_minimiser();
  double rhs(QpActiveConstraint c) const;
  double dot_normal(QpActiveConstraint c, const double* v) const;
  int support_width(QpActiveConstraint c) const;
  void compute_d(QpActiveConstraint c);
  bool prepare_step(QpActiveConstraint c, double* d2sq);
  void take_step(double t, double* u_plus);
  void add(QpActiveConstraint c, double multiplier);
  void add_householder(QpActiveConstraint c, double d2sq);
  void swap_columns(int a, int b);
  void drop(int k);
  void set_state(QpActiveConstraint c, std::uint8_t state);
  std::uint8_t state(QpActiveConstraint c) const;
  bool usable_warm(QpActiveConstraint c) const;
  bool block_initial_set(int warm_count);
  QpStatus sequential_initial_set(int warm_count);
  bool select_violated(QpActiveConstraint* c);
  int blocking_constraint(double* t1) const;
  void fill_results(const QpActiveConstraint* pending, double pending_multiplier);

  const QpProblem& p_;
  const QpSettings& s_;
  QpWorkspace& w_;
  const int n_;
  int q_ = 0;
};

QpStatus GiSolver::factorize() {
  // Envelope of the lower triangle of H: row i starts at column l_first[i], column j ends at
  // row h_col_end[j] - 1. The Cholesky factor keeps the row envelope (no fill before the first
  // nonzero of a row), so block-diagonal H costs the sum of its blocks' factorisations.
  const int n = n_;
  int* lf = w_.l_first;
  int* ce = w_.h_col_end;
  const double* hd = p_.H.data();
  for (int i = 0; i < n; ++i) lf[i] = i;
  for (int j = 0; j < n; ++j) {
    const double* col = hd + static_cast<std::ptrdiff_t>(j) * n;
    int last = j;
    for (int i = j + 1; i < n; ++i) {
      if (col[i] != 0.0) {
        last = i;
        if (lf[i] == i) lf[i] = j;
      }
    }
    ce[j] = last + 1;
  }
  // Cholesky H = U^T U in dot-product form on the upper triangle of U = L^T (stored in w_.L):
  //   U_ij = (H_ij - U(:, i) . U(:, j)) / U_ii over the common envelope, contiguous column dots.
  // H is read from its lower triangle.
  w_.L.resize(n, n);
  double* U = w_.L.data();
  w_.inv_diag.resize(n);
  double* inv_diag = w_.inv_diag.data();  // 1 / U_ii: multiplications instead of divisions
  for (int j = 0; j < n; ++j) {
    double* uj = U + static_cast<std::ptrdiff_t>(j) * n;
    const int fj = lf[j];
    for (int i = 0; i < fj; ++i) uj[i] = 0.0;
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
    for (int i = j + 1; i < n; ++i) uj[i] = 0.0;
  }
  w_.R.resize(n, n);
  w_.J.resize(n, n);
  invert_factor();
  return QpStatus::kOptimal;
}

// J = L^-T = U^-1 (upper triangular), column j by back substitution U y = e_j. The nonzero
// rows of y grow from j towards the first rows of the envelopes reached.
void GiSolver::invert_factor() {
  const double* U = w_.L.data();
  const double* inv_diag = w_.inv_diag.data();
  const int* lf = w_.l_first;
  for (int j = 0; j < n_; ++j) {
    double* y = jcol(j);
    for (int i = 0; i < n_; ++i) y[i] = 0.0;
    y[j] = 1.0;
    int lo = j;
    for (int k = j; k >= lo; --k) {
      const double v = y[k] * inv_diag[k];
      y[k] = v;
      if (v == 0.0) continue;
      const int f = lf[k];
      if (k > f) axpy(-v, U + static_cast<std::ptrdiff_t>(k) * n_ + f, y + f, k - f);
      if (f < lo) lo = f;
    }
    w_.j_first[j] = lo;
    w_.j_rows[j] = j + 1;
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

double GiSolver::rhs(QpActiveConstraint c) const {
  switch (c.kind) {
    case QpConstraintKind::kEquality:
      return p_.b_eq[c.index];
    case QpConstraintKind::kLower:
      return p_.l[c.index];
    case QpConstraintKind::kUpper:
      return -p_.u[c.index];
    case QpConstraintKind::kBoundLower:
      return p_.x_lower[c.index];
    case QpConstraintKind::kBoundUpper:
      return -p_.x_upper[c.index];
  }
  return 0.0;
}

double GiSolver::dot_normal(QpActiveConstraint c, const double* v) const {
  double sum = 0.0;
  switch (c.kind) {
    case QpConstraintKind::kEquality:
      for (int j = 0; j < n_; ++j) sum += p_.A_eq(c.index, j) * v[j];
      return sum;
    case QpConstraintKind::kLower:
    case QpConstraintKind::kUpper:
      for (int j = 0; j < n_; ++j) sum += p_.C(c.index, j) * v[j];
      return c.kind == QpConstraintKind::kLower ? sum : -sum;
    case QpConstraintKind::kBoundLower:
      return v[c.index];
    case QpConstraintKind::kBoundUpper:
      return -v[c.index];
  }
  return 0.0;
}

// Columns from the first to the last nonzero of the normal of c (0 for a zero row).
int GiSolver::support_width(QpActiveConstraint c) const {
  if (is_bound(c.kind)) return 1;
  const bool eq = c.kind == QpConstraintKind::kEquality;
  int first = n_, last = -1;
  for (int j = 0; j < n_; ++j) {
    const double v = eq ? p_.A_eq(c.index, j) : p_.C(c.index, j);
    if (v != 0.0) {
      if (first == n_) first = j;
      last = j;
    }
  }
  return last >= first ? last - first + 1 : 0;
}

// d = J^T n for the normal n of c (a row gather plus n dot products over the rows where both
// the column of J and n may be nonzero, or one row of J for a bound).
void GiSolver::compute_d(QpActiveConstraint c) {
  double* d = w_.d.data();
  if (is_bound(c.kind)) {
    const double sign = c.kind == QpConstraintKind::kBoundLower ? 1.0 : -1.0;
    for (int j = 0; j < n_; ++j) d[j] = sign * w_.J(c.index, j);
    return;
  }
  double* np = w_.s_scratch.data();
  const bool eq = c.kind == QpConstraintKind::kEquality;
  const double* src = eq ? p_.A_eq.data() + c.index : p_.C.data() + c.index;
  const std::ptrdiff_t stride = eq ? p_.me : p_.mi;
  const double sign = c.kind == QpConstraintKind::kUpper ? -1.0 : 1.0;
  int first = n_, end = 0;
  for (int i = 0; i < n_; ++i) {
    const double v = sign * src[i * stride];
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
    for (int i = 0; i < j; ++i) r[i] -= v * rj[i];
  }
  const double tol = s_.dependency_tolerance;
  if (!(s2 > tol * tol * (s1 + s2)) || s2 == 0.0) {
    for (int i = 0; i < n_; ++i) z[i] = 0.0;
    return false;
  }
  for (int j = n_ - 1; j > q_; --j) {
    const double b = d[j];
    if (b == 0.0) continue;
    const Rotation rot = rotation_by_inverse(d[j - 1], b);
    const double cs = rot.cs, sn = rot.sn;
    d[j - 1] = rot.h;
    d[j] = 0.0;
    merge_rows(j - 1, j);
    double* ja = jcol(j - 1);
    double* jb = jcol(j);
    for (int i = jfirst(j), end = jend(j); i < end; ++i) {
      const double va = ja[i], vb = jb[i];
      ja[i] = cs * va + sn * vb;
      jb[i] = cs * vb - sn * va;
    }
  }
  const double h = d[q_];
  const double* jq = jcol(q_);
  const int lo = jfirst(q_), end = jend(q_);
  for (int i = 0; i < lo; ++i) z[i] = 0.0;
  for (int i = lo; i < end; ++i) z[i] = h * jq[i];
  for (int i = end; i < n_; ++i) z[i] = 0.0;
  return true;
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

void GiSolver::set_state(QpActiveConstraint c, std::uint8_t state) {
  switch (c.kind) {
    case QpConstraintKind::kEquality:
      break;
    case QpConstraintKind::kLower:
    case QpConstraintKind::kUpper:
      w_.row_state[c.index] = state;
      break;
    case QpConstraintKind::kBoundLower:
    case QpConstraintKind::kBoundUpper:
      w_.bound_state[c.index] = state;
      break;
  }
}

std::uint8_t GiSolver::state(QpActiveConstraint c) const {
  switch (c.kind) {
    case QpConstraintKind::kEquality:
      return kFree;
    case QpConstraintKind::kLower:
    case QpConstraintKind::kUpper:
      return w_.row_state[c.index];
    case QpConstraintKind::kBoundLower:
    case QpConstraintKind::kBoundUpper:
      return w_.bound_state[c.index];
  }
  return kFree;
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
  int p = q_;
  double best = std::fabs(d[q_]);
  for (int j = q_ + 1; j < n_; ++j) {
    if (std::fabs(d[j]) > best) {
      best = std::fabs(d[j]);
      p = j;
    }
  }
  if (p != q_) swap_columns(q_, p);
  const double x1 = d[q_];
  const double norm = std::sqrt(d2sq);
  const double alpha = x1 > 0.0 ? -norm : norm;
  // P = I - tau v v^T, v = d2 - alpha e_q, tau = 2 / |v|^2 = 1 / (alpha (alpha - x1)).
  const double tau = 1.0 / (alpha * (alpha - x1));
  d[q_] = x1 - alpha;  // d2 now holds v
  // Support of v, and the rows its columns of J span.
  int* support = w_.support;
  int count = 0, lo = n_, hi = 0;
  for (int j = q_; j < n_; ++j) {
    if (d[j] == 0.0) continue;
    support[count++] = j;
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

// Removes working-set entry k: shifts the columns of R, then restores the upper triangle
// with rotations of rows (j, j+1), applied to the columns (j, j+1) of J as well.
void GiSolver::drop(int k) {
  set_state(w_.active[k], kFree);
  for (int j = k; j + 1 < q_; ++j) {
    const double* src = rcol(j + 1);
    double* dst = rcol(j);
    for (int i = 0; i <= j + 1; ++i) dst[i] = src[i];
    w_.active[j] = w_.active[j + 1];
    w_.u_mult[j] = w_.u_mult[j + 1];
  }
  --q_;
  for (int j = k; j < q_; ++j) {
    double* rj = rcol(j);
    const double b = rj[j + 1];
    if (b == 0.0) continue;
    const Rotation rot = rotation_by_division(rj[j], b);
    const double cs = rot.cs, sn = rot.sn;
    rj[j] = rot.h;
    rj[j + 1] = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      double* rc = rcol(col);
      const double va = rc[j], vb = rc[j + 1];
      rc[j] = cs * va + sn * vb;
      rc[j + 1] = cs * vb - sn * va;
    }
    merge_rows(j, j + 1);
    double* ja = jcol(j);
    double* jb = jcol(j + 1);
    for (int i = jfirst(j + 1), end = jend(j + 1); i < end; ++i) {
      const double va = ja[i], vb = jb[i];
      ja[i] = cs * va + sn * vb;
      jb[i] = cs * vb - sn * va;
    }
  }
}

bool GiSolver::usable_warm(QpActiveConstraint c) const {
  const int idx = c.index;
  switch (c.kind) {
    case QpConstraintKind::kLower:
      return idx >= 0 && idx < p_.mi && std::isfinite(p_.l[idx]) && w_.row_state[idx] == kFree;
    case QpConstraintKind::kUpper:
      return idx >= 0 && idx < p_.mi && std::isfinite(p_.u[idx]) && w_.row_state[idx] == kFree;
    case QpConstraintKind::kBoundLower:
      return idx >= 0 && idx < n_ && std::isfinite(p_.x_lower[idx]) && w_.bound_state[idx] == kFree;
    case QpConstraintKind::kBoundUpper:
      return idx >= 0 && idx < n_ && std::isfinite(p_.x_upper[idx]) && w_.bound_state[idx] == kFree;
    default:  // equalities are always added; anything else is garbage
      return false;
  }
}

// Initial working set in one pass: the equalities and the usable warm-start constraints, taken
// narrowest normal first (bounds, rows over one block, then dense rows) so that the reflectors
// of the narrow ones only mix the columns of J of their block. Each is made an equality of the
// working set; then x is the minimiser on the set and u its multipliers, in closed form:
//   x = x0 + J1 t,  u = R^-1 t,  t = R^-T (b - N^T x0),  x0 = -H^-1 g.
// A dependent warm-start constraint is skipped. A dependent equality returns false: the caller
// redoes it in the sequential order (equalities first), which decides consistency.
bool GiSolver::block_initial_set(int warm_count) {
  QpActiveConstraint* list = w_.initial;
  int* width = w_.initial_width;
  int count = 0;
  for (int i = 0; i < p_.me; ++i) list[count++] = {QpConstraintKind::kEquality, i};
  for (int w = 0; w < warm_count; ++w) {
    const QpActiveConstraint c = w_.warm[w];
    if (!usable_warm(c)) continue;
    set_state(c, kPending);
    list[count++] = c;
  }
  // Stable insertion sort by support width (deterministic order).
  for (int i = 0; i < count; ++i) width[i] = support_width(list[i]);
  for (int i = 1; i < count; ++i) {
    const QpActiveConstraint c = list[i];
    const int key = width[i];
    int k = i;
    for (; k > 0 && width[k - 1] > key; --k) {
      list[k] = list[k - 1];
      width[k] = width[k - 1];
    }
    list[k] = c;
    width[k] = key;
  }
  // N^T x0 for all rows at once, column by column (vectorised).
  const double* x0 = w_.x.data();
  double* ax = w_.ax.data();
  double* cx = w_.cx.data();
  for (int i = 0; i < p_.me; ++i) ax[i] = 0.0;
  for (int i = 0; i < p_.mi; ++i) cx[i] = 0.0;
  for (int j = 0; j < n_; ++j) {
    if (x0[j] == 0.0) continue;
    if (p_.me > 0) axpy(x0[j], p_.A_eq.data() + static_cast<std::ptrdiff_t>(j) * p_.me, ax, p_.me);
    if (p_.mi > 0) axpy(x0[j], p_.C.data() + static_cast<std::ptrdiff_t>(j) * p_.mi, cx, p_.mi);
  }
  double* res = w_.r_step.data();  // b - N^T x0 per working-set entry
  const double tol = s_.dependency_tolerance;
  for (int i = 0; i < count; ++i) {
    const QpActiveConstraint c = list[i];
    compute_d(c);
    const double* d = w_.d.data();
    const double s1 = q_ > 0 ? ConstMap(d, q_).squaredNorm() : 0.0;
    const double s2 = q_ < n_ ? ConstMap(d + q_, n_ - q_).squaredNorm() : 0.0;
    if (!(s2 > tol * tol * (s1 + s2)) || s2 == 0.0) {
      if (c.kind == QpConstraintKind::kEquality) return false;
      continue;
    }
    double nx = 0.0;
    switch (c.kind) {
      case QpConstraintKind::kEquality:
        nx = ax[c.index];
        break;
      case QpConstraintKind::kLower:
        nx = cx[c.index];
        break;
      case QpConstraintKind::kUpper:
        nx = -cx[c.index];
        break;
      case QpConstraintKind::kBoundLower:
        nx = x0[c.index];
        break;
      case QpConstraintKind::kBoundUpper:
        nx = -x0[c.index];
        break;
    }
    res[q_] = rhs(c) - nx;
    add_householder(c, s2);
  }
  for (int i = 0; i < count; ++i) {
    if (state(list[i]) == kPending) set_state(list[i], kFree);
  }
  // t = R^-T res (forward substitution over the columns of R), x += J1 t, u = R^-1 t.
  double* t = res;
  for (int i = 0; i < q_; ++i) {
    const double* ri = rcol(i);
    const double s = i > 0 ? dot(ri, t, i) : 0.0;
    t[i] = (t[i] - s) / ri[i];
  }
  double* x = w_.x.data();
  for (int j = 0; j < q_; ++j) {
    const int lo = jfirst(j), hi = jend(j);
    if (hi > lo) axpy(t[j], jcol(j) + lo, x + lo, hi - lo);
  }
  double* u = w_.u_mult.data();
  for (int i = 0; i < q_; ++i) u[i] = t[i];
  for (int j = q_ - 1; j >= 0; --j) {
    const double* rj = rcol(j);
    const double v = u[j] / rj[j];
    u[j] = v;
    if (j > 0) axpy(-v, rj, u, j);
  }
  return true;
}

// Initial working set one constraint at a time in the given order (equalities first): each
// added with a full step, dependent equalities checked for consistency, dependent warm-start
// constraints skipped.
QpStatus GiSolver::sequential_initial_set(int warm_count) {
  const double tol = s_.feasibility_tolerance;
  for (int i = 0; i < p_.me; ++i) {
    const QpActiveConstraint c{QpConstraintKind::kEquality, i};
    double d2sq = 0.0;
    const bool independent = prepare_step(c, &d2sq);
    const double s = dot_normal(c, w_.x.data()) - rhs(c);
    if (!independent) {
      double norm2 = 0.0;
      for (int j = 0; j < n_; ++j) norm2 += p_.A_eq(i, j) * p_.A_eq(i, j);
      const double norm = std::sqrt(norm2);
      if (std::fabs(s) > tol * (norm + std::fabs(p_.b_eq[i]))) {
        fill_results(nullptr, 0.0);
        return QpStatus::kDependentEqualities;
      }
      continue;
    }
    double u_plus = 0.0;
    take_step(-s / d2sq, &u_plus);
    add(c, u_plus);
  }
  // Previous inequalities added as if equalities.
  for (int w = 0; w < warm_count; ++w) {
    const QpActiveConstraint c = w_.warm[w];
    if (!usable_warm(c) || q_ >= n_) continue;
    double d2sq = 0.0;
    if (!prepare_step(c, &d2sq)) continue;
    const double s = dot_normal(c, w_.x.data()) - rhs(c);
    double u_plus = 0.0;
    take_step(-s / d2sq, &u_plus);
    add(c, u_plus);
  }
  return QpStatus::kOptimal;
}

// Most violated inactive constraint (violation scaled by the row norm); false if none exceeds
// the feasibility tolerance.
bool GiSolver::select_violated(QpActiveConstraint* c) {
  const double* x = w_.x.data();
  const double tol = s_.feasibility_tolerance;
  double best = 0.0;
  bool found = false;
  const int mi = p_.mi;
  if (mi > 0) {
    double* cx = w_.cx.data();
    for (int i = 0; i < mi; ++i) cx[i] = 0.0;
    const double* cd = p_.C.data();
    for (int j = 0; j < n_; ++j) {
      const double xj = x[j];
      if (xj == 0.0) continue;
      const double* col = cd + static_cast<std::ptrdiff_t>(j) * mi;
      for (int i = 0; i < mi; ++i) cx[i] += xj * col[i];
    }
    const double* rn = w_.row_norm.data();
    for (int i = 0; i < mi; ++i) {
      if (w_.row_state[i] != kFree) continue;
      const double inv = 1.0 / rn[i];
      const double lo = p_.l[i], hi = p_.u[i];
      const double vl = (lo - cx[i]) * inv;
      if (vl > best && vl > tol * (1.0 + std::fabs(lo) * inv)) {
        best = vl;
        *c = {QpConstraintKind::kLower, i};
        found = true;
      }
      const double vu = (cx[i] - hi) * inv;
      if (vu > best && vu > tol * (1.0 + std::fabs(hi) * inv)) {
        best = vu;
        *c = {QpConstraintKind::kUpper, i};
        found = true;
      }
    }
  }
  for (int j = 0; j < n_; ++j) {
    if (w_.bound_state[j] != kFree) continue;
    const double lo = p_.x_lower[j], hi = p_.x_upper[j];
    const double vl = lo - x[j];
    if (vl > best && vl > tol * (1.0 + std::fabs(lo))) {
      best = vl;
      *c = {QpConstraintKind::kBoundLower, j};
      found = true;
    }
    const double vu = x[j] - hi;
    if (vu > best && vu > tol * (1.0 + std::fabs(hi))) {
      best = vu;
      *c = {QpConstraintKind::kBoundUpper, j};
      found = true;
    }
  }
  return found;
}

// Ratio test over the working-set inequalities: min u_j / r_j over r_j > 0. Returns the
// position of the blocking constraint, or -1 (t1 = inf).
int GiSolver::blocking_constraint(double* t1) const {
  const double* r = w_.r_step.data();
  const double* u = w_.u_mult.data();
  double rmax = 0.0;
  for (int j = 0; j < q_; ++j) rmax = std::fmax(rmax, std::fabs(r[j]));
  const double rtol = kRatioTolerance * rmax;
  int k = -1;
  double best = kInf;
  for (int j = 0; j < q_; ++j) {
    if (!is_inequality(w_.active[j].kind) || !(r[j] > rtol)) continue;
    const double ratio = u[j] / r[j];
    if (ratio < best) {
      best = ratio;
      k = j;
    }
  }
  *t1 = best;
  return k;
}

void GiSolver::fill_results(const QpActiveConstraint* pending, double pending_multiplier) {
  w_.y_eq.setZero(p_.me);
  w_.z_in.setZero(p_.mi);
  w_.z_bound.setZero(n_);
  const auto put = [this](QpActiveConstraint c, double v) {
    switch (c.kind) {
      case QpConstraintKind::kEquality:
        w_.y_eq[c.index] += v;
        break;
      case QpConstraintKind::kLower:
        w_.z_in[c.index] += v;
        break;
      case QpConstraintKind::kUpper:
        w_.z_in[c.index] -= v;
        break;
      case QpConstraintKind::kBoundLower:
        w_.z_bound[c.index] += v;
        break;
      case QpConstraintKind::kBoundUpper:
        w_.z_bound[c.index] -= v;
        break;
    }
  };
  for (int j = 0; j < q_; ++j) put(w_.active[j], w_.u_mult[j]);
  if (pending != nullptr) put(*pending, pending_multiplier);
  w_.active_count = q_;
  // objective = 1/2 x^T H x + g^T x from the lower triangle of H.
  const double* x = w_.x.data();
  double quad = 0.0, lin = 0.0;
  const double* hd = p_.H.data();
  for (int j = 0; j < n_; ++j) {
    const double* col = hd + static_cast<std::ptrdiff_t>(j) * n_;
    const int end = w_.h_col_end[j];
    const double off = end > j + 1 ? dot(col + j + 1, x + j + 1, end - j - 1) : 0.0;
    quad += x[j] * (0.5 * col[j] * x[j] + off);
    lin += p_.g[j] * x[j];
  }
  w_.objective = quad + lin;
}

QpStatus GiSolver::run(int warm_count) {
  w_.d.resize(n_);
  w_.z_step.resize(n_);
  w_.r_step.resize(n_);
  w_.s_scratch.resize(n_);
  w_.x_scratch.resize(n_);
  w_.x_free.resize(n_);
  w_.u_mult.resize(n_);
  w_.x.resize(n_);
  w_.ax.resize(p_.me);
  w_.cx.resize(p_.mi);
  w_.row_norm.resize(p_.mi);
  const QpStatus factor_status = factorize();
  if (factor_status != QpStatus::kOptimal) return factor_status;
  {
    const int mi = p_.mi;
    double* rn = w_.row_norm.data();
    for (int i = 0; i < mi; ++i) rn[i] = 0.0;
    for (int j = 0; j < n_ && mi > 0; ++j) {
      const double* col = p_.C.data() + static_cast<std::ptrdiff_t>(j) * mi;
      for (int i = 0; i < mi; ++i) rn[i] += col[i] * col[i];
    }
    for (int i = 0; i < mi; ++i) {
      w_.row_state[i] = kFree;
      rn[i] = rn[i] > 0.0 ? std::sqrt(rn[i]) : 1.0;
    }
  }
  for (int j = 0; j < n_; ++j) w_.bound_state[j] = kFree;

  unconstrained_minimiser();
  w_.x_free = w_.x;
  q_ = 0;
  w_.iterations = 0;

  // Equalities and the warm-start set (previous inequalities added as if equalities), then
  // negative multipliers dropped (moving x to the minimiser on the reduced set) until the pair
  // is dual feasible.
  if (!block_initial_set(warm_count)) {
    // A dependent equality: start over in the sequential order, which checks its consistency.
    for (int i = 0; i < p_.mi; ++i) w_.row_state[i] = kFree;
    for (int j = 0; j < n_; ++j) w_.bound_state[j] = kFree;
    q_ = 0;
    invert_factor();
    w_.x = w_.x_free;
    const QpStatus status = sequential_initial_set(warm_count);
    if (status != QpStatus::kOptimal) return status;
  }
  for (;;) {
    int k = -1;
    double most_negative = 0.0;
    for (int j = 0; j < q_; ++j) {
      if (is_inequality(w_.active[j].kind) && w_.u_mult[j] < most_negative) {
        most_negative = w_.u_mult[j];
        k = j;
      }
    }
    if (k < 0) break;
    if (w_.iterations >= s_.max_iterations) {
      fill_results(nullptr, 0.0);
      return QpStatus::kIterationLimit;
    }
    const QpActiveConstraint c = w_.active[k];
    drop(k);
    ++w_.iterations;
    double d2sq = 0.0;
    (void)prepare_step(c, &d2sq);
    double ignored = 0.0;
    take_step(-most_negative, &ignored);
  }

  // Goldfarb-Idnani iterations.
  double* u = w_.u_mult.data();
  for (;;) {
    QpActiveConstraint c{};
    if (!select_violated(&c)) {
      fill_results(nullptr, 0.0);
      return QpStatus::kOptimal;
    }
    if (w_.iterations >= s_.max_iterations) {
      fill_results(nullptr, 0.0);
      return QpStatus::kIterationLimit;
    }
    const double b = rhs(c);
    double u_plus = 0.0;
    for (;;) {
      double d2sq = 0.0;
      const bool dependent = !prepare_step(c, &d2sq);
      double t1 = kInf;
      const int k = blocking_constraint(&t1);
      double t = t1;
      bool full = false;
      if (!dependent) {
        const double s = dot_normal(c, w_.x.data()) - b;
        const double t2 = s < 0.0 ? -s / d2sq : 0.0;
        if (t2 <= t1) {
          t = t2;
          full = true;
        }
      } else if (k < 0) {
        // n is a combination of working-set normals with nonpositive inequality weights and
        // is violated: a Farkas certificate of primal infeasibility.
        fill_results(&c, u_plus);
        return QpStatus::kInfeasible;
      }
      if (dependent) {
        // Dual step only: x does not move.
        double* r = w_.r_step.data();
        for (int j = 0; j < q_; ++j) u[j] -= t * r[j];
        u_plus += t;
      } else {
        take_step(t, &u_plus);
      }
      for (int j = 0; j < q_; ++j) {
        if (is_inequality(w_.active[j].kind) && u[j] < 0.0) u[j] = 0.0;
      }
      if (full) {
        add(c, u_plus);
        ++w_.iterations;
        break;
      }
      drop(k);
      ++w_.iterations;
      if (w_.iterations >= s_.max_iterations) {
        fill_results(&c, u_plus);
        return QpStatus::kIterationLimit;
      }
    }
  }
}

QpStatus validate(const QpProblem& p) {
  if (p.n < 1 || p.n > kQpMaxVariables || p.me < 0 || p.me > kQpMaxEqualities || p.mi < 0 ||
      p.mi > kQpMaxInequalities) {
    return QpStatus::kBadDimensions;
  }
  if (p.H.rows() != p.n || p.H.cols() != p.n || p.g.size() != p.n || p.x_lower.size() != p.n ||
      p.x_upper.size() != p.n || p.A_eq.rows() != p.me || (p.me > 0 && p.A_eq.cols() != p.n) ||
      p.b_eq.size() != p.me || p.C.rows() != p.mi || (p.mi > 0 && p.C.cols() != p.n) ||
      p.l.size() != p.mi || p.u.size() != p.mi) {
    return QpStatus::kBadDimensions;
  }
  if (!all_finite(p.H.data(), p.n * p.n) || !all_finite(p.g.data(), p.n) ||
      !all_finite(p.A_eq.data(), p.me * p.n) || !all_finite(p.b_eq.data(), p.me) ||
      !all_finite(p.C.data(), p.mi * p.n) || any_nan(p.l.data(), p.mi) ||
      any_nan(p.u.data(), p.mi) || any_nan(p.x_lower.data(), p.n) ||
      any_nan(p.x_upper.data(), p.n)) {
    return QpStatus::kNanInput;
  }
  for (int i = 0; i < p.mi; ++i) {
    if (p.l[i] > p.u[i] || p.l[i] == kInf || p.u[i] == -kInf) {
      return QpStatus::kInconsistentBounds;
    }
  }
  for (int j = 0; j < p.n; ++j) {
    if (p.x_lower[j] > p.x_upper[j] || p.x_lower[j] == kInf || p.x_upper[j] == -kInf) {
      return QpStatus::kInconsistentBounds;
    }
  }
  return QpStatus::kOptimal;
}

}  // namespace

QpStatus solve_qp(const QpProblem& problem, const QpSettings& settings, QpWorkspace& workspace) {
  // Keep the previous working set before it is overwritten.
  int warm_count = 0;
  if (settings.warm_start) {
    const int cap = kQpMaxEqualities + kQpMaxVariables;
    warm_count = workspace.active_count;
    if (warm_count < 0) warm_count = 0;
    if (warm_count > cap) warm_count = cap;
    for (int i = 0; i < warm_count; ++i) workspace.warm[i] = workspace.active[i];
  }
  workspace.active_count = 0;
  workspace.iterations = 0;
  workspace.objective = 0.0;
  const QpStatus input_status = validate(problem);
  if (input_status != QpStatus::kOptimal) {
    const int n = problem.n >= 0 && problem.n <= kQpMaxVariables ? problem.n : 0;
    workspace.x.setZero(n);
    workspace.y_eq.setZero(0);
    workspace.z_in.setZero(0);
    workspace.z_bound.setZero(0);
    return input_status;
  }
  GiSolver solver(problem, settings, workspace);
  const QpStatus status = solver.run(warm_count);
  if (status == QpStatus::kNotPositiveDefinite) {
    workspace.x.setZero(problem.n);
    workspace.y_eq.setZero(problem.me);
    workspace.z_in.setZero(problem.mi);
    workspace.z_bound.setZero(problem.n);
    workspace.active_count = 0;
  }
  return status;
}

}  // namespace wbc
