// QP solver tests: KKT conditions on random problems, a brute-force active-set oracle,
// constructed infeasible / degenerate problems, warm start, iteration cap, input errors,
// no allocation and determinism.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "qp_test_util.hpp"
#include "wbc/qp_solver.hpp"

namespace wbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using test::kkt_residuals;
using test::KktResiduals;
using test::make_random_qp;
using test::RandomQpSpec;

struct Fixture {
  std::unique_ptr<QpProblem> problem = std::make_unique<QpProblem>();
  std::unique_ptr<QpWorkspace> ws = std::make_unique<QpWorkspace>();
  QpSettings settings;
  Fixture() { settings.warm_start = false; }
  QpStatus solve() { return solve_qp(*problem, settings, *ws); }
};

void expect_kkt(const QpProblem& p, const QpWorkspace& ws, double tol, KktResiduals* worst) {
  const KktResiduals r = kkt_residuals(p, ws);
  EXPECT_LE(r.stationarity, tol);
  EXPECT_LE(r.primal, 1e-8);
  EXPECT_LE(r.dual_sign, tol);
  EXPECT_LE(r.complementarity, tol);
  if (worst != nullptr) {
    worst->stationarity = std::max(worst->stationarity, r.stationarity);
    worst->primal = std::max(worst->primal, r.primal);
    worst->dual_sign = std::max(worst->dual_sign, r.dual_sign);
    worst->complementarity = std::max(worst->complementarity, r.complementarity);
  }
}

// ---------------------------------------------------------------------------------------------
// (1) KKT conditions on random problems.
TEST(QpSolverKkt, RandomProblemsSatisfyKkt) {
  Fixture f;
  std::mt19937_64 rng(20240601);
  std::uniform_int_distribution<int> size(1, 100);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  KktResiduals worst;
  int solved = 0, total_active = 0;
  constexpr int kProblems = 3000;
  for (int trial = 0; trial < kProblems; ++trial) {
    RandomQpSpec spec;
    // Mostly small problems (fast), every 10th large.
    spec.n = trial % 10 == 0 ? size(rng) : 1 + static_cast<int>(uniform(rng) * 20);
    spec.me = static_cast<int>(uniform(rng) * 0.5 * spec.n);
    spec.mi = static_cast<int>(uniform(rng) * 2.5 * spec.n);
    spec.condition = std::pow(10.0, 6.0 * uniform(rng));
    spec.h_scale = std::pow(10.0, 4.0 * uniform(rng) - 2.0);
    spec.two_sided = uniform(rng);
    spec.one_sided = (1.0 - spec.two_sided) * uniform(rng);
    spec.bound_fraction = uniform(rng);
    spec.margin = std::pow(10.0, 2.0 * uniform(rng) - 1.0);
    spec.pull = 10.0 * uniform(rng);
    spec.zero_width = 0.2 * uniform(rng);
    make_random_qp(rng, spec, f.problem.get());
    const QpStatus status = f.solve();
    ASSERT_EQ(status, QpStatus::kOptimal)
        << "trial " << trial << " n " << spec.n << " me " << spec.me << " mi " << spec.mi;
    expect_kkt(*f.problem, *f.ws, 1e-8, &worst);
    EXPECT_NEAR(f.ws->objective, test::objective(*f.problem, f.ws->x),
                1e-10 * (1.0 + std::fabs(f.ws->objective)));
    total_active += f.ws->active_count;
    ++solved;
  }
  EXPECT_EQ(solved, kProblems);
  EXPECT_GT(total_active, kProblems);  // the problems are actually constrained
  std::printf(
      "worst KKT over %d problems: stationarity %.2e primal %.2e dual sign %.2e "
      "complementarity %.2e (mean active %.1f)\n",
      kProblems, worst.stationarity, worst.primal, worst.dual_sign, worst.complementarity,
      double(total_active) / kProblems);
}

// ---------------------------------------------------------------------------------------------
// (2) Brute-force oracle: every subset of the inequality sides as equalities, solved with
// full-pivot LU; the feasible KKT point with correct multiplier signs of least objective.
struct Side {
  Eigen::VectorXd normal;  // constraint normal^T x >= rhs (or == for equalities)
  double rhs;
  int row;  // the row / bound it comes from (two sides of a row are never both active)
};

bool brute_force(const QpProblem& p, Eigen::VectorXd* best_x, double* best_f) {
  const int n = p.n;
  const Eigen::MatrixXd h = p.H;
  const Eigen::VectorXd g = p.g;
  std::vector<Side> eq, in;
  for (int i = 0; i < p.me; ++i) eq.push_back({p.A_eq.row(i).transpose(), p.b_eq[i], -1});
  for (int i = 0; i < p.mi; ++i) {
    if (std::isfinite(p.l[i])) in.push_back({p.C.row(i).transpose(), p.l[i], i});
    if (std::isfinite(p.u[i])) in.push_back({-p.C.row(i).transpose(), -p.u[i], i});
  }
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j);
    if (std::isfinite(p.x_lower[j])) in.push_back({e, p.x_lower[j], 1000 + j});
    if (std::isfinite(p.x_upper[j])) in.push_back({-e, -p.x_upper[j], 1000 + j});
  }
  const int m = static_cast<int>(in.size());
  bool found = false;
  *best_f = kInf;
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    std::vector<const Side*> act;
    for (auto& s : eq) act.push_back(&s);
    bool clash = false;
    for (int i = 0; i < m && !clash; ++i) {
      if (!(mask & (1u << i))) continue;
      for (int k = 0; k < i; ++k) {
        if ((mask & (1u << k)) && in[k].row == in[i].row) clash = true;
      }
      act.push_back(&in[i]);
    }
    if (clash) continue;
    const int k = static_cast<int>(act.size());
    if (k > n) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    kkt.topLeftCorner(n, n) = h;
    rhs.head(n) = -g;
    for (int i = 0; i < k; ++i) {
      kkt.block(0, n + i, n, 1) = -act[i]->normal;
      kkt.block(n + i, 0, 1, n) = act[i]->normal.transpose();
      rhs[n + i] = act[i]->rhs;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = true;
    for (int i = p.me; i < k && ok; ++i)
      ok = sol[n + i] >= -1e-9 * (1.0 + sol.tail(k).cwiseAbs().maxCoeff());
    for (const Side& s : eq)
      ok = ok && std::fabs(s.normal.dot(x) - s.rhs) <= 1e-9 * (1.0 + std::fabs(s.rhs));
    for (const Side& s : in) ok = ok && s.normal.dot(x) - s.rhs >= -1e-9 * (1.0 + std::fabs(s.rhs));
    if (!ok) continue;
    const double f = 0.5 * x.dot(h * x) + g.dot(x);
    if (f < *best_f) {
      *best_f = f;
      *best_x = x;
      found = true;
    }
  }
  return found;
}

