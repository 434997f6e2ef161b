#pragma once
// Dense strictly convex QP solver (Goldfarb-Idnani dual active-set method) over a preallocated
// workspace. Solves
//     minimize    1/2 x^T H x + g^T x
//     subject to  A_eq x = b_eq                 (me rows)
//                 l <= C x <= u                  (mi rows; -inf / +inf allowed per side)
//                 x_lower <= x <= x_upper        (n bounds; -inf / +inf allowed)
// with H symmetric positive definite. Warm start: the active set of a previous solve (same
// row meaning) is re-used as the initial working set. No allocation, no exceptions.
// The fixed-capacity members below (QpProblem::C is 400 x 160 doubles = 512000 bytes) exceed
// Eigen's default static-size check (128 KiB), which fires even for heap-placed objects. These
// structs are meant for the heap; raise the check limit (best: the same value for the whole
// build, e.g. target_compile_definitions(wbc PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=524288)).
#ifndef EIGEN_STACK_ALLOCATION_LIMIT
#define EIGEN_STACK_ALLOCATION_LIMIT 524288
#endif
#include <Eigen/Core>
#include <cstdint>

namespace wbc {

inline constexpr int kQpMaxVariables = 160;
inline constexpr int kQpMaxEqualities = 64;
inline constexpr int kQpMaxInequalities = 400;

using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kQpMaxVariables, 1>;
using QpMatrixH =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kQpMaxVariables, kQpMaxVariables>;
using QpMatrixEq =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kQpMaxEqualities, kQpMaxVariables>;
using QpVectorEq = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kQpMaxEqualities, 1>;
using QpMatrixIn =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kQpMaxInequalities, kQpMaxVariables>;
using QpVectorIn = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kQpMaxInequalities, 1>;

enum class QpStatus : uint8_t {
  kOptimal,
  kInfeasible,           // no x satisfies the constraints (a primal-infeasibility certificate)
  kIterationLimit,       // max_iterations reached; x is the last dual-feasible iterate
  kNanInput,             // non-finite entry in H, g, A_eq, b_eq, C, or a NaN bound
  kNotPositiveDefinite,  // Cholesky of H failed (H not SPD to the working precision)
  kBadDimensions,        // sizes inconsistent or above the compiled capacities
  kInconsistentBounds,   // some l > u or x_lower > x_upper
  kDependentEqualities,  // equality rows linearly dependent and inconsistent (consistent
                         // redundant rows are skipped: they get y_eq = 0)
};

[[nodiscard]] const char* to_string(QpStatus status);

// The problem, filled by the caller each cycle (sizes set with resize(); the capacities hold).
struct QpProblem {
  int n = 0, me = 0, mi = 0;
  QpMatrixH H;
  QpVector g;
  QpMatrixEq A_eq;
  QpVectorEq b_eq;
  QpMatrixIn C;
  QpVectorIn l, u;
  QpVector x_lower, x_upper;
  // Block-diagonal structure of H: H is zero outside its diagonal blocks [0, h_block_end[0]),
  // [h_block_end[0], h_block_end[1]), ... (h_blocks of them, the last ending at n). resize()
  // declares one block (all of H); resize_block_diagonal() declares the caller's. The solver
  // reads H only inside the blocks.
  int h_blocks = 0;
  int h_block_end[kQpMaxVariables] = {};
  // Sizes every member for (n, me, mi), zeroes H, g, A_eq, b_eq and C and sets the bounds to
  // +-inf. False above capacity. With zero_rows = false, A_eq and C are sized but not zeroed
  // (for a caller that writes every entry of them itself).
  [[nodiscard]] bool resize(int n_variables, int n_equalities, int n_inequalities,
                            bool zero_rows = true);
  // As resize(), for an H that the caller fills only inside the diagonal blocks ending at
  // block_end[0 .. blocks-1] (strictly increasing, the last = n_variables): H is zeroed by
  // zeroing only the previous call's blocks (nothing writes outside them), and the storage
  // beyond where H grows past its largest size yet. False above capacity or for a bad block
  // list.
  [[nodiscard]] bool resize_block_diagonal(int n_variables, int n_equalities, int n_inequalities,
                                           const int* block_end, int blocks, bool zero_rows = true);

