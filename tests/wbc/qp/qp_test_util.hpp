#pragma once
// Test helpers for the QP solver: random problem generators and an independent KKT checker
// (test-only; allocates freely).
#include <cstdint>
#include <random>

#include "wbc/qp_solver.hpp"

namespace wbc::test {

struct RandomQpSpec {
  int n = 10, me = 2, mi = 10;
  double condition = 1e3;       // condition number of H
  double h_scale = 1.0;         // overall scale of H (and of g)
  double two_sided = 0.4;       // fraction of inequality rows with both sides finite
  double one_sided = 0.5;       // fraction with one side (the rest are free rows)
  double bound_fraction = 0.5;  // fraction of variables with (some) bounds
  double margin = 1.0;          // slack of the constraints at the feasible point
  double pull = 3.0;            // distance of the unconstrained minimiser from it
  double zero_width = 0.0;      // fraction of two-sided rows with l == u
};

// Random feasible strictly convex QP (H = Q diag Q^T with log-uniform eigenvalues in
// [1, condition] * h_scale; constraints built around a random feasible point).
void make_random_qp(std::mt19937_64& rng, const RandomQpSpec& spec, QpProblem* problem);

struct KktResiduals {
  double stationarity = 0.0;     // |H x + g - A^T y - C^T z - z_b|_inf / scale
  double primal = 0.0;           // worst violation / (row norm * (1 + |bound| / row norm))
  double dual_sign = 0.0;        // worst wrong-sign multiplier / multiplier scale
  double complementarity = 0.0;  // worst |z_i| * slack_i / (scale * (1 + |x|))
};

// KKT residuals of (x, y_eq, z_in, z_bound) computed from the problem data alone.
KktResiduals kkt_residuals(const QpProblem& problem, const QpWorkspace& ws);

double objective(const QpProblem& problem, const Eigen::VectorXd& x);

}  // namespace wbc::test