TEST(QpSolverOracle, MatchesBruteForceEnumeration) {
  Fixture f;
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int compared = 0;
  double worst_x = 0.0, worst_f = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    RandomQpSpec spec;
    spec.n = 1 + trial % 4;
    spec.me = static_cast<int>(uniform(rng) * spec.n);  // < n
    spec.mi = static_cast<int>(uniform(rng) * 4.0);
    spec.condition = std::pow(10.0, 3.0 * uniform(rng));
    spec.two_sided = 0.5;
    spec.one_sided = 0.4;
    spec.bound_fraction = 0.6 * uniform(rng);
    spec.margin = 0.5;
    spec.pull = 3.0;
    make_random_qp(rng, spec, f.problem.get());
    // Keep the enumeration small: at most 7 inequality sides.
    int sides = 0;
    for (int i = 0; i < f.problem->mi; ++i)
      sides += std::isfinite(f.problem->l[i]) + std::isfinite(f.problem->u[i]);
    for (int j = 0; j < f.problem->n; ++j)
      sides += std::isfinite(f.problem->x_lower[j]) + std::isfinite(f.problem->x_upper[j]);
    if (sides > 7) continue;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    Eigen::VectorXd bx;
    double bf = 0.0;
    ASSERT_TRUE(brute_force(*f.problem, &bx, &bf)) << "trial " << trial;
    const Eigen::VectorXd x = f.ws->x;
    const double dx = (x - bx).cwiseAbs().maxCoeff() / (1.0 + bx.cwiseAbs().maxCoeff());
    const double df = std::fabs(f.ws->objective - bf) / (1.0 + std::fabs(bf));
    EXPECT_LE(dx, 1e-7) << "trial " << trial;
    EXPECT_LE(df, 1e-9) << "trial " << trial;
    worst_x = std::max(worst_x, dx);
    worst_f = std::max(worst_f, df);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  std::printf("brute force: %d problems, worst |dx| %.2e, worst |df| %.2e\n", compared, worst_x,
              worst_f);
}

// ---------------------------------------------------------------------------------------------
// (3) Constructed infeasible problems.
TEST(QpSolverInfeasible, ContradictoryRows) {
  Fixture f;
  ASSERT_TRUE(f.problem->resize(3, 0, 3));
  f.problem->H.setIdentity();
  f.problem->g << 1.0, -2.0, 0.5;
  f.problem->C.row(0) << 1.0, 1.0, 0.0;
  f.problem->l[0] = 1.0;  // x0 + x1 >= 1
  f.problem->C.row(1) << 2.0, 2.0, 0.0;
  f.problem->u[1] = 0.0;  // 2 x0 + 2 x1 <= 0
  f.problem->C.row(2) << 0.0, 0.0, 1.0;
  f.problem->l[2] = -1.0;
  f.problem->u[2] = 1.0;
  EXPECT_EQ(f.solve(), QpStatus::kInfeasible);
  EXPECT_TRUE(f.ws->x.allFinite());
}

TEST(QpSolverInfeasible, EmptyBoxIntersection) {
  Fixture f;
  ASSERT_TRUE(f.problem->resize(2, 0, 1));
  f.problem->H.setIdentity();
  f.problem->x_lower << 0.0, 0.0;
  f.problem->x_upper << 1.0, 1.0;
  f.problem->C.row(0) << 1.0, 1.0;
  f.problem->l[0] = 2.5;  // the box reaches only x0 + x1 = 2
  EXPECT_EQ(f.solve(), QpStatus::kInfeasible);
}