 private:
  bool size_members(int n_variables, int n_equalities, int n_inequalities, bool zero_rows);
  // H's storage is zero on its first h_zero_extent_ entries outside the declared blocks (0:
  // nothing known).
  int h_zero_extent_ = 0;
};

struct QpSettings {
  // Active-set changes (inequality adds + drops) after the initial working set (equalities and
  // the warm-start set) is built; reaching it returns kIterationLimit.
  int max_iterations = 500;
  // On constraint violation scaled by the row norm, relative to 1 + |bound| / row norm.
  double feasibility_tolerance = 1e-9;
  // A constraint normal is linearly dependent on the working set when its component outside
  // the working set (in the H^-1 metric) is below this fraction of its norm.
  double dependency_tolerance = 1e-10;
  bool warm_start = true;  // start from QpWorkspace::active (previous solve)
};

// Identifier of an active constraint: equality row, inequality row at its lower or upper
// side, or a variable bound at its lower or upper side.
enum class QpConstraintKind : uint8_t { kEquality, kLower, kUpper, kBoundLower, kBoundUpper };
struct QpActiveConstraint {
  QpConstraintKind kind = QpConstraintKind::kEquality;
  int index = 0;
};

// Workspace and results. Allocate one per problem family at configure time (it is large:
// place it on the heap once), reuse every cycle; it owns no pointers.
struct QpWorkspace {
  // Results.
  QpVector x;
  QpVectorEq y_eq;   // multipliers of the equalities (stationarity: H x + g = A_eq^T y_eq + ...)
  QpVectorIn z_in;   // inequality multipliers: > 0 at the lower side, < 0 at the upper side
  QpVector z_bound;  // bound multipliers, same sign convention
  double objective = 0.0;
  int iterations = 0;  // active-set changes counted as QpSettings::max_iterations
  // Final working set (equalities included; consistent redundant equalities are skipped and
  // get y_eq = 0). Also the warm-start input of the next solve.
  int active_count = 0;
  QpActiveConstraint active[kQpMaxEqualities + kQpMaxVariables];
  // Internal factorisations and scratch (J = L^-T Q, R, step vectors ...), sized at capacity.
  QpMatrixH L, J, R;
  QpVector d, z_step, r_step, s_scratch, x_scratch, inv_diag, x_free;
  QpVector u_mult;
  QpVectorEq ax;
  QpVectorIn row_norm, cx;
  std::uint8_t row_state[kQpMaxInequalities] = {};  // 0 inactive, 1 at l, 2 at u
  std::uint8_t bound_state[kQpMaxVariables] = {};   // 0 inactive, 1 at x_lower, 2 at x_upper
  QpActiveConstraint warm[kQpMaxEqualities + kQpMaxVariables];  // copy of the previous set
  // Envelopes: rows j_first[j] .. j_rows[j] - 1 of column j of J may be nonzero (the rest are
  // exact zeros); row i of the Cholesky factor L starts at column l_first[i].
  int j_first[kQpMaxVariables] = {};
  int j_rows[kQpMaxVariables] = {};
  int l_first[kQpMaxVariables] = {};
  int h_col_end[kQpMaxVariables] = {};  // rows >= h_col_end[j] of column j of H are zero
  int support[kQpMaxVariables] = {};    // nonzero positions of a Householder vector
  // The rotations of one step's trailing columns of J (j-1, j), j = n-1 .. q+1: cs, sn twice
  // each (one packet), the rows they touch, and whether rotation j is applied at all.
  alignas(16) double rot_cs[2 * kQpMaxVariables] = {};
  alignas(16) double rot_sn[2 * kQpMaxVariables] = {};
  int rot_lo[kQpMaxVariables] = {};
  int rot_hi[kQpMaxVariables] = {};
  std::uint8_t rot_applied[kQpMaxVariables] = {};
  // Rows c_first[j] .. c_end[j] - 1 of column j of C hold its nonzeros (c_first = c_end: none).
  int c_first[kQpMaxVariables] = {};
  int c_end[kQpMaxVariables] = {};
  // Initial working set (equalities + usable warm-start constraints) in processing order, and
  // the support width of each normal (the sort key) and its first column.
  QpActiveConstraint initial[2 * kQpMaxEqualities + kQpMaxVariables];
  int initial_width[2 * kQpMaxEqualities + kQpMaxVariables] = {};
  int initial_first[2 * kQpMaxEqualities + kQpMaxVariables] = {};  // first nonzero column
  // The initial set's wide normals in batches (compact WY form of their reflectors):
  // d = J^T n of each, the reflector vectors V, W = J V T and the triangular factor T.
  static constexpr int kWideBatch = 16;
  Eigen::Matrix<double, kQpMaxVariables, kWideBatch> wide_d, wide_v, wide_w;
  Eigen::Matrix<double, kWideBatch, kWideBatch> wide_t;
};

// Sign convention of the multipliers (KKT): H x + g = A_eq^T y_eq + C^T z_in + z_bound, with
// z_in_i >= 0 when row i is active at l_i, <= 0 at u_i, 0 when inactive (same for z_bound).
[[nodiscard]] QpStatus solve_qp(const QpProblem& problem, const QpSettings& settings,
                                QpWorkspace& workspace);

}  // namespace wbc
