#include "balance/lp_projection_sweep.hpp"

#include <cmath>
#include <numbers>

#include "lp_internal.hpp"

namespace balance {
namespace {

using lp_detail::column_dot;
using lp_detail::StepResult;

// Reduced costs of the two objectives min -x_a and min -x_b for the current basis.
void compute_sweep_costs(LpWorkspace& ws, int col_a, int col_b) {
  const int n = lp_detail::total_vars(ws);
  double* targets[2] = {ws.sweep_d1, ws.sweep_d2};
  const int cols[2] = {col_a, col_b};
  for (int o = 0; o < 2; ++o) {
    for (int i = 0; i < ws.rows; ++i) ws.basic_cost[i] = ws.basis[i] == cols[o] ? -1.0 : 0.0;
    lp_detail::compute_duals(ws);
    double* d = targets[o];
    for (int j = 0; j < n; ++j) {
      if (ws.state[j] == VarState::kBasic) {
        d[j] = 0.0;
        continue;
      }
      d[j] = (j == cols[o] ? -1.0 : 0.0) - column_dot(ws, j, ws.dual);
    }
  }
}

// After a pivot on row r (inverse already updated): d_j -= d_q * (row r of B^-1) . a_j.
void update_sweep_costs(LpWorkspace& ws, int q, int r) {
  const int m = ws.rows;
  const int n = lp_detail::total_vars(ws);
  for (int k = 0; k < m; ++k)
    ws.rho[k] = ws.binv[r + static_cast<std::size_t>(k) * static_cast<std::size_t>(m)];
  const double d1q = ws.sweep_d1[q], d2q = ws.sweep_d2[q];
  lp_detail::row_product(ws, ws.rho, ws.pivot_row);
  for (int j = 0; j < n; ++j) {
    if (ws.state[j] == VarState::kBasic || ws.state[j] == VarState::kFixed) continue;
    const double t = ws.pivot_row[j];
    ws.sweep_d1[j] -= d1q * t;
    ws.sweep_d2[j] -= d2q * t;
  }
  ws.sweep_d1[q] = 0.0;
  ws.sweep_d2[q] = 0.0;
}

// The entering choice of one sweep step: variable q (-1: none) moving in direction dir, of
// class cls (below) with its score and its (a, b) = sign-adjusted (reduced cost, derivative).
struct SweepChoice {
  int q = -1, dir = 0, cls = 3;
  double score = 0.0, a = 0.0, b = 0.0;
};

SweepChoice choose_entering(const LpWorkspace& ws, double theta, double dual_tol) {
  const int n = lp_detail::total_vars(ws);
  const double ct = std::cos(theta), sn = std::sin(theta);
  // Pick the nonbasic variable whose reduced cost leaves its optimal sign first as theta grows.
  // Candidates in three classes: 0 = reduced cost already of the wrong sign (enter now,
  // Dantzig on the violation), 1 = exits at D = 0 (the optimum slides along a polygon edge:
  // Dantzig on the derivative), 2 = exits at D in (0, pi], the smallest D wins. D is compared
  // without trigonometry: D is the angle of (-b, a) in the upper half-plane.
  SweepChoice best;
  for (int j = 0; j < n; ++j) {
    const VarState s = ws.state[j];
    if (s == VarState::kBasic || s == VarState::kFixed) continue;
    const double d1 = ws.sweep_d1[j], d2 = ws.sweep_d2[j];
    const double alpha = ct * d1 + sn * d2;  // reduced cost at theta
    const double beta = -sn * d1 + ct * d2;  // its derivative with respect to theta
    double a, b;
    int jdir;
    if (s == VarState::kFree) {
      if (std::fabs(alpha) <= dual_tol && std::fabs(beta) <= dual_tol) continue;
      jdir = (std::fabs(alpha) > dual_tol) ? (alpha < 0.0 ? 1 : -1) : (beta > 0.0 ? -1 : 1);
      a = -std::fabs(alpha);
      b = -std::fabs(beta);
      if (a >= -dual_tol) a = 0.0;
    } else {
      const double sigma = (s == VarState::kAtLower) ? 1.0 : -1.0;
      a = sigma * alpha;  // >= 0 while the basis is optimal
      b = sigma * beta;
      jdir = (s == VarState::kAtLower) ? 1 : -1;
    }
    int cls;
    double score = 0.0;
    if (a < -dual_tol) {
      cls = 0;
      score = -a;
    } else if (a <= dual_tol && b < -dual_tol) {
      cls = 1;
      score = -b;
    } else {
      if (a <= dual_tol || a * a + b * b <= dual_tol * dual_tol) continue;
      cls = 2;
    }
    if (cls > best.cls) continue;
    bool better;
    if (cls < best.cls)
      better = true;
    else if (cls < 2)
      better = score > best.score;
    else
      better = a * best.b - best.a * b > 0.0;  // angle(-b, a) < angle(-best.b, best.a)
    if (!better) continue;
    best.cls = cls;
    best.score = score;
    best.a = a;
    best.b = b;
    best.q = j;
    best.dir = jdir;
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
  while (steps < st.max_iterations) {
    const SweepChoice best = choose_entering(ws, theta, dual_tol);
    const int q = best.q, dir = best.dir;
    if (q < 0) break;  // no basis change for the rest of the turn: a single-point projection
    const double delta = best.cls == 2 ? std::atan2(best.a, -best.b) : 0.0;
    // Pivots at a full turn only revisit the first edge.
    if (theta + delta >= two_pi - 1e-9) break;
    theta += delta;
    if (best.cls > 0) {
      // At a breakpoint the entering reduced cost is zero at theta by definition; what is left
      // of it is rounding (or up to dual_tol for an edge, class 1). Remove it: the pivot divides
      // it by the pivot element, and a tiny pivot turns it into a wrong-sign reduced cost of
      // the leaving variable, which re-enters at the same theta (class 0) and undoes the pivot,
      // forever (an edge of a few um whose normal is within dual_tol of theta).
      const double c = std::cos(theta), s = std::sin(theta);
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
    if (leave >= 0) update_sweep_costs(ws, q, leave);
    if (ws.pivots_since_refactor >= st.refactor_interval) {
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