TEST(QpSolverInfeasible, EqualityAgainstBounds) {
  Fixture f;
  ASSERT_TRUE(f.problem->resize(3, 1, 0));
  f.problem->H.setIdentity();
  f.problem->A_eq.row(0) << 1.0, 1.0, 1.0;
  f.problem->b_eq[0] = 4.0;
  f.problem->x_lower.setConstant(-1.0);
  f.problem->x_upper.setConstant(1.0);
  EXPECT_EQ(f.solve(), QpStatus::kInfeasible);
  f.problem->b_eq[0] = 2.9;  // now feasible: x = (2.9/3) * 1
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(f.ws->x[j], 2.9 / 3.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// (3b) Scale: the same problems with every constraint row and its bounds multiplied by 2^-500
// (exact in binary floating point) have the same solution x. The H^-1-metric normals are then
// ~1e-151, their squares ~1e-302: a Givens rotation that forms a^2 + b^2 unguarded underflows
// there (h = 0, NaN in J), the dependence test reads the NaN as "dependent" and returns a false
// infeasibility certificate. FMA contraction produces the same kind of tiny entries from J's
// structural zeros (the two structured warm-start problems below, on aarch64 and x86-64 FMA).
TEST(QpSolverScale, RowsScaledFarBelowOneGiveTheSameSolution) {
  Fixture f;
  auto scaled = std::make_unique<QpProblem>();
  auto ws_scaled = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double k = std::ldexp(1.0, -500);
  double worst_dx = 0.0;
  int total_active = 0;
  constexpr int kProblems = 300;
  for (int trial = 0; trial < kProblems; ++trial) {
    RandomQpSpec spec;
    spec.n = 1 + trial % 30;
    spec.me = static_cast<int>(uniform(rng) * 0.5 * spec.n);
    spec.mi = static_cast<int>(uniform(rng) * 2.5 * spec.n);
    spec.bound_fraction = 0.0;  // bounds are unit rows: not scaled
    make_random_qp(rng, spec, f.problem.get());
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    total_active += f.ws->active_count;
    *scaled = *f.problem;
    scaled->A_eq *= k;
    scaled->b_eq *= k;
    scaled->C *= k;
    scaled->l *= k;
    scaled->u *= k;
    ASSERT_EQ(solve_qp(*scaled, f.settings, *ws_scaled), QpStatus::kOptimal) << trial;
    const double dx =
        (ws_scaled->x - f.ws->x).cwiseAbs().maxCoeff() / (1.0 + f.ws->x.cwiseAbs().maxCoeff());
    EXPECT_LE(dx, 1e-9) << trial;
    worst_dx = std::max(worst_dx, dx);
  }
  EXPECT_GT(total_active, kProblems);  // constrained problems
  std::printf("rows scaled by 2^-500: %d problems, worst |x - x_unscaled| %.2e\n", kProblems,
              worst_dx);
}

// ---------------------------------------------------------------------------------------------
// (4) Degenerate problems.
TEST(QpSolverDegenerate, DuplicatedRows) {
  Fixture f;
  // min |x - (2, 2)|^2 / 2 s.t. x0 + x1 <= 1 written three times (two scalings): x = (.5,.5).
  ASSERT_TRUE(f.problem->resize(2, 0, 3));
  f.problem->H.setIdentity();
  f.problem->g << -2.0, -2.0;
  f.problem->C << 1.0, 1.0, 1.0, 1.0, 3.0, 3.0;
  f.problem->u << 1.0, 1.0, 3.0;
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  EXPECT_NEAR(f.ws->x[0], 0.5, 1e-12);
  EXPECT_NEAR(f.ws->x[1], 0.5, 1e-12);
  // Total force on the (common) constraint: -(H x + g) along (1, 1) = 1.5.
  const double total = -(f.ws->z_in[0] + f.ws->z_in[1] + 3.0 * f.ws->z_in[2]);
  EXPECT_NEAR(total, 1.5, 1e-12);
  expect_kkt(*f.problem, *f.ws, 1e-12, nullptr);
}

TEST(QpSolverDegenerate, ManyConstraintsActiveAtOneVertex) {
  Fixture f;
  // 12 half-planes through the origin in the first-quadrant cone; min at the vertex 0.
  constexpr int kRows = 12;
  ASSERT_TRUE(f.problem->resize(2, 0, kRows));
  f.problem->H.setIdentity();
  f.problem->g << 1.0, 1.5;  // unconstrained minimiser (-1, -1.5), outside the cone
  for (int i = 0; i < kRows; ++i) {
    const double angle = M_PI / 2.0 * i / (kRows - 1);  // normals spanning the quadrant
    f.problem->C.row(i) << std::cos(angle), std::sin(angle);
    f.problem->l[i] = 0.0;
  }
  f.problem->x_lower << 0.0, 0.0;  // and the bounds too, at the same vertex
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  EXPECT_NEAR(f.ws->x[0], 0.0, 1e-12);
  EXPECT_NEAR(f.ws->x[1], 0.0, 1e-12);
  EXPECT_LE(f.ws->active_count, 2);
  expect_kkt(*f.problem, *f.ws, 1e-12, nullptr);
}

TEST(QpSolverDegenerate, ZeroWidthRangesAndRedundantEqualities) {
  Fixture f;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    RandomQpSpec spec;
    spec.n = 3 + trial % 12;
    spec.me = 1 + trial % 3;
    spec.mi = 2 * spec.n;
    spec.two_sided = 0.7;
    spec.zero_width = 0.3;
    spec.margin = 0.3;
    make_random_qp(rng, spec, f.problem.get());
    // Reference: the same problem solved once; then add redundant consistent equalities (a copy
    // of row 0 scaled, and a combination of rows) and check the same x comes out.
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    expect_kkt(*f.problem, *f.ws, 1e-8, nullptr);
    const Eigen::VectorXd x_ref = f.ws->x;
    QpProblem& p = *f.problem;
    const auto original_ptr = std::make_unique<QpProblem>(p);
    const QpProblem& original = *original_ptr;
    const int me = p.me;
    ASSERT_TRUE(p.resize(original.n, me + 2, original.mi));
    p.H = original.H;
    p.g = original.g;
    p.C = original.C;
    p.l = original.l;
    p.u = original.u;
    p.x_lower = original.x_lower;
    p.x_upper = original.x_upper;
    p.A_eq.topRows(me) = original.A_eq;
    p.b_eq.head(me) = original.b_eq;
    p.A_eq.row(me) = -2.0 * original.A_eq.row(0);
    p.b_eq[me] = -2.0 * original.b_eq[0];
    p.A_eq.row(me + 1) = original.A_eq.colwise().sum();
    p.b_eq[me + 1] = original.b_eq.sum();
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    EXPECT_LE((f.ws->x - x_ref).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x_ref.norm()));
    expect_kkt(p, *f.ws, 1e-8, nullptr);
    // Make the combination inconsistent: kDependentEqualities.
    p.b_eq[me + 1] += 1.0;
    EXPECT_EQ(f.solve(), QpStatus::kDependentEqualities) << trial;
  }
}

