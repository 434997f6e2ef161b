// Initial working set of the Goldfarb-Idnani solver (see qp_gi_solver.hpp): the equalities and
// the usable constraints of the previous solve's working set (warm start).
#include <cmath>

#include "qp_gi_solver.hpp"

namespace wbc::qp_detail {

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
  // Stable insertion sort by support width (deterministic order), with each first column.
  int* first = w_.initial_first;
  for (int i = 0; i < count; ++i) width[i] = support_width(list[i], &first[i]);
  for (int i = 1; i < count; ++i) {
    const QpActiveConstraint c = list[i];
    const int key = width[i];
    const int key_first = first[i];
    int k = i;
    for (; k > 0 && width[k - 1] > key; --k) {
      list[k] = list[k - 1];
      width[k] = width[k - 1];
      first[k] = first[k - 1];
    }
    list[k] = c;
    width[k] = key;
    first[k] = key_first;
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
  // The wide normals (over more than half the variables, sorted last: the floating-base
  // dynamics rows, over every block) fill J: after the first of their reflectors the columns of
  // J are full. They are added in batches (add_wide_batch) instead of one reflector at a time.
  int wide_begin = count;
  while (wide_begin > 0 && 2 * width[wide_begin - 1] > n_) --wide_begin;
  for (int i = 0; i < count; ++i) {
    if (i >= wide_begin && count - i >= 2) {
      const int k = count - i < QpWorkspace::kWideBatch ? count - i : QpWorkspace::kWideBatch;
      if (!add_wide_batch(list + i, first + i, width + i, k, res)) return false;
      i += k - 1;
      continue;
    }
    const QpActiveConstraint c = list[i];
    compute_d_in(c, w_.d.data(), first[i], first[i] + width[i]);
    const double* d = w_.d.data();
    const double s1 = q_ > 0 ? ConstMap(d, q_).squaredNorm() : 0.0;
    const double s2 = q_ < n_ ? ConstMap(d + q_, n_ - q_).squaredNorm() : 0.0;
    if (!(s2 > tol * tol * (s1 + s2)) || s2 == 0.0) {
      if (c.kind == QpConstraintKind::kEquality) return false;
      continue;
    }
    res[q_] = rhs(c) - initial_residual(c);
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

// n^T x0 of c from the products block_initial_set computed (w_.ax, w_.cx; x0 in w_.x).
double GiSolver::initial_residual(QpActiveConstraint c) const {
  switch (c.kind) {
    case QpConstraintKind::kEquality:
      return w_.ax[c.index];
    case QpConstraintKind::kLower:
      return w_.cx[c.index];
    case QpConstraintKind::kUpper:
      return -w_.cx[c.index];
    case QpConstraintKind::kBoundLower:
      return w_.x[c.index];
    case QpConstraintKind::kBoundUpper:
      return -w_.x[c.index];
  }
  return 0.0;
}

// Adds `count` (<= kWideBatch) wide normals to the working set at once, as add_householder
// would one by one but in compact WY form (Schreiber and Van Loan, 1989): all d = J^T n are
// computed first, on J before any of them fills it; the reflectors P_r = I - tau_r v_r v_r^T
// (no column swap: the normals are dense anyway) are found and applied to the batch's
// remaining d only (O(n) each); then J <- J P_1 ... P_k = J - (J V T) V^T in one rank-k
// product, instead of k rank-1 passes over the filled J. A dependent normal is skipped as in
// the sequential pass; a dependent equality returns false.
bool GiSolver::add_wide_batch(const QpActiveConstraint* batch, const int* first, const int* width,
                              int count, double* res) {
  const int n = n_;
  const int q0 = q_;
  double* dd = w_.wide_d.data();
  double* vv = w_.wide_v.data();
  double* ww = w_.wide_w.data();
  const std::ptrdiff_t ld = kQpMaxVariables;  // leading dimension of the batch matrices
  auto& t = w_.wide_t;
  for (int m = 0; m < count; ++m)
    compute_d_in(batch[m], dd + m * ld, first[m], first[m] + width[m]);
  const double tol = s_.dependency_tolerance;
  int r = 0;  // reflectors so far; reflector r acts on columns q0 + r ..
  unsigned flipped = 0;
  for (int m = 0; m < count; ++m) {
    const QpActiveConstraint c = batch[m];
    double* e = dd + m * ld;
    const int q = q_;
    const double s1 = q > 0 ? ConstMap(e, q).squaredNorm() : 0.0;
    const double s2 = q < n ? ConstMap(e + q, n - q).squaredNorm() : 0.0;
    if (!(s2 > tol * tol * (s1 + s2)) || s2 == 0.0) {
      if (c.kind == QpConstraintKind::kEquality) return false;
      continue;
    }
    res[q] = rhs(c) - initial_residual(c);
    const double x1 = e[q];
    const double norm = std::sqrt(s2);
    const double alpha = x1 > 0.0 ? -norm : norm;
    const double tau = 1.0 / (alpha * (alpha - x1));  // 2 / |v|^2
    double* v = vv + r * ld;
    for (int i = q0; i < q; ++i) v[i] = 0.0;
    v[q] = x1 - alpha;
    for (int i = q + 1; i < n; ++i) v[i] = e[i];
    // The remaining normals of the batch: f <- P_r f.
    for (int m2 = m + 1; m2 < count; ++m2) {
      double* f = dd + m2 * ld;
      const double sf = tau * dot(v + q, f + q, n - q);
      axpy(-sf, v + q, f + q, n - q);
    }
    // T(0:r, r) = -tau T(0:r, 0:r) V(:, 0:r)^T v, T(r, r) = tau.
    for (int s = 0; s < r; ++s) t(s, r) = dot(vv + s * ld + q, v + q, n - q);
    for (int s = 0; s < r; ++s) {
      double sum = 0.0;
      for (int k = s; k < r; ++k) sum += t(s, k) * t(k, r);
      t(s, r) = -tau * sum;
    }
    t(r, r) = tau;
    // Positive diagonal of R: column q of J changes sign (after the product below; P_r' for
    // r' > r leaves column q alone, so the order does not matter).
    double h = alpha;
    if (h < 0.0) {
      h = -h;
      flipped |= 1u << r;
      for (int m2 = m + 1; m2 < count; ++m2) dd[m2 * ld + q] = -dd[m2 * ld + q];
    }
    double* d = w_.d.data();
    for (int i = 0; i < q; ++i) d[i] = e[i];
    d[q] = h;
    add(c, 0.0);
    ++r;
  }
  if (r == 0) return true;
  // Columns q0.. of J where V has a nonzero row, and the rows they span.
  int lo = n, hi = 0;
  for (int j = q0; j < n; ++j) {
    bool touched = false;
    for (int s = 0; s < r && !touched; ++s) touched = vv[s * ld + j] != 0.0;
    w_.support[j] = touched ? 1 : 0;
    if (!touched) continue;
    if (jfirst(j) < lo) lo = jfirst(j);
    if (jend(j) > hi) hi = jend(j);
  }
  if (hi <= lo) return true;
  // W = J V over the block-structured columns (each over its own rows), then W <- W T.
  for (int s = 0; s < r; ++s)
    for (int i = lo; i < hi; ++i) ww[s * ld + i] = 0.0;
  for (int j = q0; j < n; ++j) {
    if (w_.support[j] == 0 || jend(j) <= jfirst(j)) continue;
    const double* jc = jcol(j);
    for (int s = 0; s < r; ++s) {
      const double a = vv[s * ld + j];
      if (a != 0.0) axpy(a, jc + jfirst(j), ww + s * ld + jfirst(j), jend(j) - jfirst(j));
    }
  }
  for (int s = r - 1; s >= 0; --s) {
    double* wc = ww + s * ld;
    for (int i = lo; i < hi; ++i) wc[i] *= t(s, s);
    for (int k = 0; k < s; ++k) axpy(t(k, s), ww + k * ld + lo, wc + lo, hi - lo);
  }
  // J(lo:hi, q0:n) -= W V(q0:n, :)^T: one rank-r product.
  using Strided = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  using ConstStrided = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Strided jm(jcol(q0) + lo, hi - lo, n - q0, Eigen::OuterStride<>(n));
  const ConstStrided wm(ww + lo, hi - lo, r, Eigen::OuterStride<>(ld));
  const ConstStrided vm(vv + q0, n - q0, r, Eigen::OuterStride<>(ld));
  jm.noalias() -= wm * vm.transpose();
  for (int j = q0; j < n; ++j) {
    if (w_.support[j] == 0) continue;
    w_.j_first[j] = lo;
    w_.j_rows[j] = hi;
  }
  for (int s = 0; s < r; ++s) {
    if ((flipped & (1u << s)) == 0) continue;
    double* jq = jcol(q0 + s);
    for (int i = jfirst(q0 + s); i < jend(q0 + s); ++i) jq[i] = -jq[i];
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

}  // namespace wbc::qp_detail
