// Goldfarb-Idnani dual active-set QP solver: statuses, problem sizing, input checks, the
// active-set loop and its results. The method and the split into files: qp_gi_solver.hpp.
#include "wbc/qp_solver.hpp"

#include <cmath>

#include "balance/problem.hpp"
#include "qp_gi_solver.hpp"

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

bool QpProblem::size_members(int n_variables, int n_equalities, int n_inequalities,
                             bool zero_rows) {
  if (n_variables < 0 || n_variables > kQpMaxVariables || n_equalities < 0 ||
      n_equalities > kQpMaxEqualities || n_inequalities < 0 ||
      n_inequalities > kQpMaxInequalities) {
    return false;
  }
  n = n_variables;
  me = n_equalities;
  mi = n_inequalities;
  g.setZero(n);
  if (zero_rows) {
    A_eq.setZero(me, n);
    C.setZero(mi, n);
  } else {
    A_eq.resize(me, n);
    C.resize(mi, n);
  }
  b_eq.setZero(me);
  l.setConstant(mi, -balance::kInfinity);
  u.setConstant(mi, balance::kInfinity);
  x_lower.setConstant(n, -balance::kInfinity);
  x_upper.setConstant(n, balance::kInfinity);
  return true;
}

bool QpProblem::resize(int n_variables, int n_equalities, int n_inequalities, bool zero_rows) {
  if (!size_members(n_variables, n_equalities, n_inequalities, zero_rows)) return false;
  H.setZero(n, n);
  h_blocks = n > 0 ? 1 : 0;
  h_block_end[0] = n;
  h_zero_extent_ = n * n;
  return true;
}

bool QpProblem::resize_block_diagonal(int n_variables, int n_equalities, int n_inequalities,
                                      const int* block_end, int blocks, bool zero_rows) {
  if (blocks < 0 || blocks > kQpMaxVariables || (blocks == 0) != (n_variables == 0)) return false;
  for (int b = 0; b < blocks; ++b) {
    const int begin = b > 0 ? block_end[b - 1] : 0;
    if (block_end[b] <= begin) return false;
  }
  if (blocks > 0 && block_end[blocks - 1] != n_variables) return false;
  const int previous_n = n;
  if (!size_members(n_variables, n_equalities, n_inequalities, zero_rows)) return false;
  // H's storage (fixed capacity, column-major with the leading dimension = rows) is zero on its
  // first h_zero_extent_ entries except inside the previous call's blocks (nothing writes
  // outside them): zeroing those blocks, in the previous layout, zeroes all of them, and only
  // the entries beyond are left to zero when H grows.
  const bool kept_zero = h_zero_extent_ > 0 && H.rows() == previous_n && H.cols() == previous_n &&
                         h_blocks >= 1 && h_block_end[h_blocks - 1] == previous_n;
  if (kept_zero) {
    for (int b = 0; b < h_blocks; ++b) {
      const int begin = b > 0 ? h_block_end[b - 1] : 0;
      H.block(begin, begin, h_block_end[b] - begin, h_block_end[b] - begin).setZero();
    }
  } else {
    h_zero_extent_ = 0;
  }
  H.resize(n, n);  // the storage does not move (fixed capacity)
  if (n * n > h_zero_extent_) {
    Eigen::Map<Eigen::VectorXd>(H.data() + h_zero_extent_, n * n - h_zero_extent_).setZero();
    h_zero_extent_ = n * n;
  }
  h_blocks = blocks;
  for (int b = 0; b < blocks; ++b) h_block_end[b] = block_end[b];
  return true;
}