// ---------------------------------------------------------------------------------------------
// (5) Warm start.
TEST(QpSolverWarmStart, SameProblemFewerIterationsSameSolution) {
  Fixture f;
  std::mt19937_64 rng(4242);
  std::normal_distribution<double> normal(0.0, 1.0);
  int cold_iterations = 0, warm_iterations = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RandomQpSpec spec;
    spec.n = 5 + trial % 60;
    spec.me = spec.n / 5;
    spec.mi = 2 * spec.n;
    make_random_qp(rng, spec, f.problem.get());
    f.settings.warm_start = false;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    const Eigen::VectorXd x_cold = f.ws->x;
    const int cold = f.ws->iterations;
    f.settings.warm_start = true;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    EXPECT_LE((f.ws->x - x_cold).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + x_cold.norm()));
    EXPECT_LE(f.ws->iterations, 1);
    if (cold > 1) {
      EXPECT_LT(f.ws->iterations, cold);
    }
    cold_iterations += cold;
    warm_iterations += f.ws->iterations;
    // A slightly perturbed problem, warm: must still be right (KKT) and match a cold solve.
    QpProblem& p = *f.problem;
    for (int j = 0; j < p.n; ++j) p.g[j] += 1e-2 * normal(rng);
    for (int i = 0; i < p.mi; ++i) {
      const double shift = 1e-2 * normal(rng);
      if (std::isfinite(p.l[i])) p.l[i] += shift;
      if (std::isfinite(p.u[i])) p.u[i] += shift;
    }
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    expect_kkt(p, *f.ws, 1e-8, nullptr);
    const Eigen::VectorXd x_warm = f.ws->x;
    const int warm = f.ws->iterations;
    f.settings.warm_start = false;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    EXPECT_LE((f.ws->x - x_warm).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + x_warm.norm()));
    EXPECT_LE(warm, f.ws->iterations + 5);
  }
  std::printf("warm start: total iterations cold %d, warm re-solve %d\n", cold_iterations,
              warm_iterations);
}

TEST(QpSolverWarmStart, GarbageWarmSetIsSafe) {
  Fixture f;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> any(-1000, 1000);
  std::uniform_int_distribution<int> kind(0, 255);
  for (int trial = 0; trial < 300; ++trial) {
    RandomQpSpec spec;
    spec.n = 2 + trial % 30;
    spec.me = trial % 3;
    spec.mi = spec.n;
    make_random_qp(rng, spec, f.problem.get());
    f.settings.warm_start = false;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal);
    const Eigen::VectorXd x_ref = f.ws->x;
    // Garbage: random kinds (including invalid enum values), indices out of range, duplicates,
    // and a count that is out of range too.
    const int count = trial % 7 == 0 ? 100000 : (trial % 11 == 0 ? -5 : trial % 40);
    const int fill = std::min(std::max(count, 0), kQpMaxEqualities + kQpMaxVariables);
    for (int i = 0; i < fill; ++i) {
      const auto k = static_cast<std::uint8_t>(kind(rng) % (trial % 2 == 0 ? 5 : 256));
      std::memcpy(&f.ws->active[i].kind, &k, 1);
      f.ws->active[i].index = trial % 3 == 0 ? any(rng) : any(rng) % (spec.n + 1);
    }
    f.ws->active_count = count;
    f.settings.warm_start = true;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    EXPECT_LE((f.ws->x - x_ref).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + x_ref.norm())) << trial;
    expect_kkt(*f.problem, *f.ws, 1e-8, nullptr);
  }
}

// ---------------------------------------------------------------------------------------------
// (5b) Block-structured problems like the whole-body controller's: H = diag(dense block,
// regularised rank-one blocks, diagonal), cross blocks zero; rows over the dense block only,
// over one rank-one block only, or over everything; lambda >= 0 bounds. They exercise the
// envelope Cholesky and the structure-keeping initial working set; the oracles are the KKT
// conditions and the same problem with its variables permuted (the structure then is gone).
struct BlockLayout {
  int na = 0;               // dense block
  std::vector<int> blocks;  // sizes of the "force" blocks after it
  int n() const {
    int n = na;
    for (int b : blocks) n += b;
    return n;
  }
};

void make_block_qp(std::mt19937_64& rng, const BlockLayout& layout, int me_dense, int me_block,
                   int mi_force, int mi_dense, QpProblem* p) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = layout.n(), na = layout.na;
  const int me = me_dense + me_block, mi = mi_force + mi_dense;
  ASSERT_TRUE(p->resize(n, me, mi));
  Eigen::MatrixXd gauss(na, na);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < na; ++j) gauss(i, j) = normal(rng);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(gauss).householderQ();
  Eigen::VectorXd eig(na);
  for (int i = 0; i < na; ++i) eig[i] = std::pow(1e3, uniform(rng));
  Eigen::MatrixXd haa = q * eig.asDiagonal() * q.transpose();
  p->H.topLeftCorner(na, na) = 0.5 * (haa + haa.transpose());
  std::vector<int> start;
  int off = na;
  for (int b : layout.blocks) {
    start.push_back(off);
    const double w = uniform(rng) < 0.7 ? std::pow(10.0, 2.0 * uniform(rng) - 1.0) : 0.0;
    for (int i = 0; i < b; ++i) {
      for (int j = 0; j < b; ++j) p->H(off + i, off + j) = w;
      p->H(off + i, off + i) += 1e-6 + 1e-3 * uniform(rng);
    }
    off += b;
  }
  // Feasible point: forces >= 0, some exactly 0.
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0[i] = normal(rng);
  for (int i = na; i < n; ++i) x0[i] = uniform(rng) < 0.5 ? 0.0 : std::fabs(x0[i]);
  const Eigen::MatrixXd h = p->H;
  Eigen::VectorXd xu = x0;
  for (int i = 0; i < n; ++i) xu[i] += 3.0 * normal(rng);
  p->g = -h * xu;
  for (int r = 0; r < me; ++r) {
    const bool dense = r < me_dense;
    for (int j = 0; j < (dense ? n : na); ++j) p->A_eq(r, j) = normal(rng);
    p->b_eq[r] = p->A_eq.row(r).dot(x0);
  }
  for (int r = 0; r < mi; ++r) {
    if (r < mi_force) {  // sum of one block's forces >= a minimum
      const int b = r % static_cast<int>(layout.blocks.size());
      for (int i = 0; i < layout.blocks[b]; ++i) p->C(r, start[b] + i) = 1.0;
      p->l[r] = p->C.row(r).dot(x0) - uniform(rng);
    } else {
      for (int j = 0; j < n; ++j) p->C(r, j) = normal(rng);
      const double v = p->C.row(r).dot(x0);
      p->l[r] = v - uniform(rng);
      p->u[r] = v + uniform(rng);
    }
  }
  for (int i = 0; i < na; ++i) {
    if (uniform(rng) < 0.5) {
      p->x_lower[i] = x0[i] - uniform(rng);
      p->x_upper[i] = x0[i] + uniform(rng);
    }
  }
  for (int i = na; i < n; ++i) p->x_lower[i] = 0.0;
}

