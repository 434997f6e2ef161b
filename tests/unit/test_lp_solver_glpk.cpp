// Our simplex against GLPK (test-only oracle): status (optimal / infeasible / unbounded) must
// agree; optimal objectives must agree to 1e-7 (1 + |obj|); and, independently of GLPK, every
// optimum of ours must pass the KKT certificate of lp_test_problems.hpp (primal feasibility,
// stationarity c - A^T y - z = 0, dual signs w.r.t. active bounds, complementarity, zero gap).
// Where a family's answer is known by construction, GLPK is also checked against it (a
// disagreement there means the generator or the oracle is wrong, not necessarily our solver).
//
// Failing LPs are written to $BALANCE_LP_FAILURE_DIR (if set) in the text format of
// lp_test_problems.hpp, e.g. BALANCE_LP_FAILURE_DIR=tests/data/lp_failures.
#include <glpk.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "balance/lp_solver.hpp"
#include "lp_test_problems.hpp"

namespace balance::lptest {
namespace {

constexpr double kTol = 1e-7;

struct GlpkResult {
  Truth status = Truth::kUnknown;  // kOptimal / kInfeasible / kUnbounded, kUnknown if GLPK failed
  double objective = 0.0;
  int ret = 0;
  int raw_status = 0;
};

int glpk_bound_type(double lo, double hi) {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return GLP_FR;
  if (has_lo && !has_hi) return GLP_LO;
  if (!has_lo) return GLP_UP;
  return lo == hi ? GLP_FX : GLP_DB;
}

GlpkResult solve_glpk(const DenseLp& lp, bool exact) {
  glp_term_out(GLP_OFF);
  glp_prob* p = glp_create_prob();
  glp_set_obj_dir(p, GLP_MIN);
  if (lp.rows > 0) glp_add_rows(p, lp.rows);
  if (lp.cols > 0) glp_add_cols(p, lp.cols);
  for (int i = 0; i < lp.rows; ++i) {
    const double lo = lp.row_lower[idx(i)], hi = lp.row_upper[idx(i)];
    glp_set_row_bnds(p, i + 1, glpk_bound_type(lo, hi), std::isfinite(lo) ? lo : 0.0,
                     std::isfinite(hi) ? hi : 0.0);
  }
  for (int j = 0; j < lp.cols; ++j) {
    const double lo = lp.col_lower[idx(j)], hi = lp.col_upper[idx(j)];
    glp_set_col_bnds(p, j + 1, glpk_bound_type(lo, hi), std::isfinite(lo) ? lo : 0.0,
                     std::isfinite(hi) ? hi : 0.0);
    glp_set_obj_coef(p, j + 1, lp.cost[idx(j)]);
  }
  std::vector<int> ia(1, 0), ja(1, 0);
  std::vector<double> ar(1, 0.0);
  for (int i = 0; i < lp.rows; ++i) {
    for (int j = 0; j < lp.cols; ++j) {
      if (lp.at(i, j) != 0.0) {
        ia.push_back(i + 1), ja.push_back(j + 1), ar.push_back(lp.at(i, j));
      }
    }
  }
  glp_load_matrix(p, static_cast<int>(ar.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  GlpkResult r;
  r.ret = exact ? glp_exact(p, &parm) : glp_simplex(p, &parm);
  r.raw_status = glp_get_status(p);
  if (r.ret == 0) {
    if (r.raw_status == GLP_OPT) r.status = Truth::kOptimal;
    if (r.raw_status == GLP_NOFEAS) r.status = Truth::kInfeasible;
    if (r.raw_status == GLP_UNBND) r.status = Truth::kUnbounded;
    r.objective = glp_get_obj_val(p);
  }
  glp_delete_prob(p);
  return r;
}

Truth as_truth(LpStatus s) {
  switch (s) {
    case LpStatus::kOptimal:
      return Truth::kOptimal;
    case LpStatus::kInfeasible:
      return Truth::kInfeasible;
    case LpStatus::kUnbounded:
      return Truth::kUnbounded;
    default:
      return Truth::kUnknown;
  }
}

bool consistent_with(Truth known, Truth got) {
  switch (known) {
    case Truth::kOptimal:
    case Truth::kInfeasible:
    case Truth::kUnbounded:
      return got == known;
    case Truth::kFeasible:
      return got == Truth::kOptimal || got == Truth::kUnbounded;
    case Truth::kUnknown:
      return true;
  }
  return true;
}

struct Tally {
  std::string family;
  int cases = 0, failures = 0, glpk_failures = 0, glpk_vs_truth = 0;
  int optimal = 0, infeasible = 0, unbounded = 0;
  double worst_objective_diff = 0.0;
  long iterations = 0;
};

// Solves c in `solver` (a workspace reused across cases) and in GLPK and compares.
void compare(Solver& solver, const Case& c, bool exact, Tally& t) {
  ++t.cases;
  const GlpkResult g = solve_glpk(c.lp, exact);
  const LpStatus loaded = load(solver.ws, c.lp);
  const LpInfo info = structure_ok(loaded) ? lp_solve(solver.ws) : LpInfo{loaded};
  const Solution s = read_solution(solver.ws, info, c.lp);
  t.iterations += info.iterations;
  const Truth ours = as_truth(info.status);
  if (ours == Truth::kOptimal) ++t.optimal;
  if (ours == Truth::kInfeasible) ++t.infeasible;
  if (ours == Truth::kUnbounded) ++t.unbounded;

  char head[256];
  std::snprintf(head, sizeof(head), "%s seed %u (%dx%d, nnz %d, truth %s): ours %s, GLPK %s",
                c.family.c_str(), c.seed, c.lp.rows, c.lp.cols, c.lp.nonzeros(), to_string(c.truth),
                to_string(info.status), to_string(g.status));
  if (g.status == Truth::kUnknown) {
    ++t.glpk_failures;  // oracle unavailable: still check ours against the truth and KKT
  } else if (!consistent_with(c.truth, g.status)) {
    ++t.glpk_vs_truth;
    if (t.glpk_vs_truth <= 3) {
      ADD_FAILURE() << head << ": GLPK disagrees with the construction (generator bug?)";
    }
  }
  std::string why;
  if (g.status != Truth::kUnknown && ours != g.status) why = "status differs";
  if (!consistent_with(c.truth, ours)) why += " status contradicts the construction";
  if (ours == Truth::kOptimal) {
    if (g.status == Truth::kOptimal) {
      const double diff = std::abs(s.objective - g.objective);
      t.worst_objective_diff =
          std::max(t.worst_objective_diff, diff / (1.0 + std::abs(g.objective)));
      if (!objectives_agree(s.objective, g.objective, kTol)) {
        char buf[160];
        std::snprintf(buf, sizeof(buf), " objective ours %.12g GLPK %.12g diff %.3g", s.objective,
                      g.objective, s.objective - g.objective);
        why += buf;
      }
    }
    if (std::isfinite(c.known_objective) &&
        !objectives_agree(s.objective, c.known_objective, kTol)) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), " objective ours %.12g known %.12g", s.objective,
                    c.known_objective);
      why += buf;
    }
    const ::testing::AssertionResult kkt = verify_optimal(c.lp, s, kTol);
    if (!kkt) why += std::string(" KKT: ") + kkt.message();
  }
  if (!why.empty()) {
    ++t.failures;
    if (t.failures <= 6) ADD_FAILURE() << head << ":" << why;
    dump_failure(c.name(), c.lp, std::string(head) + ":" + why);
  }
}

void finish(const Tally& t) {
  std::printf(
      "[%s] %d LPs: ours optimal %d, infeasible %d, unbounded %d; %ld iterations; worst "
      "relative objective diff %.2e; GLPK failed on %d\n",
      t.family.c_str(), t.cases, t.optimal, t.infeasible, t.unbounded, t.iterations,
      t.worst_objective_diff, t.glpk_failures);
  EXPECT_EQ(t.failures, 0) << t.family << ": " << t.failures << " of " << t.cases << " failed";
  EXPECT_EQ(t.glpk_vs_truth, 0) << t.family;
  EXPECT_LE(t.glpk_failures, t.cases / 50) << t.family << ": GLPK failed too often";
}

Solver big_solver() { return Solver(80, 130, 80 * 130); }

TEST(LpSolverVsGlpk, FeasibleRandomDense) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"feasible_random_dense"};
  TypeMix bounded_mix;
  bounded_mix.col_free = 0.2, bounded_mix.col_lower = 1.0, bounded_mix.col_upper = 0.5;
  for (unsigned k = 0; k < 150; ++k) {
    const unsigned seed = 100000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    Case c = make_feasible_random(seed, m, n, 1.0, k % 4 == 3, k % 2 ? TypeMix{} : bounded_mix);
    c.family = t.family;
    compare(solver, c, false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, FeasibleRandomSparse) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"feasible_random_sparse"};
  TypeMix bounded_mix;
  bounded_mix.col_free = 0.1, bounded_mix.col_lower = 1.0, bounded_mix.col_upper = 0.5;
  for (unsigned k = 0; k < 150; ++k) {
    const unsigned seed = 110000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    const double density = uniform(rng, 0.03, 0.3);
    Case c = make_feasible_random(seed, m, n, density, k % 4 == 3, k % 2 ? TypeMix{} : bounded_mix);
    c.family = t.family;
    compare(solver, c, false, t);
  }
  finish(t);
}

