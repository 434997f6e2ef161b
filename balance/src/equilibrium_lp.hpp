#pragma once
// The contact-force LPs of the balance region, built from a BalanceProblem.
//
// Force formulation (chosen for speed): each contact force is a non-negative combination of
// its S friction-cone edges g_ik = u_i + mu_i (cos th_k t1 + sin th_k t2), th_k = 2 pi k / S
// (the polygon inscribed in the unit circle, eq. FrictionLinear). Since u_i . g_ik = 1, the
// normal force is the plain sum of the S multipliers, so fmin <= u.f <= fmax is ONE ranged
// row per contact (none at all when fmin = 0 and fmax is absent), and the cone itself is just
// the multipliers' lower bounds. Forces are scaled by the weight m|g| and positions are taken
// relative to the contacts' centroid, so every coefficient is of order one.
//
// Per acceleration a_j, with w_j = (a_j - g)/|g| (scaled m(a_j - g)):
//   sum_ik lambda_ijk g_ik                   = w_j     (3 rows, eq. sum_forces)
//   sum_ik lambda_ijk (r_i x g_ik) + w_j x' c = 0      (3 rows, eq. sum_moment: c x w_j = -w_j x c)
#include <Eigen/Core>

#include "balance/capacity.hpp"
#include "balance/fixed_vector.hpp"
#include "balance/lp_solver.hpp"
#include "balance/problem.hpp"

namespace balance::detail {

inline constexpr int kMaxGenerators = kMaxContactPoints * kMaxFrictionSides;

struct ScaledProblem {
  int contacts = 0;
  int sides = 0;
  int accelerations = 0;
  double weight_N = 1.0;     // m |g|
  Eigen::Vector3d origin_m;  // contacts' centroid: all positions below are relative
  FixedVector<Eigen::Vector3d, kMaxGenerators> generator;  // g_ik, index i * sides + k
  FixedVector<Eigen::Vector3d, kMaxGenerators> moment;     // (r_i - origin) x g_ik
  FixedVector<double, kMaxContactPoints> fmin;             // scaled by 1 / weight
  FixedVector<double, kMaxContactPoints> fmax;
  FixedVector<Eigen::Vector3d, kMaxAccelerations> w;  // (a_j - g) / |g|
  FixedVector<Halfspace3, kMaxComBoundRows> bounds;   // relative to origin, unit normals
  Eigen::Vector3d box_lo, box_hi;  // axis-aligned part of the bounds (column bounds)
  FixedVector<int, kMaxComBoundRows> general_bounds;  // indices of non-axis bounds
  bool use_static = false;
};

// Fills sp from a checked problem. static_only: a single zero acceleration (w = -g / |g|).
void scale_problem(const BalanceProblem& problem, bool static_only, ScaledProblem* sp);

[[nodiscard]] inline bool needs_normal_row(const ScaledProblem& sp, int i) {
  return sp.fmin[i] > 0.0 || sp.fmax[i] < kInfinity;
}

// Joint LP of the projection method: all accelerations' multipliers, then the 3 CoM columns.
// Returns kOk or the first LP-builder error; com_col receives the index of c_x (c_y, c_z follow).
// keep_basis: warm start from the workspace's previous basis when the shape is unchanged.
[[nodiscard]] LpStatus build_joint_lp(const ScaledProblem& sp, LpWorkspace& ws, int* com_col,
                                      bool keep_basis = false);

// LP of one acceleration's cross-section: its multipliers, then p1, p2 with c = p1 e1 + p2 e2
// (+ anything along w). clip: half-planes n . p <= h on (p1, p2).
struct HalfPlane {
  Eigen::Vector2d normal;
  double offset;
};
[[nodiscard]] LpStatus build_section_lp(const ScaledProblem& sp, int j, const Eigen::Vector3d& e1,
                                        const Eigen::Vector3d& e2, const HalfPlane* clip,
                                        int clip_count, LpWorkspace& ws, int* p_col);

// Capacities of the LPs at the compiled maxima (the ray LP: projection_support_lp.hpp).
[[nodiscard]] LpCapacity joint_lp_capacity();
[[nodiscard]] LpCapacity section_lp_capacity();
[[nodiscard]] LpCapacity ray_lp_capacity();

}  // namespace balance::detail
