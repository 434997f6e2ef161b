// Bounded-variable primal simplex with a dense basis inverse and sparse columns: the workspace,
// the pricing, the ratio test and the solve loop (the basis and its inverse are in lp_basis.cpp,
// the dense-row layout of the matrix in lp_dense_rows.cpp).
// See lp_solver.hpp for the formulation; the notes here say why the code is as it is.
#include "balance/lp_solver.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "lp_internal.hpp"

namespace balance {
namespace lp_detail {
namespace {

constexpr std::size_t kAlign = 64;

// Carves aligned arrays out of caller memory.
struct Carver {
  std::uintptr_t cursor;
  std::uintptr_t end;
  bool ok = true;
  template <typename T>
  T* take(std::size_t count) {
    std::uintptr_t p = (cursor + kAlign - 1) & ~static_cast<std::uintptr_t>(kAlign - 1);
    std::uintptr_t next = p + count * sizeof(T);
    if (next > end) {
      ok = false;
      return nullptr;
    }
    cursor = next;
    return reinterpret_cast<T*>(p);
  }
};

}  // namespace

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
  bool infeasible = false;
  for (int i = 0; i < m; ++i) {
    const int j = ws.basis[i];
    const double xj = ws.x[j];
    infeasible |= (xj < lo[j]) | (xj > hi[j]);
    ws.basic_cost[i] = ws.cost[j];  // 0 for the logicals (lp_begin)
  }
  return infeasible && phase1_costs();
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
// index on ties), its direction in *dir; -1 if none. Also stores every reduced cost (those of
// basic columns too: they are not read before the solve sets them to 0). The score
// max(-d_j [may increase], d_j [may decrease]) (0 for basic and fixed variables) and its
// running maximum are one branch-free pass, two variables at a time; the first index that
// reaches the maximum is a short scan.
int price_dantzig(LpWorkspace& ws, bool phase1, double tol, int* dir) {
  const int cols = ws.cols, n = total_vars(ws);
  const double* pivot_row = ws.pivot_row;
  const double* cost = ws.cost;
  const double* up_w = ws.may_increase;
  const double* down_w = ws.may_decrease;
  double* reduced = ws.reduced;
  double* score = ws.score;
  // Reduced costs: c_j - y^T a_j for the structurals (0 - ... in phase 1), y_i for the logicals.
  const Double2 zero2 = {0.0, 0.0};
  Double2 top2 = {tol, tol};
  auto score2 = [&](int j, Double2 d) {
    const Double2 up = -d * load2(up_w + j), down = d * load2(down_w + j);
    const Double2 sc = up > down ? up : down;  // NaN (a stale basic entry): never chosen
    store2(score + j, sc);
    top2 = sc > top2 ? sc : top2;
  };
  int j = 0;
  if (phase1) {
    for (; j + 1 < cols; j += 2) {
      const Double2 d = zero2 - load2(pivot_row + j);
      store2(reduced + j, d);
      score2(j, d);
    }
  } else {
    for (; j + 1 < cols; j += 2) {
      const Double2 d = load2(cost + j) - load2(pivot_row + j);
      store2(reduced + j, d);
      score2(j, d);
    }
  }
  // The rest: an odd last structural, then the logicals (their reduced cost is y_i).
  if (j < cols) reduced[j] = (phase1 ? 0.0 : cost[j]) - pivot_row[j];
  for (int i = 0; i < ws.rows; ++i) reduced[cols + i] = ws.dual[i];
  for (; j + 1 < n; j += 2) score2(j, load2(reduced + j));
  double top = top2[1] > top2[0] ? top2[1] : top2[0];
  if (j < n) {
    const double up = -reduced[j] * up_w[j], down = reduced[j] * down_w[j];
    score[j] = up > down ? up : down;
    top = score[j] > top ? score[j] : top;
  }
  if (!(top > tol)) return -1;
  int q = 0;
  while (!(score[q] == top)) ++q;
  *dir = reduced[q] < 0.0 ? +1 : -1;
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
  const double tol = st.primal_tolerance;
  const double range_q = ws.upper[q] - ws.lower[q];  // inf for free / one-sided
  double t_relaxed = range_q;
  for (int i = 0; i < m; ++i) {
    const double delta = -dir * ws.alpha[i];
    if (std::fabs(delta) <= st.pivot_tolerance) continue;
    double bound;
    bool to_upper;
    if (!ratio_bound(ws, i, delta, phase1, tol, &bound, &to_upper)) continue;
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
    for (int i = 0; i < m; ++i) {
      const double delta = -dir * ws.alpha[i];
      if (std::fabs(delta) <= st.pivot_tolerance) continue;
      double bound;
      bool to_upper;
      if (!ratio_bound(ws, i, delta, phase1, tol, &bound, &to_upper)) continue;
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
    for (int i = 0; i < m; ++i) ws.x[ws.basis[i]] -= dir * t_step * ws.alpha[i];
    ws.x[q] += dir * t_step;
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

using namespace lp_detail;

namespace {
bool bounds_ok(double lo, double hi) {
  return !std::isnan(lo) && !std::isnan(hi) && lo <= hi && lo != kLpInfinity && hi != -kLpInfinity;
}

}  // namespace

const char* to_string(LpStatus status) {
  switch (status) {
    case LpStatus::kOk:
      return "ok";
    case LpStatus::kOptimal:
      return "optimal";
    case LpStatus::kInfeasible:
      return "infeasible";
    case LpStatus::kUnbounded:
      return "unbounded";
    case LpStatus::kIterationLimit:
      return "iteration limit";
    case LpStatus::kNumericalFailure:
      return "numerical failure";
    case LpStatus::kInvalidInput:
      return "invalid input";
    case LpStatus::kCapacityExceeded:
      return "capacity exceeded";
    case LpStatus::kNotSolved:
      return "not solved";
  }
  return "unknown";
}

namespace {

// The one description of the workspace's memory: lp_memsize() runs it on a counting carver,
// lp_create() on the caller's memory.
void lay_out(const LpCapacity& c, Carver& k, LpWorkspace* ws) {
  const std::size_t r = static_cast<std::size_t>(c.max_rows);
  const std::size_t n = static_cast<std::size_t>(c.max_cols);
  const std::size_t z = static_cast<std::size_t>(c.max_nonzeros);
  const std::size_t v = n + r;
  ws->col_start = k.take<int>(n + 1);
  ws->row_index = k.take<int>(z);
  ws->value = k.take<double>(z);
  ws->cost = k.take<double>(v);
  ws->lower = k.take<double>(v);
  ws->upper = k.take<double>(v);
  ws->basis = k.take<int>(r);
  ws->basis_position = k.take<int>(v);
  ws->state = k.take<VarState>(v);
  ws->x = k.take<double>(v);
  ws->binv = k.take<double>(r * r);
  ws->work_lu = k.take<double>(r * r);
  ws->alpha = k.take<double>(r);
  ws->rho = k.take<double>(r);
  ws->dual = k.take<double>(r);
  ws->basic_cost = k.take<double>(r);
  ws->scratch = k.take<double>(r);
  ws->reduced = k.take<double>(v);
  ws->sweep_d1 = k.take<double>(v);
  ws->sweep_d2 = k.take<double>(v);
  const std::size_t d = static_cast<std::size_t>(c.max_dense_rows);
  ws->dense_row = k.take<int>(d);
  ws->dense_value = k.take<double>(d * n);
  ws->sparse_start = k.take<int>(n);
  ws->sparse_row_start = k.take<int>(r + 1);
  ws->sparse_col = k.take<int>(z);
  ws->sparse_val = k.take<double>(z);
  ws->pivot_row = k.take<double>(v);
  ws->nonzero = k.take<int>(r);
  ws->work_perm_cols = k.take<int>(r);
  ws->col_scratch = k.take<double>(n);
  ws->may_increase = k.take<double>(v);
  ws->may_decrease = k.take<double>(v);
  ws->score = k.take<double>(v);
  ws->lower_relaxed = k.take<double>(v);
  ws->upper_relaxed = k.take<double>(v);
}

bool capacity_ok(const LpCapacity& c) {
  return c.max_rows >= 0 && c.max_cols >= 0 && c.max_nonzeros >= 0 && c.max_dense_rows >= 0;
}

}  // namespace

std::size_t lp_memsize(const LpCapacity& c) {
  if (!capacity_ok(c)) return 0;
  Carver k{0, ~static_cast<std::uintptr_t>(0)};
  LpWorkspace scratch;
  lay_out(c, k, &scratch);
  return static_cast<std::size_t>(k.cursor) + kAlign;  // room to align any base address
}

LpStatus lp_create(const LpCapacity& c, void* memory, std::size_t bytes, LpWorkspace* ws) {
  if (ws == nullptr || memory == nullptr || !capacity_ok(c)) return LpStatus::kInvalidInput;
  if (bytes < lp_memsize(c)) return LpStatus::kCapacityExceeded;
  *ws = LpWorkspace{};
  Carver k{reinterpret_cast<std::uintptr_t>(memory),
           reinterpret_cast<std::uintptr_t>(memory) + bytes};
  ws->max_rows = c.max_rows;
  ws->max_cols = c.max_cols;
  ws->max_nonzeros = c.max_nonzeros;
  ws->max_dense_rows = c.max_dense_rows;
  lay_out(c, k, ws);
  if (!k.ok) return LpStatus::kCapacityExceeded;
  ws->col_start[0] = 0;
  return LpStatus::kOk;
}

LpStatus lp_begin(LpWorkspace& ws, int rows, int cols, bool keep_basis) {
  if (rows < 0 || cols < 0) return LpStatus::kInvalidInput;
  if (rows > ws.max_rows || cols > ws.max_cols) return LpStatus::kCapacityExceeded;
  const bool keep = keep_basis && ws.has_basis && rows == ws.rows && cols == ws.cols;
  ws.rows = rows;
  ws.cols = cols;
  ws.nonzeros = 0;
  ws.cols_added = 0;
  ws.col_start[0] = 0;
  ws.structure_final = false;
  ws.has_basis = keep;
  ws.needs_refactor = keep;
  ws.values_fresh = false;
  for (int i = 0; i < rows; ++i) {
    ws.lower[cols + i] = -kLpInfinity;
    ws.upper[cols + i] = kLpInfinity;
    ws.cost[cols + i] = 0.0;
  }
  ws.last = LpInfo{};
  return LpStatus::kOk;
}

LpStatus lp_add_column(LpWorkspace& ws, double lower, double upper, double cost, int count,
                       const int* row_index, const double* value) {
  if (ws.structure_final || ws.cols_added >= ws.cols || count < 0) return LpStatus::kInvalidInput;
  if (ws.nonzeros + count > ws.max_nonzeros) return LpStatus::kCapacityExceeded;
  if (!bounds_ok(lower, upper) || !std::isfinite(cost)) return LpStatus::kInvalidInput;
  for (int k = 0; k < count; ++k) {
    if (row_index[k] < 0 || row_index[k] >= ws.rows || !std::isfinite(value[k]))
      return LpStatus::kInvalidInput;
  }
  const int j = ws.cols_added;
  for (int k = 0; k < count; ++k) {
    ws.row_index[ws.nonzeros] = row_index[k];
    ws.value[ws.nonzeros] = value[k];
    ws.nonzeros++;
  }
  ws.col_start[j + 1] = ws.nonzeros;
  ws.lower[j] = lower;
  ws.upper[j] = upper;
  ws.cost[j] = cost;
  ws.cols_added++;
  return LpStatus::kOk;
}

LpStatus lp_set_row_bounds(LpWorkspace& ws, int row, double lower, double upper) {
  if (row < 0 || row >= ws.rows || !bounds_ok(lower, upper)) return LpStatus::kInvalidInput;
  ws.values_fresh = false;
  ws.lower[ws.cols + row] = lower;
  ws.upper[ws.cols + row] = upper;
  return LpStatus::kOk;
}

LpStatus lp_end(LpWorkspace& ws) {
  if (ws.cols_added != ws.cols) return LpStatus::kInvalidInput;
  build_dense_rows(ws);
  ws.structure_final = true;
  return LpStatus::kOk;
}

LpStatus lp_set_cost(LpWorkspace& ws, int col, double cost) {
  if (col < 0 || col >= ws.cols || !std::isfinite(cost)) return LpStatus::kInvalidInput;
  ws.cost[col] = cost;
  return LpStatus::kOk;
}

LpStatus lp_set_column_bounds(LpWorkspace& ws, int col, double lower, double upper) {
  if (col < 0 || col >= ws.cols || !bounds_ok(lower, upper)) return LpStatus::kInvalidInput;
  ws.values_fresh = false;
  ws.lower[col] = lower;
  ws.upper[col] = upper;
  return LpStatus::kOk;
}

void lp_discard_basis(LpWorkspace& ws) {
  ws.has_basis = false;
  ws.values_fresh = false;
}

namespace {

// Recomputes the basis inverse and the basic values from scratch; false if the basis is
// singular.
bool refresh(LpWorkspace& ws) {
  if (!refactor(ws)) return false;
  compute_basic_values(ws);
  return true;
}

LpInfo finish(LpWorkspace& ws, LpInfo info) {
  double obj = 0.0;
  for (int j = 0; j < ws.cols; ++j) obj += ws.cost[j] * ws.x[j];
  info.objective = obj;
  ws.last = info;
  return info;
}

}  // namespace

LpInfo lp_solve(LpWorkspace& ws, const LpSettings& st) {
  LpInfo info;
  if (!ws.structure_final) {
    info.status = LpStatus::kInvalidInput;
    ws.last = info;
    return info;
  }
  const int n = total_vars(ws);
  info.warm_start = ws.has_basis;
  const bool refactor_due = ws.needs_refactor || ws.pivots_since_refactor >= st.refactor_interval;
  if (ws.has_basis && ws.values_fresh && !refactor_due) {
    // Only costs changed since the values were computed for this basis (a re-solve for a new
    // objective): placing the nonbasics and recomputing x_B would give the same bits.
  } else if (ws.has_basis) {
    for (int j = 0; j < n; ++j)
      if (ws.state[j] != VarState::kBasic) place_nonbasic(ws, j);
    if (refactor_due) {
      if (!refactor(ws)) {
        set_logical_basis(ws);
        info.warm_start = false;
      }
    }
    compute_basic_values(ws);
  } else {
    set_logical_basis(ws);
    compute_basic_values(ws);
  }

  for (int j = 0; j < n; ++j) set_move_weights(ws, j);
  // The bounds relaxed by the primal tolerance (the feasibility test of the phase choice).
  for (int j = 0; j < n; ++j) {
    ws.lower_relaxed[j] = ws.lower[j] - feas_tol(st.primal_tolerance, ws.lower[j]);
    ws.upper_relaxed[j] = ws.upper[j] + feas_tol(st.primal_tolerance, ws.upper[j]);
  }
  int degenerate_run = 0;
  int numerical_retries = 0;
  bool last_phase1 = !info.warm_start;
  bool verified = false;
  for (;;) {
    const bool phase1 = set_basic_costs(ws, last_phase1);
    last_phase1 = phase1;
    if (info.iterations >= st.max_iterations) {
      info.status = LpStatus::kIterationLimit;
      return finish(ws, info);
    }
    const bool bland = degenerate_run > st.degenerate_pivots_before_bland;
    const StepResult r = iterate(ws, st, phase1, bland, &degenerate_run);
    if (r == StepResult::kRefactored) continue;
    if (r == StepResult::kContinue) {
      info.iterations++;
      if (phase1) info.phase1_iterations++;
      if (ws.pivots_since_refactor >= st.refactor_interval && !refresh(ws)) {
        info.status = LpStatus::kNumericalFailure;
        return finish(ws, info);
      }
      continue;
    }
    if (r == StepResult::kNumerical) {
      if (++numerical_retries > 3 || !refresh(ws)) {
        info.status = LpStatus::kNumericalFailure;
        return finish(ws, info);
      }
      continue;
    }
    // Optimal for the current phase or unbounded: confirm once on recomputed basic values
    // and the rows' residual, since the updated inverse may have drifted; refactorise only
    // if it did.
    if (!verified && ws.pivots_since_refactor > 0) {
      verified = true;
      if (compute_basic_values_checked(ws) > 1e-9) {
        if (!refresh(ws)) {
          info.status = LpStatus::kNumericalFailure;
          return finish(ws, info);
        }
        continue;
      }
      // Same inverse: if the recomputed basics are still feasible, the phase-2 costs, duals
      // and reduced costs are those just priced, and another pricing would find this optimum
      // again.
      const bool same_answer = r == StepResult::kOptimal && !phase1 &&
                               info.iterations < st.max_iterations && !set_basic_costs(ws, false);
      if (!same_answer) continue;
    }
    if (r == StepResult::kUnbounded) {
      info.status = LpStatus::kUnbounded;
      return finish(ws, info);
    }
    if (phase1) {
      info.status = LpStatus::kInfeasible;
      return finish(ws, info);
    }
    for (int j = 0; j < n; ++j)
      if (ws.state[j] == VarState::kBasic) ws.reduced[j] = 0.0;
    info.status = LpStatus::kOptimal;
    return finish(ws, info);
  }
}

double lp_column_value(const LpWorkspace& ws, int col) { return ws.x[col]; }
double lp_row_activity(const LpWorkspace& ws, int row) { return ws.x[ws.cols + row]; }
double lp_row_dual(const LpWorkspace& ws, int row) { return ws.dual[row]; }
double lp_reduced_cost(const LpWorkspace& ws, int col) { return ws.reduced[col]; }
double lp_objective(const LpWorkspace& ws) { return ws.last.objective; }

}  // namespace balance