// The same problem in the variables y = x(perm): H' = P H P^T etc.
void permute_problem(const QpProblem& p, const std::vector<int>& perm, QpProblem* out) {
  ASSERT_TRUE(out->resize(p.n, p.me, p.mi));
  for (int i = 0; i < p.n; ++i) {
    for (int j = 0; j < p.n; ++j) out->H(i, j) = p.H(perm[i], perm[j]);
    out->g[i] = p.g[perm[i]];
    out->x_lower[i] = p.x_lower[perm[i]];
    out->x_upper[i] = p.x_upper[perm[i]];
    for (int r = 0; r < p.me; ++r) out->A_eq(r, i) = p.A_eq(r, perm[i]);
    for (int r = 0; r < p.mi; ++r) out->C(r, i) = p.C(r, perm[i]);
  }
  out->b_eq = p.b_eq;
  out->l = p.l;
  out->u = p.u;
}

TEST(QpSolverStructured, BlockStructuredMatchesPermutedAndKkt) {
  Fixture f;
  auto permuted = std::make_unique<QpProblem>();
  auto ws_perm = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(1357);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  KktResiduals worst;
  double worst_dx = 0.0;
  int total_active = 0;
  constexpr int kProblems = 300;
  for (int trial = 0; trial < kProblems; ++trial) {
    BlockLayout layout;
    layout.na = 4 + trial % 25;
    const int blocks = 1 + trial % 4;
    for (int b = 0; b < blocks; ++b)
      layout.blocks.push_back(1 + static_cast<int>(uniform(rng) * 12));
    const int me_dense = trial % 4;
    const int me_block = static_cast<int>(uniform(rng) * 0.5 * layout.na);
    make_block_qp(rng, layout, me_dense, me_block, blocks, static_cast<int>(uniform(rng) * 10),
                  f.problem.get());
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    expect_kkt(*f.problem, *f.ws, 1e-8, &worst);
    total_active += f.ws->active_count;
    std::vector<int> perm(static_cast<std::size_t>(f.problem->n));
    for (int i = 0; i < f.problem->n; ++i) perm[static_cast<std::size_t>(i)] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    permute_problem(*f.problem, perm, permuted.get());
    ASSERT_EQ(solve_qp(*permuted, f.settings, *ws_perm), QpStatus::kOptimal) << trial;
    const Eigen::VectorXd x = f.ws->x;
    double dx = 0.0;
    for (int i = 0; i < f.problem->n; ++i)
      dx = std::max(dx, std::fabs(ws_perm->x[i] - x[perm[static_cast<std::size_t>(i)]]));
    dx /= 1.0 + x.cwiseAbs().maxCoeff();
    EXPECT_LE(dx, 1e-8) << trial;
    worst_dx = std::max(worst_dx, dx);
  }
  EXPECT_GT(total_active, 5 * kProblems);
  std::printf(
      "block-structured: %d problems, worst KKT stationarity %.2e primal %.2e, worst "
      "|x - x_permuted| %.2e, mean active %.1f\n",
      kProblems, worst.stationarity, worst.primal, worst_dx, double(total_active) / kProblems);
}

// H declared block diagonal (QpProblem::resize_block_diagonal, as the controller's build_qp
// does): the same problem gives the same solution, bit for bit, as with H declared whole (the
// envelope found inside the blocks is the one found in all of H); the solver reads nothing of
// H outside the blocks (NaN written there changes nothing); resize keeps H zero outside the
// blocks (zeroing only the blocks when the layout did not change, all of H when it did) and
// rejects block lists that do not partition the variables.
TEST(QpSolverStructured, DeclaredBlocksGiveTheSameSolutionAndAreAllThatIsRead) {
  Fixture f;
  auto declared = std::make_unique<QpProblem>();
  auto ws_declared = std::make_unique<QpWorkspace>();
  std::mt19937_64 rng(2468);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    BlockLayout layout;
    layout.na = 4 + trial % 20;
    const int blocks = 1 + trial % 4;
    for (int b = 0; b < blocks; ++b)
      layout.blocks.push_back(1 + static_cast<int>(uniform(rng) * 10));
    make_block_qp(rng, layout, trial % 3, static_cast<int>(uniform(rng) * 0.5 * layout.na), blocks,
                  static_cast<int>(uniform(rng) * 8), f.problem.get());
    const QpProblem& p = *f.problem;
    // Block list: the dense block, then each force block (a zero-weight block is diagonal:
    // declared as one block per variable on odd trials, whole on even ones).
    std::vector<int> ends{layout.na};
    for (int b : layout.blocks) {
      const int begin = ends.back();
      bool diagonal = true;
      for (int i = 0; i < b; ++i)
        for (int j = 0; j < b; ++j)
          diagonal = diagonal && (i == j || p.H(begin + i, begin + j) == 0.0);
      if (diagonal && trial % 2 == 1)
        for (int i = 1; i <= b; ++i) ends.push_back(begin + i);
      else
        ends.push_back(begin + b);
    }
    ASSERT_TRUE(declared->resize_block_diagonal(p.n, p.me, p.mi, ends.data(),
                                                static_cast<int>(ends.size())));
    // A new layout: all of H is zero.
    ASSERT_EQ(declared->H.rows(), p.n);
    EXPECT_EQ(declared->H.cwiseAbs().maxCoeff(), 0.0) << trial;
    int begin = 0;
    for (int e : ends) {
      declared->H.block(begin, begin, e - begin, e - begin) =
          p.H.block(begin, begin, e - begin, e - begin);
      begin = e;
    }
    // The declared blocks hold all of H's nonzeros (make_block_qp's cross blocks are zero).
    EXPECT_EQ((declared->H - p.H).cwiseAbs().maxCoeff(), 0.0) << trial;
    declared->g = p.g;
    declared->A_eq = p.A_eq;
    declared->b_eq = p.b_eq;
    declared->C = p.C;
    declared->l = p.l;
    declared->u = p.u;
    declared->x_lower = p.x_lower;
    declared->x_upper = p.x_upper;
    const QpStatus whole = f.solve();
    ASSERT_EQ(solve_qp(*declared, f.settings, *ws_declared), whole) << trial;
    if (whole != QpStatus::kOptimal) continue;
    ++solved;
    EXPECT_EQ(ws_declared->x.head(p.n), f.ws->x.head(p.n)) << trial;
    EXPECT_EQ(ws_declared->objective, f.ws->objective) << trial;
    // NaN outside the blocks: not read.
    if (ends.size() > 1) {
      declared->H(0, p.n - 1) = nan;
      declared->H(p.n - 1, 0) = nan;
      ASSERT_EQ(solve_qp(*declared, f.settings, *ws_declared), QpStatus::kOptimal) << trial;
      EXPECT_EQ(ws_declared->x.head(p.n), f.ws->x.head(p.n)) << trial;
      declared->H(0, p.n - 1) = 0.0;
      declared->H(p.n - 1, 0) = 0.0;
    }
    // The same layout again: the blocks are zeroed, the rest is still zero.
    ASSERT_TRUE(declared->resize_block_diagonal(p.n, p.me, p.mi, ends.data(),
                                                static_cast<int>(ends.size())));
    EXPECT_EQ(declared->H.cwiseAbs().maxCoeff(), 0.0) << trial;
  }
  EXPECT_GT(solved, 150);
  // A changed layout of the same size zeroes what the old blocks held outside the new ones.
  const int two_blocks[] = {3, 6};
  const int three_blocks[] = {2, 4, 6};
  ASSERT_TRUE(declared->resize_block_diagonal(6, 0, 0, two_blocks, 2));
  declared->H.setConstant(0.0);
  declared->H.block(0, 0, 3, 3).setConstant(1.0);
  ASSERT_TRUE(declared->resize_block_diagonal(6, 0, 0, three_blocks, 3));
  EXPECT_EQ(declared->H.cwiseAbs().maxCoeff(), 0.0);
  // Lists that do not partition [0, n): rejected.
  const int not_increasing[] = {3, 3, 6};
  const int short_of_n[] = {2, 4};
  EXPECT_FALSE(declared->resize_block_diagonal(6, 0, 0, not_increasing, 3));
  EXPECT_FALSE(declared->resize_block_diagonal(6, 0, 0, short_of_n, 2));
  EXPECT_FALSE(declared->resize_block_diagonal(6, 0, 0, two_blocks, 0));
  EXPECT_TRUE(declared->resize_block_diagonal(0, 0, 0, nullptr, 0));
}

