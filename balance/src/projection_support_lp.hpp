#pragma once
// The projection method's support LP max d . c over Y, decomposed by acceleration.
//
// The joint LP is block-angular: acceleration j's multipliers appear only in its own rows, and
// the blocks share just the 3 CoM columns. So Y = P_1 n ... n P_K with P_j the CoM positions in
// equilibrium for acceleration j alone, and max d . c over Y is solved by cutting planes
// (Kelley / Benders): a 3-variable master LP max d . c over the CoM bounds, the support planes
// found so far and the cuts gives c*; one small LP per acceleration (23 rows for 17 points
// instead of the joint 184) measures how far c* is outside P_j along the ray from the interior
// point x_in, and if it is outside returns a supporting plane of P_j there (a cut). When c* is
// in every P_j it is the support point. The cuts are kept for the following directions, so
// after the first few most directions need one master LP and K warm ray LPs with few pivots.
//
// The ray LP of acceleration j, homogenised so that the ray direction v = c* - x_in enters only
// its right-hand side (the matrix and the basis stay; no refactorisation between solves): with
// c = x_in + v / s and lambda' = s lambda,
//   min s  s.t.  sum g_k lambda'_k - s w_j = 0,
//                sum m_k lambda'_k + s (w_j x x_in) = -(w_j x v),
//                s fmin_i <= sum_{k of i} lambda'_k <= s fmax_i,  lambda' >= floor,  s >= 1.
// s* = 1: c* is in P_j; s* > 1: x_in + v / s* is on its boundary. The optimal value S(v) is
// convex in v with gradient g = w_j x y (y: the duals of the moment rows), so every point of
// P_j (S = 1) satisfies g . (c - c*) <= 1 - s*: the cut, violated by c* by s* - 1.
//
// Most ray LPs are skipped: P_j is a prism along w_j, so c* is in P_j when its projection
// along w_j is inside the 2D hull of projected points already known to be in P_j (support
// points, earlier ray LPs' boundary points); only the blocks binding near c* need an LP.
#include <Eigen/Core>

#include "balance/region.hpp"
#include "balance_data.hpp"

namespace balance::detail {

// Builds the ray LPs around the interior point x_in (relative coordinates) and starts the cut
// list with the CoM bounds. keep_basis: warm start from the previous call's bases.
[[nodiscard]] LpStatus begin_decomposed_support(const ScaledProblem& sp,
                                                const Eigen::Vector3d& x_in, bool keep_basis,
                                                BalanceData& data);

// Adds a point of Y (a support point found by another LP) to the prisms' inner approximations.
void add_known_point(BalanceData& data, const Eigen::Vector3d& c);

// Adds a valid plane n . c <= h of Y (a support plane found by another LP) to the master.
void add_support_plane(BalanceData& data, const Eigen::Vector3d& n, double h);

// Support point c (in Y) and an upper bound h >= max_Y d . c for a unit direction d: a master
// point with every s_j <= 1 + 1e-7 is accepted, and c is it scaled back into every P_j, so
// h - d . c <= about 1e-7 |c - x_in|. kOk, or kSolverFailure if an LP failed, the cut list is
// full, or the rounds did not converge (the caller then falls back on the joint LP). Counts
// LPs and pivots.
[[nodiscard]] RegionStatus decomposed_support(BalanceData& data, const Eigen::Vector3d& d,
                                              const LpSettings& settings, RegionStats& stats,
                                              Eigen::Vector3d* c, double* h);

}  // namespace balance::detail
