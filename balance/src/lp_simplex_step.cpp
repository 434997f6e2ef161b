// The simplex step of lp_solver.cpp's solve loop: the phase's basic costs, the pricing
// (Dantzig, Bland's rule against cycling), the ratio test and the pivot.
#include <cmath>
#include <cstring>

#include "lp_internal.hpp"

namespace balance {
namespace lp_detail {

// Sets the basic costs of the phase the basis is in and returns true for phase 1: +-1 for the
// basic variables outside their bounds (beyond the tolerance; the sum of infeasibilities), else
// the true costs. One pass when the phase is the one expected (that of the last iteration).
bool set_basic_costs(LpWorkspace& ws, bool expect_phase1) {
  const int m = ws.rows;
  const double* lo = ws.lower_relaxed;
  const double* hi = ws.upper_relaxed;
  auto phase1_costs = [&] {
    bool infeasible = false;
    for (int i = 0; i < m; ++i) {
      const int j = ws.basis[i];
      const double xj = ws.x[j];
      double c = 0.0;
      if (xj < lo[j])
        c = -1.0;
      else if (xj > hi[j])
        c = 1.0;
      ws.basic_cost[i] = c;
      infeasible |= c != 0.0;
    }
    return infeasible;
  };
  if (expect_phase1 && phase1_costs()) return true;
  // The largest violation of a relaxed bound (> 0 for x < lo or x > hi; a NaN, from x or from
  // inf - inf, is passed over, as those comparisons are false).
  double violation = 0.0;
  for (int i = 0; i < m; ++i) {
    const int j = ws.basis[i];
    const double xj = ws.x[j];
    const double below = lo[j] - xj, above = xj - hi[j];
    violation = below > violation ? below : violation;
    violation = above > violation ? above : violation;
    ws.basic_cost[i] = ws.cost[j];  // 0 for the logicals (lp_begin)
  }
  return violation > 0.0 && phase1_costs();
}

// The bound that limits basic variable i moving at rate delta. Phase 1: an infeasible variable
// stops at the bound it violates (it becomes feasible there), so the sum of infeasibilities
// decreases monotonically; moving further away from feasibility is not limited.
inline bool ratio_bound(const LpWorkspace& ws, int i, double delta, bool phase1, double tol,
                        double* bound, bool* to_upper) {
  const int j = ws.basis[i];
  const double xj = ws.x[j], lo = ws.lower[j], hi = ws.upper[j];
  if (phase1 && xj < lo - feas_tol(tol, lo)) {
    if (delta < 0.0) return false;
    *bound = lo;
    *to_upper = false;
    return true;
  }
  if (phase1 && xj > hi + feas_tol(tol, hi)) {
    if (delta > 0.0) return false;
    *bound = hi;
    *to_upper = true;
    return true;
  }
  *to_upper = delta > 0.0;
  *bound = *to_upper ? hi : lo;
  return std::isfinite(*bound);
}

// Two doubles, GCC's vector extension (SSE2 on x86-64, NEON on aarch64): the pricing pass below
// is written with it because the compiler does not vectorise a max reduction on its own.
using Double2 = double __attribute__((vector_size(16)));
inline Double2 load2(const double* p) {
  Double2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store2(double* p, Double2 v) { std::memcpy(p, &v, sizeof v); }

// Dantzig pricing over the nonbasic variables: the entering variable q with the largest |d_j|
// above the tolerance among those whose state lets them move against the sign of d_j (first
// index on ties), its direction in *dir; -1 if none, and then every reduced cost is stored (those
// of basic columns too: the solve sets them to 0; the last pricing of a solve is one that finds
// none). The score max(-d_j [may increase], d_j [may decrease]) (0 for basic and fixed
// variables) and its running maximum are one branch-free pass, two variables at a time; the
// first index that reaches the maximum is a short scan.
int price_dantzig(LpWorkspace& ws, bool phase1, double tol, int* dir) {
  const int cols = ws.cols, n = total_vars(ws);
  const double* pivot_row = ws.pivot_row;
  const double* cost = ws.cost;
  const double* dual = ws.dual;
  const double* up_w = ws.may_increase;
  const double* down_w = ws.may_decrease;
  double* score = ws.score;
  // Reduced costs: c_j - y^T a_j for the structurals (0 - ... in phase 1), y_i for the logicals.
  auto reduced_of = [&](int j) {
    return j < cols ? (phase1 ? 0.0 : cost[j]) - pivot_row[j] : dual[j - cols];
  };
  const Double2 zero2 = {0.0, 0.0};
  Double2 top2 = {tol, tol};
  auto score2 = [&](int j, Double2 d) {
    const Double2 up = d * load2(up_w + j), down = d * load2(down_w + j);
    const Double2 sc = up > down ? up : down;  // NaN (a stale basic entry): never chosen
    store2(score + j, sc);
    top2 = sc > top2 ? sc : top2;
  };
  int j = 0;
  if (phase1) {
    for (; j + 1 < cols; j += 2) score2(j, zero2 - load2(pivot_row + j));
  } else {
    for (; j + 1 < cols; j += 2) score2(j, load2(cost + j) - load2(pivot_row + j));
  }
  // The rest: an odd last structural (paired with the first logical), then the logicals.
  if (j < cols && j + 1 < n) {
    score2(j, Double2{reduced_of(j), dual[0]});
    j += 2;
  }
  // The maximum over the structurals (and the first logical, if paired with the last of them):
  // the first index at the overall maximum is in this part if it reaches it, else after it.
  const int split = j;
  const double top_first = top2[1] > top2[0] ? top2[1] : top2[0];
  for (; j + 1 < n; j += 2) score2(j, load2(dual + (j - cols)));
  double top = top2[1] > top2[0] ? top2[1] : top2[0];
  if (j < n) {
    const double d = reduced_of(j);
    const double up = d * up_w[j], down = d * down_w[j];
    score[j] = up > down ? up : down;
    top = score[j] > top ? score[j] : top;
  }
  if (!(top > tol)) {
    double* reduced = ws.reduced;
    for (int k = 0; k < n; ++k) reduced[k] = reduced_of(k);
    return -1;
  }
  int q = top_first == top ? 0 : split;
  while (!(score[q] == top)) ++q;
  *dir = reduced_of(q) < 0.0 ? +1 : -1;
  return q;
}

// One simplex iteration. Phase 1 uses zero costs for nonbasics and +-1 for infeasible basics.
StepResult iterate(LpWorkspace& ws, const LpSettings& st, bool phase1, bool bland,
                   int* degenerate_run) {
  compute_duals(ws);
  // Pricing (Dantzig; Bland's smallest index when cycling is suspected). Full pricing each
  // iteration: with few costed basic variables the duals cost O(m) and the pass O(nnz), which
  // measured as fast as maintaining the reduced costs with the pivot row (and partial pricing
  // gained 4 % for 40 % more pivots).
  price_columns(ws, ws.dual, ws.pivot_row);
  const double tol = st.dual_tolerance;
  int dir = 0;
  if (!bland) {
    const int q = price_dantzig(ws, phase1, tol, &dir);
    if (q < 0) return StepResult::kOptimal;
    return pivot_entering(ws, st, q, dir, phase1, false, degenerate_run, nullptr);
  }
  // Bland: the first candidate.
  const int n = total_vars(ws);
  const int cols = ws.cols;
  int q = -1;
  for (int j = 0; j < n && q < 0; ++j) {
    const VarState s = ws.state[j];
    if (s == VarState::kBasic) continue;
    const double d = j < cols ? (phase1 ? 0.0 : ws.cost[j]) - ws.pivot_row[j] : ws.dual[j - cols];
    ws.reduced[j] = d;
    if (d < -tol && (s == VarState::kAtLower || s == VarState::kFree)) {
      q = j;
      dir = +1;
    } else if (d > tol && (s == VarState::kAtUpper || s == VarState::kFree)) {
      q = j;
      dir = -1;
    }
  }
  if (q < 0) return StepResult::kOptimal;
  return pivot_entering(ws, st, q, dir, phase1, true, degenerate_run, nullptr);
}

StepResult pivot_entering(LpWorkspace& ws, const LpSettings& st, int q, int dir, bool phase1,
                          bool bland, int* degenerate_run, int* leave_row) {
  const int m = ws.rows;
  if (leave_row != nullptr) *leave_row = -1;
  ftran(ws, q, ws.alpha);
  if (ws.pivots_since_refactor > 8 && (ws.pivots_since_refactor & 7) == 0 &&
      ftran_residual(ws, q, ws.alpha, ws.rho) > 1e-9) {
    if (!refactor(ws)) return StepResult::kNumerical;
    compute_basic_values(ws);
    return StepResult::kRefactored;
  }

  // Ratio test (Harris two-pass). Basic i moves by delta_i = -dir * alpha_i per unit step.
  // Phase 1 stops an infeasible basic variable at the bound it violates (it becomes feasible
  // there) and does not limit one moving away (ratio_bound), so the sum of infeasibilities
  // never increases.
  // The first pass lists the rows that limit the step (candidates), the second looks at those.
  const double tol = st.primal_tolerance;
  const double range_q = ws.upper[q] - ws.lower[q];  // inf for free / one-sided
  double t_relaxed = range_q;
  int* candidate = ws.nonzero;  // scratch (update_inverse writes its own list there after)
  int candidates = 0;
  for (int i = 0; i < m; ++i) {
    const double delta = -dir * ws.alpha[i];
    if (std::fabs(delta) <= st.pivot_tolerance) continue;
    double bound;
    bool to_upper;
    if (!ratio_bound(ws, i, delta, phase1, tol, &bound, &to_upper)) continue;
    candidate[candidates++] = i;
    const double xj = ws.x[ws.basis[i]];
    const double relax = delta > 0.0 ? feas_tol(tol, bound) : -feas_tol(tol, bound);
    const double t = (bound + relax - xj) / delta;
    if (t < t_relaxed) t_relaxed = t;
  }
  if (!std::isfinite(t_relaxed)) return phase1 ? StepResult::kNumerical : StepResult::kUnbounded;

  int leave = -1;
  double t_step = 0.0;
  bool leave_to_upper = false;
  if (range_q <= t_relaxed) {
    t_step = range_q;  // bound flip: q goes to its other bound, the basis is unchanged
  } else {
    double best_pivot = 0.0;
    int best_index = 0x7fffffff;
    for (int c = 0; c < candidates; ++c) {
      const int i = candidate[c];
      const double delta = -dir * ws.alpha[i];
      double bound = 0.0;
      bool to_upper = false;
      (void)ratio_bound(ws, i, delta, phase1, tol, &bound, &to_upper);  // true, as above
      const int j = ws.basis[i];
      const double xj = ws.x[j];
      const double t = (bound - xj) / delta;
      if (t > t_relaxed) continue;
      const double piv = std::fabs(delta);
      const bool better = bland ? (j < best_index) : (piv > best_pivot);
      if (better) {
        best_pivot = piv;
        best_index = j;
        leave = i;
        t_step = t < 0.0 ? 0.0 : t;
        leave_to_upper = to_upper;
      }
    }
    if (leave < 0) return StepResult::kNumerical;
  }

  // Move.
  ws.values_fresh = false;
  if (t_step <= 1e-12)
    (*degenerate_run)++;
  else
    *degenerate_run = 0;
  if (t_step != 0.0) {
    const double step = dir * t_step;
    double* x = ws.x;
    const int* basis = ws.basis;
    const double* alpha = ws.alpha;
    for (int i = 0; i < m; ++i) x[basis[i]] -= step * alpha[i];
    x[q] += step;
  }
  if (leave < 0) {
    ws.state[q] = (dir > 0) ? VarState::kAtUpper : VarState::kAtLower;
    set_move_weights(ws, q);
    ws.x[q] = (dir > 0) ? ws.upper[q] : ws.lower[q];
    return StepResult::kContinue;
  }
  if (leave_row != nullptr) *leave_row = leave;
  const int jl = ws.basis[leave];
  ws.x[jl] = leave_to_upper ? ws.upper[jl] : ws.lower[jl];
  ws.state[jl] = (ws.lower[jl] == ws.upper[jl]) ? VarState::kFixed
                 : leave_to_upper               ? VarState::kAtUpper
                                                : VarState::kAtLower;
  ws.basis_position[jl] = -1;
  ws.basis[leave] = q;
  ws.basis_position[q] = leave;
  ws.state[q] = VarState::kBasic;
  set_move_weights(ws, jl);
  set_move_weights(ws, q);
  update_inverse(ws, leave, ws.alpha);
  return StepResult::kContinue;
}

}  // namespace lp_detail
}  // namespace balance
