// Bounded-variable primal simplex with a dense basis inverse and sparse columns: the workspace
// and the solve loop (the simplex step: pricing, ratio test, pivot, is in lp_simplex_step.cpp; the
// basis and its inverse in lp_basis.cpp, the dense-row layout of the matrix in lp_dense_rows.cpp).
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
  ws->unit_run_col = k.take<int>(r);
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
  ws.relaxed_fresh = false;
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
  ws.relaxed_fresh = false;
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
  ws.relaxed_fresh = false;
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

  // The bounds relaxed by the primal tolerance (the feasibility test of the phase choice), unless
  // neither the bounds nor the tolerance changed since they were last computed. (The pricing's
  // move weights are kept with every state change: place_nonbasic, the logical basis, pivots.)
  if (!ws.relaxed_fresh || ws.relaxed_tolerance != st.primal_tolerance) {
    for (int j = 0; j < n; ++j) {
      ws.lower_relaxed[j] = ws.lower[j] - feas_tol(st.primal_tolerance, ws.lower[j]);
      ws.upper_relaxed[j] = ws.upper[j] + feas_tol(st.primal_tolerance, ws.upper[j]);
    }
    ws.relaxed_fresh = true;
    ws.relaxed_tolerance = st.primal_tolerance;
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
      if (!compute_basic_values_accurate(ws, 1e-9)) {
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
    for (int i = 0; i < ws.rows; ++i) ws.reduced[ws.basis[i]] = 0.0;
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