namespace qp_detail {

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

// Columns from the first to the last nonzero of the normal of c: the count (0 for a zero row),
// and the first in *first (n for a zero row).
int GiSolver::support_width(QpActiveConstraint c, int* first_column) const {
  if (is_bound(c.kind)) {
    *first_column = c.index;
    return 1;
  }
  const bool eq = c.kind == QpConstraintKind::kEquality;
  int first = n_, last = -1;
  for (int j = 0; j < n_; ++j) {
    const double v = eq ? p_.A_eq(c.index, j) : p_.C(c.index, j);
    if (v != 0.0) {
      if (first == n_) first = j;
      last = j;
    }
  }
  *first_column = first;
  return last >= first ? last - first + 1 : 0;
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
    // From the second call of a solve on (when the QP iterates), only the rows of each column's
    // nonzeros: the products skipped are exact zeros, and adding a zero to cx[i] (never -0: it
    // starts at +0) leaves it unchanged. Finding the rows costs about two full products.
    if (violated_calls_++ == 1) {
      for (int j = 0; j < n_; ++j) {
        const double* col = cd + static_cast<std::ptrdiff_t>(j) * mi;
        int first = 0, end = mi;
        while (first < end && col[first] == 0.0) ++first;
        while (end > first && col[end - 1] == 0.0) --end;
        w_.c_first[j] = first;
        w_.c_end[j] = end;
      }
    }
    if (violated_calls_ > 1) {
      for (int j = 0; j < n_; ++j) {
        const double xj = x[j];
        if (xj == 0.0) continue;
        const double* col = cd + static_cast<std::ptrdiff_t>(j) * mi;
        const int first = w_.c_first[j], end = w_.c_end[j];
        if (end > first) axpy(xj, col + first, cx + first, end - first);
      }
    } else {
      for (int j = 0; j < n_; ++j) {
        const double xj = x[j];
        if (xj == 0.0) continue;
        const double* col = cd + static_cast<std::ptrdiff_t>(j) * mi;
        axpy(xj, col, cx, mi);
      }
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
  double best = balance::kInfinity;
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

// Sizes the scratch vectors, factorises H, computes the row norms and the unconstrained
// minimiser x = -H^-1 g with an empty working set.
QpStatus GiSolver::start() {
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
      MutMap(rn, mi) += ConstMap(col, mi).cwiseAbs2();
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
  return QpStatus::kOptimal;
}

QpStatus GiSolver::initial_working_set(int warm_count) {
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
    if (k < 0) return QpStatus::kOptimal;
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
}

QpStatus GiSolver::iterate() {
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
      double t1 = balance::kInfinity;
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

QpStatus GiSolver::run(int warm_count) {
  const QpStatus start_status = start();
  if (start_status != QpStatus::kOptimal) return start_status;
  const QpStatus initial_status = initial_working_set(warm_count);
  if (initial_status != QpStatus::kOptimal) return initial_status;
  return iterate();
}

}  // namespace qp_detail

namespace {

using qp_detail::GiSolver;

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

// H inside its declared diagonal blocks (the solver reads nothing else of it); all of H when
// the declaration does not describe this size.
bool h_finite(const QpProblem& p) {
  const int n = p.n;
  if (p.h_blocks < 1 || p.h_blocks > n || p.h_block_end[p.h_blocks - 1] != n)
    return all_finite(p.H.data(), n * n);
  int begin = 0;
  for (int b = 0; b < p.h_blocks; ++b) {
    const int end = p.h_block_end[b];
    if (end <= begin) return all_finite(p.H.data(), n * n);
    for (int j = begin; j < end; ++j)
      if (!all_finite(p.H.data() + static_cast<std::ptrdiff_t>(j) * n + begin, end - begin))
        return false;
    begin = end;
  }
  return true;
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
  if (!h_finite(p) || !all_finite(p.g.data(), p.n) || !all_finite(p.A_eq.data(), p.me * p.n) ||
      !all_finite(p.b_eq.data(), p.me) || !all_finite(p.C.data(), p.mi * p.n) ||
      any_nan(p.l.data(), p.mi) || any_nan(p.u.data(), p.mi) || any_nan(p.x_lower.data(), p.n) ||
      any_nan(p.x_upper.data(), p.n)) {
    return QpStatus::kNanInput;
  }
  for (int i = 0; i < p.mi; ++i) {
    if (p.l[i] > p.u[i] || p.l[i] == balance::kInfinity || p.u[i] == -balance::kInfinity) {
      return QpStatus::kInconsistentBounds;
    }
  }
  for (int j = 0; j < p.n; ++j) {
    if (p.x_lower[j] > p.x_upper[j] || p.x_lower[j] == balance::kInfinity ||
        p.x_upper[j] == -balance::kInfinity) {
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
