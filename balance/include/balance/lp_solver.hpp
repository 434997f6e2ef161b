#pragma once
// Dense-basis, sparse-column bounded-variable primal simplex (HPIPM-style: the caller owns
// the memory; lp_memsize() tells how much, lp_create() lays the workspace over it).
//
// Problem:   minimize  c^T x   subject to   row_lower <= A x <= row_upper,
//                                             col_lower <= x   <= col_upper.
// Bounds may be +-kLpInfinity; a row with equal bounds is an equality.
// Internally every row gets a logical variable s = A x, so the basis is square (rows x rows)
// and starts as the logical basis. Phase 1 minimises the sum of bound violations of the basic
// variables (composite simplex), so a solve can start from ANY previous basis: when only the
// costs changed the previous optimal basis stays primal feasible and phase 1 takes no pivot.
// Anti-cycling: Harris two-pass ratio test (bounds relaxed by the primal tolerance, a negative
// step taken as 0), and Bland's rule after a run of degenerate pivots. The basis inverse is kept
// dense and refactorised periodically.
//
// Nothing here allocates or throws after lp_create().
#include <cstddef>
#include <cstdint>
#include <limits>

namespace balance {

inline constexpr double kLpInfinity = std::numeric_limits<double>::infinity();

enum class LpStatus : std::uint8_t {
  kOk,  // a set-up call succeeded
  kOptimal,
  kInfeasible,        // phase 1 ended with a positive sum of infeasibilities
  kUnbounded,         // an improving ray exists
  kIterationLimit,    // settings.max_iterations pivots were not enough
  kNumericalFailure,  // singular basis or loss of accuracy that refactorisation did not cure
  kInvalidInput,      // NaN / inconsistent bounds / bad indices
  kCapacityExceeded,  // more rows, columns or non-zeros than the workspace was created for
  kNotSolved,
};
[[nodiscard]] const char* to_string(LpStatus status);

struct LpCapacity {
  int max_rows = 0;
  int max_cols = 0;
  int max_nonzeros = 0;
  // Rows kept also as dense row-major copies (the rows with a non-zero in at least half of the
  // columns, up to this many): products y^T A over all columns (pricing, pivot rows) then run
  // as contiguous vectorised loops over those rows. 0: none.
  int max_dense_rows = 0;
};

struct LpSettings {
  int max_iterations = 20000;
  double primal_tolerance = 1e-9;  // bound violation accepted as feasible (scaled by 1+|bound|)
  double dual_tolerance = 1e-9;    // reduced cost accepted as optimal
  double pivot_tolerance = 1e-9;   // smallest |pivot| accepted in the ratio test
  int refactor_interval = 128;     // pivots between two refactorisations of the basis inverse
  int degenerate_pivots_before_bland = 50;
};

struct LpInfo {
  LpStatus status = LpStatus::kNotSolved;
  int iterations = 0;  // pivots + bound flips, both phases
  int phase1_iterations = 0;
  double objective = 0.0;
  bool warm_start = false;  // started from the previous basis
};

// Variable states of the nonbasic variables / whole basis, exposed read-only for callers
// that extend the simplex (parametric sweeps) and for tests.
enum class VarState : std::uint8_t { kBasic, kAtLower, kAtUpper, kFree, kFixed };

struct LpWorkspace {
  // Capacity.
  int max_rows = 0, max_cols = 0, max_nonzeros = 0;
  // Problem (CSC columns).
  int rows = 0, cols = 0, nonzeros = 0;
  int* col_start = nullptr;  // max_cols + 1
  int* row_index = nullptr;  // max_nonzeros
  double* value = nullptr;   // max_nonzeros
  double* cost = nullptr;    // max_cols + max_rows (logicals have cost 0)
  double* lower = nullptr;   // max_cols + max_rows: structural then logical bounds
  double* upper = nullptr;
  // Simplex state. Variable j < cols is structural, j >= cols the logical of row j - cols.
  int* basis = nullptr;           // max_rows: variable index basic in each row
  int* basis_position = nullptr;  // max_cols + max_rows: row of a basic variable, -1 if nonbasic
  VarState* state = nullptr;      // max_cols + max_rows
  double* x = nullptr;            // max_cols + max_rows: current values
  double* binv = nullptr;         // max_rows * max_rows, column-major dense basis inverse
  double* alpha = nullptr;        // max_rows: B^-1 a_q of the entering column
  double* rho = nullptr;          // max_rows: row r of B^-1
  double* dual = nullptr;         // max_rows: y = B^-T c_B
  double* basic_cost = nullptr;   // max_rows
  double* scratch = nullptr;      // max_rows
  double* reduced = nullptr;      // max_cols + max_rows: reduced costs d = c - y^T [A -I]
  double* work_lu = nullptr;      // max_rows * max_rows, refactorisation scratch
  double* sweep_d1 = nullptr;     // max_cols + max_rows: reduced costs of the two sweep objectives
  double* sweep_d2 = nullptr;
  // Dense rows (built by lp_end): each column's entries in those rows come first, in row order.
  int max_dense_rows = 0;
  int dense_rows = 0;             // how many rows are dense in the current LP
  int* dense_row = nullptr;       // max_dense_rows: their indices, increasing
  double* dense_value = nullptr;  // max_dense_rows * max_cols: row d at dense_value + d * cols
  int* sparse_start = nullptr;    // max_cols: first entry of column j not in a dense row
  // The entries not in a dense row, row-wise (only when there are dense rows).
  int* sparse_row_start = nullptr;  // max_rows + 1
  int* sparse_col = nullptr;        // max_nonzeros
  double* sparse_val = nullptr;     // max_nonzeros
  // Per row: the first column if the row's other entries are all 1.0 in consecutive columns
  // (a contact's normal-force row in the section LP), else -1: the pricing adds it as a run.
  int* unit_run_col = nullptr;    // max_rows
  double* pivot_row = nullptr;    // max_cols + max_rows: rho^T [A -I]
  int* nonzero = nullptr;         // max_rows: indices of the non-zeros of alpha
  int* work_perm_cols = nullptr;  // max_rows: refactorisation scratch
  double* col_scratch = nullptr;  // max_cols: the nonbasic values (compute_basic_values)
  // Pricing (kept with every state change): the directions each variable may move in (-1 or 0
  // for an increase, 1 or 0 for a decrease: the weights of d_j) and its score.
  double* may_increase = nullptr;  // max_cols + max_rows
  double* may_decrease = nullptr;  // max_cols + max_rows
  double* score = nullptr;         // max_cols + max_rows
  // lower - tol (1 + |lower|) and upper + tol (1 + |upper|), set when a solve starts.
  double* lower_relaxed = nullptr;  // max_cols + max_rows
  double* upper_relaxed = nullptr;  // max_cols + max_rows
  int cols_added = 0;               // columns added since lp_begin
  bool has_basis = false;           // a basis exists that matches the current dimensions
  bool structure_final = false;     // lp_end() was called after the last lp_begin()
  bool needs_refactor = false;      // coefficients changed under a kept basis
  // x is what compute_basic_values() gives for the current basis, inverse and bounds (cleared
  // by any pivot, refactorisation or bound change): a re-solve after a cost change skips it.
  bool values_fresh = false;
  // lower_relaxed / upper_relaxed hold the current bounds relaxed by relaxed_tolerance (cleared
  // by lp_begin and every bound change).
  bool relaxed_fresh = false;
  double relaxed_tolerance = 0.0;
  int pivots_since_refactor = 0;
  LpInfo last;
};

// Bytes of caller memory needed for a workspace of this capacity (alignment included).
[[nodiscard]] std::size_t lp_memsize(const LpCapacity& capacity);
// Lays a workspace over memory (at least lp_memsize() bytes, any alignment).
[[nodiscard]] LpStatus lp_create(const LpCapacity& capacity, void* memory, std::size_t bytes,
                                 LpWorkspace* workspace);

// Structure: lp_begin, then exactly `cols` lp_add_column calls (in column order), then row
// bounds, then lp_end. keep_basis = true keeps the previous basis if rows and cols are unchanged
// (warm start after the coefficients moved a little); it is refactorised and repaired by phase 1.
[[nodiscard]] LpStatus lp_begin(LpWorkspace& ws, int rows, int cols, bool keep_basis = false);
[[nodiscard]] LpStatus lp_add_column(LpWorkspace& ws, double lower, double upper, double cost,
                                     int count, const int* row_index, const double* value);
[[nodiscard]] LpStatus lp_set_row_bounds(LpWorkspace& ws, int row, double lower, double upper);
[[nodiscard]] LpStatus lp_end(LpWorkspace& ws);

// Changes after lp_end that keep the basis (warm start).
[[nodiscard]] LpStatus lp_set_cost(LpWorkspace& ws, int col, double cost);
[[nodiscard]] LpStatus lp_set_column_bounds(LpWorkspace& ws, int col, double lower, double upper);
// lp_set_row_bounds may also be called after lp_end.
void lp_discard_basis(LpWorkspace& ws);  // next solve starts cold from the logical basis

[[nodiscard]] LpInfo lp_solve(LpWorkspace& ws, const LpSettings& settings = LpSettings{});

// Results of the last solve (valid when its status was kOptimal).
[[nodiscard]] double lp_column_value(const LpWorkspace& ws, int col);
[[nodiscard]] double lp_row_activity(const LpWorkspace& ws, int row);
// Dual value y_i of row i: d(objective)/d(row bound) at the optimum (sign as for a minimisation:
// stationarity c - A^T y = z with the reduced costs z of the structural columns).
[[nodiscard]] double lp_row_dual(const LpWorkspace& ws, int row);
[[nodiscard]] double lp_reduced_cost(const LpWorkspace& ws, int col);
[[nodiscard]] double lp_objective(const LpWorkspace& ws);

}  // namespace balance