// Row bounds moved at random after construction: feasibility unknown, GLPK decides.
TEST(LpSolverVsGlpk, RandomBoundsAnyStatus) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"random_any"};
  TypeMix bounded_mix;
  bounded_mix.col_free = 0.1, bounded_mix.col_lower = 0.5, bounded_mix.col_upper = 0.5;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 120000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    Case c = make_feasible_random(seed, m, n, k % 2 ? 1.0 : 0.3, false, bounded_mix);
    for (int i = 0; i < c.lp.rows; ++i) {
      if (!coin(rng, 0.3)) continue;
      const double shift = uniform(rng, -3.0, 3.0);
      c.lp.row_lower[idx(i)] += shift;
      c.lp.row_upper[idx(i)] += shift;
    }
    c.truth = Truth::kUnknown;
    c.family = t.family;
    compare(solver, c, false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, KktConstructedOptima) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"kkt_optimal"};
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 130000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    DegeneracyOptions opt;
    opt.integer = k % 4 == 0;
    Case c = make_kkt_optimal(seed, m, n, k % 2 ? 1.0 : uniform(rng, 0.05, 0.4), opt);
    c.family = t.family;
    compare(solver, c, false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, DegenerateOptima) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"kkt_degenerate"};
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 140000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    DegeneracyOptions opt;
    opt.zero_multiplier = uniform(rng, 0.4, 1.0);
    opt.active = uniform(rng, 0.8, 1.0);
    opt.duplicate_rows = uniform_int(rng, 0, 5);
    opt.combination_rows = uniform_int(rng, 0, 5);
    opt.zero_rows = uniform_int(rng, 0, 2);
    opt.zero_cols = uniform_int(rng, 0, 3);
    opt.integer = k % 2 == 0;
    Case c = make_kkt_optimal(seed, m, n, k % 3 == 0 ? 1.0 : 0.3, opt);
    c.family = t.family;
    compare(solver, c, false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, Infeasible) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"infeasible"};
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 150000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    compare(solver, make_infeasible_farkas(seed, m, n, k % 2 ? 1.0 : 0.3), false, t);
  }
  for (unsigned k = 0; k < 50; ++k) {
    const unsigned seed = 155000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    compare(solver, make_infeasible_simple(seed, m, n, k % 2 ? 1.0 : 0.3), false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, Unbounded) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"unbounded"};
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 160000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    compare(solver, make_unbounded(seed, m, n, k % 2 ? 1.0 : 0.3), false, t);
  }
  finish(t);
}

