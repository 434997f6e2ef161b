#include "balance/lp_projection_sweep.hpp"

#include <cmath>
#include <numbers>

#include "lp_internal.hpp"

namespace balance {
namespace {

using lp_detail::StepResult;

// Reduced costs of the two objectives min -x_a and min -x_b for the current basis.
void compute_sweep_costs(LpWorkspace& ws, int col_a, int col_b) {
  const int n = lp_detail::total_vars(ws);
  double* targets[2] = {ws.sweep_d1, ws.sweep_d2};
  const int cols[2] = {col_a, col_b};
  for (int o = 0; o < 2; ++o) {
    for (int i = 0; i < ws.rows; ++i) ws.basic_cost[i] = ws.basis[i] == cols[o] ? -1.0 : 0.0;
    lp_detail::compute_duals(ws);
    lp_detail::price_columns(ws, ws.dual, ws.pivot_row);
    double* d = targets[o];
    for (int j = 0; j < n; ++j) {
      if (ws.state[j] == VarState::kBasic) {
        d[j] = 0.0;
        continue;
      }
      const double aty = j < ws.cols ? ws.pivot_row[j] : -ws.dual[j - ws.cols];
      d[j] = (j == cols[o] ? -1.0 : 0.0) - aty;
    }
  }
}

// The entering choice of one sweep step: variable q (-1: none) moving in direction dir, of
// class cls (below) with its score and its (a, b) = sign-adjusted (reduced cost, derivative).
struct SweepChoice {
  int q = -1, dir = 0, cls = 3;
  double score = 0.0, a = 0.0, b = 0.0;
};

// Nonbasic, non-fixed variable j with reduced costs (d1, d2) as a candidate at angle (ct, sn)
// = (cos theta, sin theta). Pick the variable whose reduced cost leaves its optimal sign first
// as theta grows. Candidates in three classes: 0 = reduced cost already of the wrong sign
// (enter now, Dantzig on the violation), 1 = exits at D = 0 (the optimum slides along a
// polygon edge: Dantzig on the derivative), 2 = exits at D in (0, pi], the smallest D wins. D
// is compared without trigonometry: D is the angle of (-b, a) in the upper half-plane.
inline void consider(int j, VarState s, double d1, double d2, double ct, double sn, double dual_tol,
                     SweepChoice& best) {
  const double alpha = ct * d1 + sn * d2;  // reduced cost at theta
  const double beta = -sn * d1 + ct * d2;  // its derivative with respect to theta
  double a, b;
  int jdir;
  if (s == VarState::kFree) {
    if (std::fabs(alpha) <= dual_tol && std::fabs(beta) <= dual_tol) return;
    jdir = (std::fabs(alpha) > dual_tol) ? (alpha < 0.0 ? 1 : -1) : (beta > 0.0 ? -1 : 1);
    a = -std::fabs(alpha);
    b = -std::fabs(beta);
    if (a >= -dual_tol) a = 0.0;
  } else {
    const bool at_lower = s == VarState::kAtLower;
    a = at_lower ? alpha : -alpha;  // >= 0 while the basis is optimal
    b = at_lower ? beta : -beta;
    jdir = at_lower ? 1 : -1;
  }
  int cls;
  double score = 0.0;
  if (a > dual_tol) {
    // The common case: optimal now, a breakpoint ahead. Compared with the best class-2
    // candidate only (a better class wins anyway).
    if (best.cls < 2 || (best.cls == 2 && a * best.b - best.a * b <= 0.0)) return;
    cls = 2;
  } else if (a < -dual_tol) {
    cls = 0;
    score = -a;
  } else if (b < -dual_tol) {
    cls = 1;
    score = -b;
  } else {
    return;
  }
  if (cls > best.cls) return;
  if (cls == best.cls && cls < 2 && !(score > best.score)) return;
  best.cls = cls;
  best.score = score;
  best.a = a;
  best.b = b;
  best.q = j;
  best.dir = jdir;
}

SweepChoice choose_entering(const LpWorkspace& ws, double theta, double dual_tol) {
  const int n = lp_detail::total_vars(ws);
  const double ct = std::cos(theta), sn = std::sin(theta);
  SweepChoice best;
  for (int j = 0; j < n; ++j) {
    const VarState s = ws.state[j];
    if (s == VarState::kBasic || s == VarState::kFixed) continue;
    consider(j, s, ws.sweep_d1[j], ws.sweep_d2[j], ct, sn, dual_tol, best);
  }
  return best;
}

// After a pivot on row r (inverse already updated): d_j -= d_q * (row r of B^-1) . a_j, fused
// with the next entering choice at theta (one pass over the variables instead of two);
// (ct, sn) = (cos theta, sin theta).
SweepChoice update_costs_and_choose(LpWorkspace& ws, int q, int r, double ct, double sn,
                                    double dual_tol) {
  const int m = ws.rows;
  const int cols = ws.cols;
  double* rho = ws.rho;
  for (int k = 0; k < m; ++k)
    rho[k] = ws.binv[r + static_cast<std::size_t>(k) * static_cast<std::size_t>(m)];
  const double d1q = ws.sweep_d1[q], d2q = ws.sweep_d2[q];
  ws.sweep_d1[q] = 0.0;
  ws.sweep_d2[q] = 0.0;
  double* d1 = ws.sweep_d1;
  double* d2 = ws.sweep_d2;
  const VarState* state = ws.state;
  const double* pivot_row = ws.pivot_row;
  lp_detail::price_columns(ws, rho, ws.pivot_row);
  SweepChoice best;
  for (int j = 0; j < cols; ++j) {
    const VarState s = state[j];
    if (s == VarState::kBasic || s == VarState::kFixed) continue;
    const double t = pivot_row[j];
    const double v1 = d1[j] - d1q * t, v2 = d2[j] - d2q * t;
    d1[j] = v1;
    d2[j] = v2;
    consider(j, s, v1, v2, ct, sn, dual_tol, best);
  }
  for (int i = 0; i < m; ++i) {
    const int j = cols + i;
    const VarState s = state[j];
    if (s == VarState::kBasic || s == VarState::kFixed) continue;
    const double t = -rho[i];
    const double v1 = d1[j] - d1q * t, v2 = d2[j] - d2q * t;
    d1[j] = v1;
    d2[j] = v2;
    consider(j, s, v1, v2, ct, sn, dual_tol, best);
  }
  return best;
}

// Appends (xa, xb) to vertices unless it repeats the last one. False (overflow set) if full.
bool record_vertex(double xa, double xb, Eigen::Vector2d* vertices, int max_vertices,
                   ProjectionSweepInfo& out) {
  if (out.vertex_count > 0) {
    const Eigen::Vector2d& last = vertices[out.vertex_count - 1];
    const double scale = 1.0 + std::fabs(xa) + std::fabs(xb);
    if (std::fabs(last.x() - xa) + std::fabs(last.y() - xb) <= 1e-12 * scale) return true;
  }
  if (out.vertex_count >= max_vertices) {
    out.overflow = true;
    return false;
  }
  vertices[out.vertex_count++] = Eigen::Vector2d(xa, xb);
  return true;
}

// Drops closing duplicates of the first vertex.
void drop_closing_duplicates(const Eigen::Vector2d* vertices, ProjectionSweepInfo& out) {
  while (out.vertex_count > 1) {
    const Eigen::Vector2d& f = vertices[0];
    const Eigen::Vector2d& l = vertices[out.vertex_count - 1];
    if ((f - l).lpNorm<1>() <= 1e-12 * (1.0 + f.lpNorm<1>())) {
      out.vertex_count--;
    } else {
      break;
    }
  }
}

}  // namespace

ProjectionSweepInfo lp_sweep_projection(LpWorkspace& ws, int col_a, int col_b,
                                        Eigen::Vector2d* vertices, int max_vertices,
                                        const LpSettings& st) {
  ProjectionSweepInfo out;
  if (!ws.structure_final || col_a < 0 || col_b < 0 || col_a >= ws.cols || col_b >= ws.cols ||
      col_a == col_b || max_vertices < 1) {
    out.status = LpStatus::kInvalidInput;
    return out;
  }
  for (int j = 0; j < ws.cols; ++j) ws.cost[j] = 0.0;
  ws.cost[col_a] = -1.0;
  const LpInfo first = lp_solve(ws, st);
  out.pivots = first.iterations;
  if (first.status != LpStatus::kOptimal) {
    out.status = first.status;
    return out;
  }
  compute_sweep_costs(ws, col_a, col_b);

  (void)record_vertex(ws.x[col_a], ws.x[col_b], vertices, max_vertices, out);

  const double two_pi = 2.0 * std::numbers::pi;
  const double dual_tol = st.dual_tolerance;
  double theta = 0.0;
  int degenerate_run = 0;
  int steps = 0;
  SweepChoice next;  // the choice made with the last cost update, if valid
  bool have_next = false;
  while (steps < st.max_iterations) {
    const SweepChoice best = have_next ? next : choose_entering(ws, theta, dual_tol);
    have_next = false;
    const int q = best.q, dir = best.dir;
    if (q < 0) break;  // no basis change for the rest of the turn: a single-point projection
    const double delta = best.cls == 2 ? std::atan2(best.a, -best.b) : 0.0;
    // Pivots at a full turn only revisit the first edge.
    if (theta + delta >= two_pi - 1e-9) break;
    theta += delta;
    const double c = std::cos(theta), s = std::sin(theta);  // once per step
    if (best.cls > 0) {
      // At a breakpoint the entering reduced cost is zero at theta by definition; what is left
      // of it is rounding (or up to dual_tol for an edge, class 1). Remove it: the pivot divides
      // it by the pivot element, and a tiny pivot turns it into a wrong-sign reduced cost of
      // the leaving variable, which re-enters at the same theta (class 0) and undoes the pivot,
      // forever (an edge of a few um whose normal is within dual_tol of theta).
      const double alpha_q = c * ws.sweep_d1[q] + s * ws.sweep_d2[q];
      ws.sweep_d1[q] -= alpha_q * c;
      ws.sweep_d2[q] -= alpha_q * s;
    }
    int leave = -1;
    const bool bland = degenerate_run > st.degenerate_pivots_before_bland;
    const StepResult res =
        lp_detail::pivot_entering(ws, st, q, dir, false, bland, &degenerate_run, &leave);
    ++steps;
    if (res == StepResult::kRefactored) {
      compute_sweep_costs(ws, col_a, col_b);
      continue;
    }
    if (res == StepResult::kUnbounded) {
      out.status = LpStatus::kUnbounded;
      return out;
    }
    if (res == StepResult::kNumerical) {
      out.status = LpStatus::kNumericalFailure;
      return out;
    }
    out.pivots++;
    if (ws.pivots_since_refactor < st.refactor_interval) {
      if (leave >= 0) {
        next = update_costs_and_choose(ws, q, leave, c, s, dual_tol);
        have_next = true;
      }
    } else {
      if (!lp_detail::refactor(ws)) {
        out.status = LpStatus::kNumericalFailure;
        return out;
      }
      lp_detail::compute_basic_values(ws);
      compute_sweep_costs(ws, col_a, col_b);
    }
    if (!record_vertex(ws.x[col_a], ws.x[col_b], vertices, max_vertices, out)) {
      out.status = LpStatus::kCapacityExceeded;
      return out;
    }
  }
  if (steps >= st.max_iterations) {
    out.status = LpStatus::kIterationLimit;
    return out;
  }
  drop_closing_duplicates(vertices, out);
  out.status = LpStatus::kOptimal;
  return out;
}

}  // namespace balance
