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

}  // namespace wbc::qp_detail