TEST(LpSolverVsGlpk, ContactForceLps) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"contact"};
  for (unsigned k = 0; k < 200; ++k) {
    const unsigned seed = 170000 + k;
    ContactLpOptions o;
    o.contacts = 2 + static_cast<int>(k % 4);
    o.sides = 3 + static_cast<int>(k % 6);
    o.accelerations = 1 + static_cast<int>(k % 3 == 0);
    o.random_accelerations = k % 2 == 1;
    o.finite_fmax = k % 5 != 0;
    o.flat_ground_only = k % 7 == 0;
    o.newton_units = k % 10 == 9;
    ContactLp cl = make_contact_lp(seed, o);
    Rng rng(seed + 1);
    double d[3];
    random_direction(rng, d);
    set_direction(cl, d);
    Case c;
    c.lp = cl.lp;
    c.truth = Truth::kUnknown;  // optimal or infeasible (bounded by the CoM box)
    c.family = t.family;
    c.seed = seed;
    compare(solver, c, false, t);
  }
  finish(t);
  EXPECT_GE(t.optimal, 100) << "too few feasible contact LPs";
}

// A few small ones against GLPK's exact (rational) simplex.
TEST(LpSolverVsGlpk, SmallAgainstExactArithmetic) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  Tally t{"exact_small"};
  for (unsigned k = 0; k < 40; ++k) {
    const unsigned seed = 180000 + k;
    Rng rng(seed);
    const int m = uniform_int(rng, 1, 8);
    const int n = uniform_int(rng, 1, 12);
    Case c;
    switch (k % 4) {
      case 0:
        c = make_feasible_random(seed, m, n, 0.6, k % 8 == 0);
        break;
      case 1: {
        DegeneracyOptions opt;
        opt.zero_multiplier = 0.5, opt.duplicate_rows = 1, opt.integer = true;
        c = make_kkt_optimal(seed, m, n, 0.7, opt);
        break;
      }
      case 2:
        c = make_infeasible_farkas(seed, m, n, 0.7);
        break;
      default:
        c = make_unbounded(seed, m, n, 0.7);
        break;
    }
    c.family = t.family + "_" + c.family;
    compare(solver, c, true, t);
  }
  finish(t);
}

}  // namespace
}  // namespace balance::lptest