TEST(QpSolverStructured, WarmStartWithManyConstraints) {
  Fixture f;
  f.settings.max_iterations = 5000;  // cold solves of these take a few hundred active-set changes
  std::mt19937_64 rng(2468);
  std::normal_distribution<double> normal(0.0, 1.0);
  int warm_total = 0, cold_total = 0, active_total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    BlockLayout layout;
    layout.na = 30 + trial % 11;
    layout.blocks = {16, 16, 16, 16};
    make_block_qp(rng, layout, 6, 16, 4, 20, f.problem.get());
    f.settings.warm_start = false;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    const Eigen::VectorXd x_cold = f.ws->x;
    cold_total += f.ws->iterations;
    active_total += f.ws->active_count;
    // Same problem, warm: the previous working set is optimal at once.
    f.settings.warm_start = true;
    ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
    EXPECT_EQ(f.ws->iterations, 0) << trial;
    EXPECT_LE((f.ws->x - x_cold).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + x_cold.norm())) << trial;
    expect_kkt(*f.problem, *f.ws, 1e-9, nullptr);
    // Perturbed, warm (several ticks in a row): KKT, and the cold solve agrees.
    QpProblem& p = *f.problem;
    for (int tick = 0; tick < 3; ++tick) {
      for (int j = 0; j < p.n; ++j) p.g[j] += 0.05 * normal(rng);
      f.settings.warm_start = true;
      ASSERT_EQ(f.solve(), QpStatus::kOptimal) << trial;
      expect_kkt(p, *f.ws, 1e-8, nullptr);
      warm_total += f.ws->iterations;
      const Eigen::VectorXd x_warm = f.ws->x;
      auto cold = std::make_unique<QpWorkspace>();
      QpSettings cold_settings = f.settings;
      cold_settings.warm_start = false;
      ASSERT_EQ(solve_qp(p, cold_settings, *cold), QpStatus::kOptimal);
      EXPECT_LE((cold->x - x_warm).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + x_warm.norm()));
    }
  }
  EXPECT_GT(active_total, 100 * 30);  // many constraints in the warm set
  std::printf("structured warm start: mean active %.1f, cold iterations %d, warm %d (300 ticks)\n",
              active_total / 100.0, cold_total, warm_total);
}

