// kInfeasible verdicts of the QP solver against a GLPK LP oracle: the smallest uniform
// relaxation t of all constraints (|A x - b| <= t |a|, l - t |c| <= C x <= u + t |c|, bounds
// relaxed by t) is positive exactly when the QP is infeasible. Near-borderline problems
// (|t*| tiny) are skipped.
#include <glpk.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "qp_test_util.hpp"
#include "wbc/qp_solver.hpp"

namespace wbc {
namespace {

// Returns t* (min relaxation), or NaN if GLPK failed.
double min_relaxation(const QpProblem& p) {
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  const int n = p.n;
  glp_add_cols(lp, n + 1);
  for (int j = 0; j < n; ++j) glp_set_col_bnds(lp, j + 1, GLP_FR, 0.0, 0.0);
  const int t = n + 1;
  glp_set_col_bnds(lp, t, GLP_LO, -1.0, 0.0);  // bounded below so the LP is bounded
  glp_set_obj_coef(lp, t, 1.0);
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  int row = 0;
  // Adds  lo <= a^T x + w t  (or a^T x - w t <= hi) style rows.
  const auto add_row = [&](const double* a, int stride, double weight, int type, double lo,
                           double hi) {
    ++row;
    glp_add_rows(lp, 1);
    glp_set_row_bnds(lp, row, type, lo, hi);
    for (int j = 0; j < n; ++j) {
      const double v = a != nullptr ? a[j * stride] : 0.0;
      if (v == 0.0) continue;
      ia.push_back(row);
      ja.push_back(j + 1);
      ar.push_back(v);
    }
    ia.push_back(row);
    ja.push_back(t);
    ar.push_back(weight);
  };
  for (int i = 0; i < p.me; ++i) {
    const double norm = p.A_eq.row(i).norm();
    add_row(p.A_eq.data() + i, p.me, norm, GLP_LO, p.b_eq[i], 0.0);   // a x + t|a| >= b
    add_row(p.A_eq.data() + i, p.me, -norm, GLP_UP, 0.0, p.b_eq[i]);  // a x - t|a| <= b
  }
  for (int i = 0; i < p.mi; ++i) {
    const double norm = p.C.row(i).norm();
    if (std::isfinite(p.l[i])) add_row(p.C.data() + i, p.mi, norm, GLP_LO, p.l[i], 0.0);
    if (std::isfinite(p.u[i])) add_row(p.C.data() + i, p.mi, -norm, GLP_UP, 0.0, p.u[i]);
  }
  for (int j = 0; j < n; ++j) {
    std::vector<double> e(n, 0.0);
    e[j] = 1.0;
    if (std::isfinite(p.x_lower[j])) add_row(e.data(), 1, 1.0, GLP_LO, p.x_lower[j], 0.0);
    if (std::isfinite(p.x_upper[j])) add_row(e.data(), 1, -1.0, GLP_UP, 0.0, p.x_upper[j]);
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  double result = std::numeric_limits<double>::quiet_NaN();
  if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT) result = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  return result;
}

TEST(QpSolverGlpk, InfeasibleVerdictMatchesLpOracle) {
  auto problem = std::make_unique<QpProblem>();
  auto ws = std::make_unique<QpWorkspace>();
  QpSettings settings;
  settings.warm_start = false;
  std::mt19937_64 rng(1234);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int infeasible = 0, feasible = 0, skipped = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // Rows with narrow ranges around independent random centres: often contradictory.
    const int n = 1 + trial % 6;
    const int me = static_cast<int>(uniform(rng) * 0.6 * n);
    const int mi = static_cast<int>(uniform(rng) * 3.0 * n) + 1;
    ASSERT_TRUE(problem->resize(n, me, mi));
    test::RandomQpSpec spec;
    spec.n = n;
    spec.me = me;
    spec.mi = mi;
    test::make_random_qp(rng, spec, problem.get());
    for (int i = 0; i < me; ++i) problem->b_eq[i] = normal(rng);
    for (int i = 0; i < mi; ++i) {
      const double centre = 2.0 * normal(rng), width = 3.0 * uniform(rng);
      const double kind = uniform(rng);
      problem->l[i] = kind < 0.7 ? centre - width : -std::numeric_limits<double>::infinity();
      problem->u[i] = kind > 0.3 ? centre + width : std::numeric_limits<double>::infinity();
    }
    for (int j = 0; j < n; ++j) {
      if (uniform(rng) < 0.5) continue;
      const double centre = normal(rng);
      problem->x_lower[j] = centre - uniform(rng);
      problem->x_upper[j] = centre + uniform(rng);
    }
    const double t = min_relaxation(*problem);
    ASSERT_FALSE(std::isnan(t)) << trial;
    if (std::fabs(t) < 1e-6) {
      ++skipped;
      continue;
    }
    const QpStatus status = solve_qp(*problem, settings, *ws);
    if (t > 0.0) {
      // Dependent inconsistent equalities are infeasible too (their own status).
      EXPECT_TRUE(status == QpStatus::kInfeasible || status == QpStatus::kDependentEqualities)
          << "trial " << trial << " t* " << t << " status " << to_string(status);
      ++infeasible;
    } else {
      EXPECT_EQ(status, QpStatus::kOptimal) << "trial " << trial << " t* " << t;
      const test::KktResiduals r = test::kkt_residuals(*problem, *ws);
      EXPECT_LE(r.primal, 1e-8);
      EXPECT_LE(r.stationarity, 1e-8);
      ++feasible;
    }
  }
  EXPECT_GT(infeasible, 500);
  EXPECT_GT(feasible, 500);
  std::printf("GLPK oracle: %d infeasible, %d feasible, %d borderline skipped\n", infeasible,
              feasible, skipped);
}

}  // namespace
}  // namespace wbc
