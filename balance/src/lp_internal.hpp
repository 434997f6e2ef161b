#pragma once
// Internals of the simplex shared by lp_solver.cpp, lp_basis.cpp, lp_dense_rows.cpp and the
// parametric (shadow-vertex) sweep. Not a public header.
#include <cmath>
#include <cstddef>

#include "balance/lp_solver.hpp"

namespace balance::lp_detail {

// kRefactored: the inverse was found inaccurate and recomputed; nothing moved, retry.
enum class StepResult { kContinue, kOptimal, kUnbounded, kNumerical, kRefactored };

inline int total_vars(const LpWorkspace& ws) { return ws.cols + ws.rows; }

inline double feas_tol(double tol, double bound) { return tol * (1.0 + std::fabs(bound)); }

// Column j of [A, -I]: calls f(row, value) for each non-zero.
template <typename F>
inline void for_column(const LpWorkspace& ws, int j, F&& f) {
  if (j < ws.cols) {
    for (int k = ws.col_start[j]; k < ws.col_start[j + 1]; ++k) f(ws.row_index[k], ws.value[k]);
  } else {
    f(j - ws.cols, -1.0);
  }
}

inline double column_dot(const LpWorkspace& ws, int j, const double* v) {
  if (j >= ws.cols) return -v[j - ws.cols];
  double s = 0.0;
  for (int k = ws.col_start[j]; k < ws.col_start[j + 1]; ++k) s += ws.value[k] * v[ws.row_index[k]];
  return s;
}

// The directions a nonbasic variable may move in, by VarState (kBasic, kAtLower, kAtUpper,
// kFree, kFixed): weights of d_j (-1: may increase) and of d_j (may decrease) in the pricing
// score (d_j * -1 is -d_j exactly: the negation is kept in the weight).
inline constexpr double kMayIncrease[5] = {0.0, -1.0, 0.0, -1.0, 0.0};
inline constexpr double kMayDecrease[5] = {0.0, 0.0, 1.0, 1.0, 0.0};
inline void set_move_weights(LpWorkspace& ws, int j) {
  const auto s = static_cast<std::size_t>(ws.state[j]);
  ws.may_increase[j] = kMayIncrease[s];
  ws.may_decrease[j] = kMayDecrease[s];
}

// The basis and its inverse (lp_basis.cpp).
// Puts nonbasic variable j on the bound its state names (or the finite one, or 0 if free).
void place_nonbasic(LpWorkspace& ws, int j);
// The all-logical basis B = -I (structurals at their lower bounds).
void set_logical_basis(LpWorkspace& ws);
void ftran(LpWorkspace& ws, int j, double* out);  // out = B^-1 a_j
void compute_duals(LpWorkspace& ws);              // dual = B^-T basic_cost
void compute_basic_values(LpWorkspace& ws);       // x_B from the nonbasic values
// The same, and then max_i |a_i . x - s_i| relative to 1 + |s_i| + sum_j |a_ij x_j|: how well
// the recomputed x satisfies A x = s (an accuracy check of the inverse).
double compute_basic_values_checked(LpWorkspace& ws);
// The same test, true if that relative residual is <= tolerance: first against the smaller scale
// 1 + |s_i| (no sums of |a_ij x_j|), the full one only if that fails. Same x_B bits.
bool compute_basic_values_accurate(LpWorkspace& ws, double tolerance);
// out[i] += sum_j a_ij w_j over the structural columns (and abs_out[i] += sum_j |a_ij w_j| if
// not null), each row summed in column order: the same bits as a column-by-column scatter.
void accumulate_row_products(const LpWorkspace& ws, const double* w, double* out, double* abs_out);
bool refactor(LpWorkspace& ws);  // recompute B^-1; false if singular
void update_inverse(LpWorkspace& ws, int r, const double* alpha);
// out[j] = v . a_j for every nonbasic structural column j (the dense rows as contiguous row
// loops, then each column's other entries; the same summation order as column_dot). The
// entries of basic columns are left unspecified.
void price_columns(const LpWorkspace& ws, const double* v, double* out);
// Residual of B alpha = a_q relative to 1 + |alpha|: a cheap accuracy check of the inverse.
double ftran_residual(const LpWorkspace& ws, int q, const double* alpha, double* tmp);

// The dense-row layout the pricing runs on (lp_dense_rows.cpp): picks the rows with a non-zero
// in at least half of the columns, copies them row-major, puts each column's dense-row entries
// first and copies the other entries row-wise. Called once by lp_end().
void build_dense_rows(LpWorkspace& ws);

// The simplex step (lp_simplex_step.cpp).

// Sets the basic costs of the phase the basis is in and returns true for phase 1 (see the
// definition). expect_phase1: the phase of the last iteration.
bool set_basic_costs(LpWorkspace& ws, bool expect_phase1);

// One simplex iteration: duals, pricing, then pivot_entering.
StepResult iterate(LpWorkspace& ws, const LpSettings& st, bool phase1, bool bland,
                   int* degenerate_run);

// Moves entering variable q in direction dir (+1 up, -1 down) with the ratio test and pivots
// (or flips its bound). leave_row (optional) receives the pivot row, -1 for a bound flip.
StepResult pivot_entering(LpWorkspace& ws, const LpSettings& st, int q, int dir, bool phase1,
                          bool bland, int* degenerate_run, int* leave_row);

}  // namespace balance::lp_detail