// The initial working set takes narrow normals first; an equality that depends on warm-start
// constraints taken before it must stay in the set (only equalities decide consistency), and a
// warm-start constraint that depends on the equalities is skipped.
TEST(QpSolverStructured, EqualityDependentOnWarmBoundsIsKept) {
  Fixture f;
  // min 1/2 |x|^2 + g^T x, x0 + x1 = 1, x0 >= 0.2, x1 >= 0.3, x2 free.
  ASSERT_TRUE(f.problem->resize(3, 1, 0));
  f.problem->H.setIdentity();
  f.problem->g << 1.0, 1.0, -1.0;
  f.problem->A_eq.row(0) << 1.0, 1.0, 0.0;
  f.problem->b_eq[0] = 0.5;  // = 0.2 + 0.3: the bounds and the equality meet at one point
  f.problem->x_lower << 0.2, 0.3, -kInf;
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  EXPECT_NEAR(f.ws->x[0], 0.2, 1e-14);
  EXPECT_NEAR(f.ws->x[1], 0.3, 1e-14);
  EXPECT_NEAR(f.ws->x[2], 1.0, 1e-14);
  // Warm set: both bounds (width 1, taken before the width-2 equality, which then depends on
  // them) plus garbage.
  f.settings.warm_start = true;
  f.ws->active_count = 3;
  f.ws->active[0] = {QpConstraintKind::kBoundLower, 0};
  f.ws->active[1] = {QpConstraintKind::kBoundLower, 1};
  f.ws->active[2] = {QpConstraintKind::kEquality, 0};
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  expect_kkt(*f.problem, *f.ws, 1e-12, nullptr);
  EXPECT_NEAR(f.ws->x[0], 0.2, 1e-14);
  EXPECT_NEAR(f.ws->x[1], 0.3, 1e-14);
  bool has_equality = false;
  for (int i = 0; i < f.ws->active_count; ++i)
    has_equality = has_equality || f.ws->active[i].kind == QpConstraintKind::kEquality;
  EXPECT_TRUE(has_equality);
  // Now the equality is off the bounds' corner: x0 + x1 = 2 (bounds inactive at the optimum
  // x = (1, 1, 1) of min 1/2|x|^2 + g^T x on the line... = (0.5+0.5, ...)). Warm from the
  // bounds: the result is the cold one, not kDependentEqualities.
  f.problem->b_eq[0] = 2.0;
  f.ws->active_count = 2;
  f.ws->active[0] = {QpConstraintKind::kBoundLower, 0};
  f.ws->active[1] = {QpConstraintKind::kBoundLower, 1};
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  expect_kkt(*f.problem, *f.ws, 1e-12, nullptr);
  EXPECT_NEAR(f.ws->x[0], 1.0, 1e-14);
  EXPECT_NEAR(f.ws->x[1], 1.0, 1e-14);
  // A warm-start row identical to the equality: dependent, skipped; the equality carries it.
  ASSERT_TRUE(f.problem->resize(3, 1, 1));
  f.problem->H.setIdentity();
  f.problem->g << 1.0, 1.0, -1.0;
  f.problem->A_eq.row(0) << 1.0, 1.0, 0.0;
  f.problem->b_eq[0] = 2.0;
  f.problem->C.row(0) << 1.0, 1.0, 0.0;
  f.problem->l[0] = 2.0;
  f.ws->active_count = 1;
  f.ws->active[0] = {QpConstraintKind::kLower, 0};
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  expect_kkt(*f.problem, *f.ws, 1e-12, nullptr);
  EXPECT_NEAR(f.ws->x[0], 1.0, 1e-14);
  EXPECT_NEAR(f.ws->x[1], 1.0, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// (6) Iteration cap.
TEST(QpSolverLimits, IterationCapReturnsLimitWithFiniteX) {
  Fixture f;
  std::mt19937_64 rng(31);
  RandomQpSpec spec;
  spec.n = 40;
  spec.me = 5;
  spec.mi = 120;
  spec.pull = 10.0;
  make_random_qp(rng, spec, f.problem.get());
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  const int needed = f.ws->iterations;
  ASSERT_GT(needed, 3);
  for (int cap : {0, 1, needed / 2, needed - 1}) {
    f.settings.max_iterations = cap;
    EXPECT_EQ(f.solve(), QpStatus::kIterationLimit) << cap;
    EXPECT_TRUE(f.ws->x.allFinite());
    EXPECT_LE(f.ws->iterations, cap);
    // The iterate is dual feasible: stationarity and signs hold.
    const KktResiduals r = kkt_residuals(*f.problem, *f.ws);
    EXPECT_LE(r.stationarity, 1e-9);
    EXPECT_LE(r.dual_sign, 1e-12);
  }
  f.settings.max_iterations = needed;
  EXPECT_EQ(f.solve(), QpStatus::kOptimal);
}

// ---------------------------------------------------------------------------------------------
// (7) Input errors.
TEST(QpSolverErrors, StatusesForBadInput) {
  Fixture f;
  const auto base = [&f]() {
    ASSERT_TRUE(f.problem->resize(3, 1, 2));
    f.problem->H.setIdentity();
    f.problem->g << 1.0, 2.0, 3.0;
    f.problem->A_eq.row(0) << 1.0, 1.0, 1.0;
    f.problem->b_eq[0] = 1.0;
    f.problem->C << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
    f.problem->l << -1.0, -kInf;
    f.problem->u << kInf, 1.0;
  };
  base();
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double* fields[] = {&f.problem->H(1, 2), &f.problem->g[1], &f.problem->A_eq(0, 2),
                      &f.problem->b_eq[0], &f.problem->C(1, 0)};
  for (double* field : fields) {
    for (double bad : {nan, kInf, -kInf}) {
      base();
      *field = bad;
      EXPECT_EQ(f.solve(), QpStatus::kNanInput);
    }
  }
  for (int which = 0; which < 4; ++which) {
    base();
    double* b[] = {&f.problem->l[0], &f.problem->u[1], &f.problem->x_lower[2],
                   &f.problem->x_upper[0]};
    *b[which] = nan;
    EXPECT_EQ(f.solve(), QpStatus::kNanInput);
  }
  // Infinite bounds are legal.
  base();
  f.problem->x_lower.setConstant(-kInf);
  f.problem->x_upper.setConstant(kInf);
  EXPECT_EQ(f.solve(), QpStatus::kOptimal);
  // Inconsistent bounds.
  base();
  f.problem->l[0] = 2.0;
  f.problem->u[0] = 1.0;
  EXPECT_EQ(f.solve(), QpStatus::kInconsistentBounds);
  base();
  f.problem->x_lower[1] = 0.5;
  f.problem->x_upper[1] = 0.4;
  EXPECT_EQ(f.solve(), QpStatus::kInconsistentBounds);
  base();
  f.problem->l[1] = kInf;
  EXPECT_EQ(f.solve(), QpStatus::kInconsistentBounds);
  // Not positive definite: indefinite, semidefinite, negative.
  base();
  f.problem->H(2, 2) = -1.0;
  EXPECT_EQ(f.solve(), QpStatus::kNotPositiveDefinite);
  base();
  f.problem->H << 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0;
  EXPECT_EQ(f.solve(), QpStatus::kNotPositiveDefinite);
  base();
  f.problem->H.setZero();
  EXPECT_EQ(f.solve(), QpStatus::kNotPositiveDefinite);
  // Bad dimensions: inconsistent sizes and above capacity.
  base();
  f.problem->n = 4;
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  base();
  f.problem->g.resize(2);
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  base();
  f.problem->mi = 3;
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  base();
  f.problem->me = -1;
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  base();
  f.problem->n = kQpMaxVariables + 1;
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  base();
  f.problem->n = 0;
  EXPECT_EQ(f.solve(), QpStatus::kBadDimensions);
  EXPECT_FALSE(f.problem->resize(kQpMaxVariables + 1, 0, 0));
  EXPECT_FALSE(f.problem->resize(10, kQpMaxEqualities + 1, 0));
  EXPECT_FALSE(f.problem->resize(10, 0, kQpMaxInequalities + 1));
  for (QpStatus s : {QpStatus::kOptimal, QpStatus::kInfeasible, QpStatus::kIterationLimit,
                     QpStatus::kNanInput, QpStatus::kNotPositiveDefinite, QpStatus::kBadDimensions,
                     QpStatus::kInconsistentBounds, QpStatus::kDependentEqualities}) {
    EXPECT_GT(std::strlen(to_string(s)), 3u);
  }
}

TEST(QpSolverErrors, AnalyticBoundSolution) {
  // min 1/2 |x|^2 - c^T x with a box: x = clamp(c), multipliers = c - x (analytic).
  Fixture f;
  ASSERT_TRUE(f.problem->resize(4, 0, 0));
  f.problem->H.setIdentity();
  f.problem->g << -2.0, 0.5, -0.3, 4.0;
  f.problem->x_lower << -1.0, -1.0, -1.0, -1.0;
  f.problem->x_upper << 1.0, 1.0, 1.0, kInf;
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  const double expect_x[] = {1.0, -0.5, 0.3, -1.0};
  const double expect_z[] = {-1.0, 0.0, 0.0, 3.0};
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(f.ws->x[j], expect_x[j], 1e-14);
    EXPECT_NEAR(f.ws->z_bound[j], expect_z[j], 1e-14);
  }
}

// ---------------------------------------------------------------------------------------------
// (8) No allocation, (9) determinism, on a large problem.
TEST(QpSolverRealTime, NoAllocationAndBitIdenticalResults) {
  Fixture f;
  std::mt19937_64 rng(8);
  RandomQpSpec spec;
  spec.n = kQpMaxVariables;
  spec.me = kQpMaxEqualities / 2;
  spec.mi = kQpMaxInequalities;
  spec.pull = 10.0;
  make_random_qp(rng, spec, f.problem.get());
  auto ws2 = std::make_unique<QpWorkspace>();
  QpStatus s1 = QpStatus::kNanInput, s2 = QpStatus::kNanInput, s3 = QpStatus::kNanInput;
  std::size_t count = 0;
  {
    balance::test::AllocationGuard guard;
    s1 = solve_qp(*f.problem, f.settings, *f.ws);
    s2 = solve_qp(*f.problem, f.settings, *ws2);
    f.settings.warm_start = true;
    s3 = solve_qp(*f.problem, f.settings, *ws2);
    count = guard.count();
    guard.release();
    EXPECT_EQ(count, 0u) << guard.report();
  }
  ASSERT_EQ(s1, QpStatus::kOptimal);
  ASSERT_EQ(s2, QpStatus::kOptimal);
  ASSERT_EQ(s3, QpStatus::kOptimal);
  EXPECT_GT(f.ws->active_count, 50);
  ASSERT_EQ(f.ws->x.size(), ws2->x.size());
  // Cold solves in two different workspaces: bit-identical.
  auto again = std::make_unique<QpWorkspace>();
  f.settings.warm_start = false;
  ASSERT_EQ(solve_qp(*f.problem, f.settings, *again), QpStatus::kOptimal);
  EXPECT_EQ(std::memcmp(f.ws->x.data(), again->x.data(), sizeof(double) * f.problem->n), 0);
  EXPECT_EQ(std::memcmp(f.ws->z_in.data(), again->z_in.data(), sizeof(double) * f.problem->mi), 0);
  EXPECT_EQ(f.ws->iterations, again->iterations);
  expect_kkt(*f.problem, *f.ws, 1e-8, nullptr);
}

TEST(QpSolverRealTime, StructuredWarmStartNoAllocationAndBitIdentical) {
  Fixture f;
  std::mt19937_64 rng(9);
  BlockLayout layout;
  layout.na = 40;
  layout.blocks = {16, 16, 16, 16};
  make_block_qp(rng, layout, 6, 22, 4, 34, f.problem.get());
  ASSERT_EQ(f.solve(), QpStatus::kOptimal);
  ASSERT_GT(f.ws->active_count, 30);
  // Two workspaces with the same warm set.
  auto ws2 = std::make_unique<QpWorkspace>();
  ws2->active_count = f.ws->active_count;
  std::copy(f.ws->active, f.ws->active + f.ws->active_count, ws2->active);
  f.problem->g *= 1.01;
  f.settings.warm_start = true;
  QpStatus s1 = QpStatus::kNanInput, s2 = QpStatus::kNanInput;
  {
    balance::test::AllocationGuard guard;
    s1 = solve_qp(*f.problem, f.settings, *f.ws);
    s2 = solve_qp(*f.problem, f.settings, *ws2);
    const std::size_t count = guard.count();
    guard.release();
    EXPECT_EQ(count, 0u) << guard.report();
  }
  ASSERT_EQ(s1, QpStatus::kOptimal);
  ASSERT_EQ(s2, QpStatus::kOptimal);
  EXPECT_EQ(std::memcmp(f.ws->x.data(), ws2->x.data(), sizeof(double) * f.problem->n), 0);
  EXPECT_EQ(std::memcmp(f.ws->z_bound.data(), ws2->z_bound.data(), sizeof(double) * f.problem->n),
            0);
  EXPECT_EQ(f.ws->active_count, ws2->active_count);
  expect_kkt(*f.problem, *f.ws, 1e-8, nullptr);
}

}  // namespace
}  // namespace wbc
