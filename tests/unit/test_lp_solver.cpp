// Tests of the dense bounded-variable primal simplex (balance/lp_solver.hpp) without an oracle
// library: hand-solved LPs, random LPs whose answer is known by construction (KKT-built optima,
// Farkas-certified infeasibility, explicit improving rays), an independent KKT certificate of
// every optimum, warm starts against cold solves, input errors, determinism and memory.
// The dual sign convention checked is documented in lp_test_problems.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "balance/lp_solver.hpp"
#include "lp_test_problems.hpp"

namespace balance::lptest {
namespace {

constexpr double kTol = 1e-7;

// Expects status kOptimal and the given x, objective and duals (hand-computed).
void expect_solution(const DenseLp& lp, const Solution& s, const std::vector<double>& x,
                     double objective, const std::vector<double>* row_dual = nullptr) {
  ASSERT_EQ(s.info.status, LpStatus::kOptimal) << to_string(s.info.status);
  for (std::size_t j = 0; j < x.size(); ++j) EXPECT_NEAR(s.x[j], x[j], 1e-9) << "x" << j;
  EXPECT_NEAR(s.objective, objective, 1e-9);
  if (row_dual != nullptr) {
    for (std::size_t i = 0; i < row_dual->size(); ++i) {
      EXPECT_NEAR(s.row_dual[i], (*row_dual)[i], 1e-9) << "y" << i;
    }
  }
  EXPECT_TRUE(verify_optimal(lp, s, kTol));
}

DenseLp make_lp(int m, int n, const std::vector<double>& a, const std::vector<double>& c,
                const std::vector<double>& cl, const std::vector<double>& cu,
                const std::vector<double>& rl, const std::vector<double>& ru) {
  DenseLp lp(m, n);
  lp.a = a, lp.cost = c, lp.col_lower = cl, lp.col_upper = cu, lp.row_lower = rl, lp.row_upper = ru;
  return lp;
}

// ---------------------------------------------------------------------------------------------
// Hand-solved LPs.

TEST(LpSolverAnalytic, SingleVariableRowBound) {
  // min x, 1 <= x <= 3 (row), x free: x = 1, y = 1 (row at lower), z = 0.
  const DenseLp lp = make_lp(1, 1, {1.0}, {1.0}, {-kInf}, {kInf}, {1.0}, {3.0});
  const Solution s = solve_fresh(lp);
  const std::vector<double> y = {1.0};
  expect_solution(lp, s, {1.0}, 1.0, &y);
  EXPECT_NEAR(s.reduced_cost[0], 0.0, 1e-12);
}

TEST(LpSolverAnalytic, TextbookMaximisation) {
  // max 3x + 5y  s.t. x <= 4, 2y <= 12, 3x + 2y <= 18, x, y >= 0  (optimum x=2, y=6, 36).
  // As a minimisation of -3x - 5y the duals of the rows (at their upper bounds) are
  // (0, -1.5, -1).
  const DenseLp lp = make_lp(3, 2, {1, 0, 0, 2, 3, 2}, {-3, -5}, {0, 0}, {kInf, kInf},
                             {-kInf, -kInf, -kInf}, {4, 12, 18});
  const Solution s = solve_fresh(lp);
  const std::vector<double> y = {0.0, -1.5, -1.0};
  expect_solution(lp, s, {2.0, 6.0}, -36.0, &y);
}

TEST(LpSolverAnalytic, EqualityRowAndUpperBoundedColumn) {
  // min 2x + 3y s.t. x + y = 10, 0 <= x <= 6, y >= 0: x = 6, y = 4, obj 24; y_row = 3,
  // z_x = 2 - 3 = -1 (x at its upper bound), z_y = 0.
  const DenseLp lp = make_lp(1, 2, {1, 1}, {2, 3}, {0, 0}, {6, kInf}, {10}, {10});
  const Solution s = solve_fresh(lp);
  const std::vector<double> y = {3.0};
  expect_solution(lp, s, {6.0, 4.0}, 24.0, &y);
  EXPECT_NEAR(s.reduced_cost[0], -1.0, 1e-9);
  EXPECT_NEAR(s.reduced_cost[1], 0.0, 1e-9);
}

TEST(LpSolverAnalytic, RangedRowUpperOnlyColumns) {
  // min -x - 2y s.t. 1 <= x + y <= 4, x <= 3, y <= 2 (both unbounded below):
  // y = 2, x = 2, obj -6; row at upper: y_row = -1; z = (0, -1).
  const DenseLp lp = make_lp(1, 2, {1, 1}, {-1, -2}, {-kInf, -kInf}, {3, 2}, {1}, {4});
  const Solution s = solve_fresh(lp);
  const std::vector<double> y = {-1.0};
  expect_solution(lp, s, {2.0, 2.0}, -6.0, &y);
  EXPECT_NEAR(s.reduced_cost[1], -1.0, 1e-9);
}

TEST(LpSolverAnalytic, FreeRowZeroRowZeroColumn) {
  // rows: free row x + y; zero row in [-1, 1]; x + y >= 2.  columns: x, y >= 0 with costs 1, 2,
  // zero column w in [2, 5] with cost 1.  Optimum x = 2, y = 0, w = 2: obj 4.
  const DenseLp lp = make_lp(3, 3, {1, 1, 0, 0, 0, 0, 1, 1, 0}, {1, 2, 1}, {0, 0, 2},
                             {kInf, kInf, 5}, {-kInf, -1, 2}, {kInf, 1, kInf});
  const Solution s = solve_fresh(lp);
  expect_solution(lp, s, {2.0, 0.0, 2.0}, 4.0);
  EXPECT_NEAR(s.row_dual[0], 0.0, 1e-9);
  EXPECT_NEAR(s.row_dual[2], 1.0, 1e-9);
  EXPECT_NEAR(s.reduced_cost[2], 1.0, 1e-9);
}

TEST(LpSolverAnalytic, FixedColumnAndNegativeLowerBounds) {
  // min x - y s.t. x + y <= 1, x in [-2, 5], y fixed at 0.5: x = -2, obj -2.5.
  const DenseLp lp = make_lp(1, 2, {1, 1}, {1, -1}, {-2, 0.5}, {5, 0.5}, {-kInf}, {1});
  const Solution s = solve_fresh(lp);
  expect_solution(lp, s, {-2.0, 0.5}, -2.5);
}

TEST(LpSolverAnalytic, NoRows) {
  // Only column bounds: x1 at lower for c > 0, x2 at upper for c < 0, x3 (cost 0) anywhere.
  const DenseLp lp = make_lp(0, 3, {}, {1, -2, 0}, {-1, -1, 0}, {1, 3, 1}, {}, {});
  const Solution s = solve_fresh(lp);
  ASSERT_EQ(s.info.status, LpStatus::kOptimal) << to_string(s.info.status);
  EXPECT_NEAR(s.x[0], -1.0, 1e-12);
  EXPECT_NEAR(s.x[1], 3.0, 1e-12);
  EXPECT_NEAR(s.objective, -7.0, 1e-12);
}

TEST(LpSolverAnalytic, Unbounded) {
  // min -x s.t. x - y <= 1, x, y >= 0: x = y + 1 -> infinity.
  const DenseLp lp = make_lp(1, 2, {1, -1}, {-1, 0}, {0, 0}, {kInf, kInf}, {-kInf}, {1});
  EXPECT_EQ(solve_fresh(lp).info.status, LpStatus::kUnbounded);
  // A free column with a cost and no row: unbounded.
  const DenseLp free_col = make_lp(1, 2, {0, 1}, {1, 0}, {-kInf, 0}, {kInf, 1}, {0}, {1});
  EXPECT_EQ(solve_fresh(free_col).info.status, LpStatus::kUnbounded);
}

TEST(LpSolverAnalytic, Infeasible) {
  // x + y >= 3 with x, y in [0, 1].
  const DenseLp a = make_lp(1, 2, {1, 1}, {1, 1}, {0, 0}, {1, 1}, {3}, {kInf});
  EXPECT_EQ(solve_fresh(a).info.status, LpStatus::kInfeasible);
  // x = 5 with x in [0, 1].
  const DenseLp b = make_lp(1, 1, {1}, {0}, {0}, {1}, {5}, {5});
  EXPECT_EQ(solve_fresh(b).info.status, LpStatus::kInfeasible);
  // x + y <= 1 and x + y >= 2, both free.
  const DenseLp c =
      make_lp(2, 2, {1, 1, 1, 1}, {0, 0}, {-kInf, -kInf}, {kInf, kInf}, {-kInf, 2}, {1, kInf});
  EXPECT_EQ(solve_fresh(c).info.status, LpStatus::kInfeasible);
  // A zero row whose bounds exclude 0.
  const DenseLp d = make_lp(1, 1, {0}, {1}, {0}, {1}, {0.5}, {1});
  EXPECT_EQ(solve_fresh(d).info.status, LpStatus::kInfeasible);
}

TEST(LpSolverAnalytic, InfeasibleAndUnboundedDirectionReportsInfeasible) {
  // Phase 1 decides first: x + y >= 3 with y in [0, 1], x in [0, 1] and a free improving z.
  const DenseLp lp = make_lp(1, 3, {1, 1, 0}, {0, 0, -1}, {0, 0, -kInf}, {1, 1, kInf}, {3}, {kInf});
  EXPECT_EQ(solve_fresh(lp).info.status, LpStatus::kInfeasible);
}

// ---------------------------------------------------------------------------------------------
// Random families with known answers.

struct FamilyStats {
  int cases = 0, failures = 0;
};

// Runs one case in `solver` (reused across cases) and checks it against its truth.
void check_case(Solver& solver, const Case& c, FamilyStats& stats) {
  ++stats.cases;
  const LpStatus loaded = load(solver.ws, c.lp);
  const LpInfo info = structure_ok(loaded) ? lp_solve(solver.ws) : LpInfo{loaded};
  const Solution s = read_solution(solver.ws, info, c.lp);
  bool ok = true;
  std::string why;
  switch (c.truth) {
    case Truth::kOptimal: {
      if (info.status != LpStatus::kOptimal) {
        ok = false, why = std::string("status ") + to_string(info.status);
        break;
      }
      if (!objectives_agree(s.objective, c.known_objective, kTol)) {
        ok = false;
        why = "objective " + std::to_string(s.objective) + " vs known " +
              std::to_string(c.known_objective);
      }
      const ::testing::AssertionResult kkt = verify_optimal(c.lp, s, kTol);
      if (!kkt) ok = false, why += kkt.message();
      break;
    }
    case Truth::kInfeasible:
    case Truth::kUnbounded: {
      const LpStatus want =
          c.truth == Truth::kInfeasible ? LpStatus::kInfeasible : LpStatus::kUnbounded;
      if (info.status != want) ok = false, why = std::string("status ") + to_string(info.status);
      break;
    }
    case Truth::kFeasible:
      if (info.status == LpStatus::kOptimal) {
        const ::testing::AssertionResult kkt = verify_optimal(c.lp, s, kTol);
        if (!kkt) ok = false, why = kkt.message();
      } else if (info.status != LpStatus::kUnbounded) {
        ok = false, why = std::string("feasible LP reported ") + to_string(info.status);
      }
      break;
    case Truth::kUnknown:
      break;
  }
  if (!ok) {
    ++stats.failures;
    if (stats.failures <= 5) {
      ADD_FAILURE() << c.name() << " (" << c.lp.rows << "x" << c.lp.cols << ", expected "
                    << to_string(c.truth) << "): " << why;
    }
    dump_failure(c.name(), c.lp, why);
  }
}

Solver big_solver() { return Solver(80, 130, 80 * 130); }

TEST(LpSolverRandom, KktConstructedOptimaDenseAndSparse) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  FamilyStats stats;
  for (unsigned k = 0; k < 200; ++k) {
    const unsigned seed = 1000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    const double density = k % 2 == 0 ? 1.0 : uniform(rng, 0.05, 0.4);
    DegeneracyOptions opt;
    opt.integer = k % 5 == 0;
    Case c = make_kkt_optimal(seed, m, n, density, opt);
    c.family = density == 1.0 ? "kkt_dense" : "kkt_sparse";
    check_case(solver, c, stats);
  }
  EXPECT_EQ(stats.failures, 0) << "of " << stats.cases;
}

TEST(LpSolverRandom, KktConstructedDegenerateOptima) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  FamilyStats stats;
  for (unsigned k = 0; k < 150; ++k) {
    const unsigned seed = 2000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    DegeneracyOptions opt;
    opt.zero_multiplier = uniform(rng, 0.3, 0.9);  // active bounds with zero multipliers
    opt.active = uniform(rng, 0.7, 1.0);           // x* on many bounds, many rows active
    opt.duplicate_rows = uniform_int(rng, 0, 4);
    opt.combination_rows = uniform_int(rng, 0, 4);
    opt.zero_rows = uniform_int(rng, 0, 2);
    opt.zero_cols = uniform_int(rng, 0, 3);
    opt.integer = k % 3 == 0;
    Case c = make_kkt_optimal(seed, m, n, k % 2 == 0 ? 1.0 : 0.3, opt);
    c.family = "kkt_degenerate";
    check_case(solver, c, stats);
  }
  EXPECT_EQ(stats.failures, 0) << "of " << stats.cases;
}

TEST(LpSolverRandom, InfeasibleByFarkasCertificate) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  FamilyStats stats;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 3000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    check_case(solver, make_infeasible_farkas(seed, m, n, k % 2 == 0 ? 1.0 : 0.3), stats);
  }
  for (unsigned k = 0; k < 50; ++k) {
    const unsigned seed = 3500 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    check_case(solver, make_infeasible_simple(seed, m, n, k % 2 == 0 ? 1.0 : 0.3), stats);
  }
  EXPECT_EQ(stats.failures, 0) << "of " << stats.cases;
}

TEST(LpSolverRandom, UnboundedByImprovingRay) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  FamilyStats stats;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 4000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    check_case(solver, make_unbounded(seed, m, n, k % 2 == 0 ? 1.0 : 0.3), stats);
  }
  EXPECT_EQ(stats.failures, 0) << "of " << stats.cases;
}

TEST(LpSolverRandom, FeasibleRandomIsOptimalOrUnbounded) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  FamilyStats stats;
  TypeMix bounded_mix;  // mostly bounded columns: mostly optimal outcomes
  bounded_mix.col_free = 0.2, bounded_mix.col_lower = 1.0, bounded_mix.col_upper = 0.5;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 5000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    Case c = make_feasible_random(seed, m, n, k % 2 == 0 ? 1.0 : 0.25, k % 4 == 1,
                                  k % 3 == 0 ? TypeMix{} : bounded_mix);
    check_case(solver, c, stats);
  }
  EXPECT_EQ(stats.failures, 0) << "of " << stats.cases;
}

// ---------------------------------------------------------------------------------------------
// Contact-force LPs.

// Flat ground, no acceleration, fmin = 0, fmax >= m g: the static CoM region is the convex
// hull of the contact points (inside the CoM box) times [box_lo_z, box_hi_z], so
// max d.c = max_k d_xy . p_k + max(d_z lo_z, d_z hi_z).
TEST(LpSolverContact, FlatGroundMatchesSupportPolygon) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  int failures = 0;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 6000 + k;
    ContactLpOptions o;
    o.contacts = 3 + static_cast<int>(k % 4);
    o.sides = k % 2 == 0 ? 4 : 8;
    o.flat_ground_only = true;
    ContactLp c = make_contact_lp(seed, o);
    Rng rng(seed + 77);
    double d[3];
    random_direction(rng, d);
    set_direction(c, d);
    double best = -kInf;
    for (const ContactSpec& p : c.contacts) best = std::max(best, d[0] * p.px + d[1] * p.py);
    best += std::max(d[2] * c.box_lo[2], d[2] * c.box_hi[2]);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    const LpInfo info = lp_solve(solver.ws);
    const Solution s = read_solution(solver.ws, info, c.lp);
    const bool ok = info.status == LpStatus::kOptimal &&
                    objectives_agree(-s.objective, best, kTol) && verify_optimal(c.lp, s, kTol);
    if (!ok && ++failures <= 5) {
      ADD_FAILURE() << "contact_flat seed " << seed << ": status " << to_string(info.status)
                    << " max d.c " << -s.objective << " vs support polygon " << best << "\n"
                    << verify_optimal(c.lp, s, kTol).message();
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(LpSolverContact, GeneralContactsSatisfyKkt) {
  Solver solver = big_solver();
  ASSERT_TRUE(structure_ok(solver.create_status));
  int optimal = 0, failures = 0;
  for (unsigned k = 0; k < 100; ++k) {
    const unsigned seed = 6500 + k;
    ContactLpOptions o;
    o.contacts = 3 + static_cast<int>(k % 3);
    o.sides = 4 + 2 * static_cast<int>(k % 3);
    o.accelerations = 1 + static_cast<int>(k % 2);
    o.random_accelerations = true;
    o.finite_fmax = k % 4 != 0;
    ContactLp c = make_contact_lp(seed, o);
    Rng rng(seed + 77);
    double d[3];
    random_direction(rng, d);
    set_direction(c, d);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    const LpInfo info = lp_solve(solver.ws);
    const Solution s = read_solution(solver.ws, info, c.lp);
    if (info.status == LpStatus::kOptimal) {
      ++optimal;
      const ::testing::AssertionResult kkt = verify_optimal(c.lp, s, kTol);
      if (!kkt && ++failures <= 5) ADD_FAILURE() << "contact seed " << seed << kkt.message();
    } else if (info.status != LpStatus::kInfeasible) {
      // Bounded by construction (CoM box rows), so only optimal or infeasible are possible.
      if (++failures <= 5) {
        ADD_FAILURE() << "contact seed " << seed << ": status " << to_string(info.status);
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GE(optimal, 50) << "too few feasible contact LPs: the family tests little";
}

// ---------------------------------------------------------------------------------------------
// Warm starts.

// Loads lp into a fresh workspace and solves cold.
Solution cold(const DenseLp& lp) { return solve_fresh(lp); }

::testing::AssertionResult same_result(const Solution& warm, const Solution& cold_solution,
                                       double rel = 1e-9) {
  if (warm.info.status != cold_solution.info.status) {
    return ::testing::AssertionFailure() << "warm " << to_string(warm.info.status) << " cold "
                                         << to_string(cold_solution.info.status);
  }
  if (warm.info.status == LpStatus::kOptimal &&
      !objectives_agree(warm.objective, cold_solution.objective, rel)) {
    return ::testing::AssertionFailure()
           << std::scientific << "objective warm " << warm.objective << " cold "
           << cold_solution.objective << " diff " << warm.objective - cold_solution.objective;
  }
  return ::testing::AssertionSuccess();
}

TEST(LpSolverWarmStart, CostChangesMatchColdSolve) {
  int failures = 0;
  for (unsigned k = 0; k < 40; ++k) {
    const unsigned seed = 7000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    DegeneracyOptions opt;
    opt.zero_multiplier = k % 2 == 0 ? 0.0 : 0.5;
    Case c = make_kkt_optimal(seed, m, n, k % 2 == 0 ? 1.0 : 0.3, opt);
    Solver solver = Solver::for_lp(c.lp);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    LpInfo prev = lp_solve(solver.ws);
    ASSERT_EQ(prev.status, LpStatus::kOptimal) << "seed " << seed;
    EXPECT_FALSE(prev.warm_start);
    for (int change = 0; change < 5; ++change) {
      // Costs from a random dual-feasible point keep the LP bounded most of the time; every
      // other change uses plain random costs (may be unbounded).
      for (int j = 0; j < n; ++j) {
        c.lp.cost[idx(j)] =
            change % 2 == 0 ? c.lp.cost[idx(j)] + uniform(rng, -0.3, 0.3) : uniform(rng, -1.0, 1.0);
        ASSERT_TRUE(structure_ok(lp_set_cost(solver.ws, j, c.lp.cost[idx(j)])));
      }
      const LpInfo info = lp_solve(solver.ws);
      const Solution warm = read_solution(solver.ws, info, c.lp);
      const Solution reference = cold(c.lp);
      const bool ok_flags =
          info.warm_start && (prev.status != LpStatus::kOptimal || info.phase1_iterations == 0);
      const ::testing::AssertionResult same = same_result(warm, reference);
      const ::testing::AssertionResult kkt = warm.info.status == LpStatus::kOptimal
                                                 ? verify_optimal(c.lp, warm, kTol)
                                                 : ::testing::AssertionSuccess();
      if ((!ok_flags || !same || !kkt) && ++failures <= 5) {
        ADD_FAILURE() << "seed " << seed << " change " << change << " (" << c.lp.rows << "x" << n
                      << "): warm_start=" << info.warm_start << " phase1=" << info.phase1_iterations
                      << " prev " << to_string(prev.status) << "; " << same.message()
                      << kkt.message();
      }
      prev = info;
    }
  }
  EXPECT_EQ(failures, 0);
}

// The projection algorithm's use: one contact LP, 50 successive directions.
TEST(LpSolverWarmStart, ContactLpFiftyDirections) {
  int failures = 0, warm_iterations = 0, cold_iterations = 0;
  for (unsigned k = 0; k < 20; ++k) {
    const unsigned seed = 7500 + k;
    ContactLpOptions o;
    o.contacts = 3 + static_cast<int>(k % 3);
    o.sides = k % 2 == 0 ? 4 : 8;
    o.accelerations = 1 + static_cast<int>(k % 3 == 2);
    o.flat_ground_only = k % 4 == 0;
    ContactLp c = make_contact_lp(seed, o);
    Rng rng(seed);
    double d[3];
    random_direction(rng, d);
    set_direction(c, d);
    Solver solver = Solver::for_lp(c.lp);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    LpInfo prev = lp_solve(solver.ws);
    if (prev.status != LpStatus::kOptimal) continue;  // infeasible geometry: nothing to sweep
    for (int dir = 0; dir < 50; ++dir) {
      random_direction(rng, d);
      set_direction(c, d);
      for (int q = 0; q < 3; ++q) {
        ASSERT_TRUE(structure_ok(lp_set_cost(solver.ws, c.com_col + q, -d[q])));
      }
      const LpInfo info = lp_solve(solver.ws);
      const Solution warm = read_solution(solver.ws, info, c.lp);
      const Solution reference = cold(c.lp);
      warm_iterations += info.iterations;
      cold_iterations += reference.info.iterations;
      const ::testing::AssertionResult same = same_result(warm, reference);
      const ::testing::AssertionResult kkt = verify_optimal(c.lp, warm, kTol);
      if ((!info.warm_start || info.phase1_iterations != 0 || !same || !kkt) && ++failures <= 5) {
        ADD_FAILURE() << "contact seed " << seed << " direction " << dir
                      << ": warm_start=" << info.warm_start << " phase1=" << info.phase1_iterations
                      << "; " << same.message() << kkt.message();
      }
      prev = info;
    }
  }
  EXPECT_EQ(failures, 0);
  // Not a correctness condition, but the point of warm starts: report it.
  std::printf("[contact sweep] warm iterations %d, cold iterations %d\n", warm_iterations,
              cold_iterations);
}

TEST(LpSolverWarmStart, RowBoundChangeMatchesColdSolve) {
  int failures = 0;
  for (unsigned k = 0; k < 60; ++k) {
    const unsigned seed = 8000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    Case c = make_kkt_optimal(seed, m, n, k % 2 == 0 ? 1.0 : 0.3);
    Solver solver = Solver::for_lp(c.lp);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    ASSERT_EQ(lp_solve(solver.ws).status, LpStatus::kOptimal);
    for (int change = 0; change < 3; ++change) {
      const int i = uniform_int(rng, 0, c.lp.rows - 1);
      const Solution before = read_solution(solver.ws, LpInfo{LpStatus::kOptimal}, c.lp);
      // Move the row's bounds so that the current activity violates them (needs phase 1), or,
      // every third change, make them contradict other rows (random shift may be infeasible).
      const double r = before.row_activity[idx(i)];
      const double shift = (coin(rng, 0.5) ? 1.0 : -1.0) * uniform(rng, 0.1, 1.5);
      double lo = r + shift, hi = r + shift + (coin(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 1.0));
      if (change == 2 && coin(rng, 0.5)) lo = -kInf;
      c.lp.row_lower[idx(i)] = lo, c.lp.row_upper[idx(i)] = hi;
      ASSERT_TRUE(structure_ok(lp_set_row_bounds(solver.ws, i, lo, hi)));
      const LpInfo info = lp_solve(solver.ws);
      const Solution warm = read_solution(solver.ws, info, c.lp);
      const Solution reference = cold(c.lp);
      const ::testing::AssertionResult same = same_result(warm, reference);
      const ::testing::AssertionResult kkt = warm.info.status == LpStatus::kOptimal
                                                 ? verify_optimal(c.lp, warm, kTol)
                                                 : ::testing::AssertionSuccess();
      if ((!info.warm_start || !same || !kkt) && ++failures <= 5) {
        ADD_FAILURE() << "seed " << seed << " change " << change << " row " << i
                      << ": warm_start=" << info.warm_start << "; " << same.message()
                      << kkt.message();
      }
      if (info.status != LpStatus::kOptimal) break;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(LpSolverWarmStart, ColumnBoundChangeMatchesColdSolve) {
  int failures = 0;
  for (unsigned k = 0; k < 40; ++k) {
    const unsigned seed = 8500 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    Case c = make_kkt_optimal(seed, m, n, k % 2 == 0 ? 1.0 : 0.3);
    Solver solver = Solver::for_lp(c.lp);
    ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
    ASSERT_EQ(lp_solve(solver.ws).status, LpStatus::kOptimal);
    for (int change = 0; change < 3; ++change) {
      const int j = uniform_int(rng, 0, n - 1);
      const double x = lp_column_value(solver.ws, j);
      const int kind = uniform_int(rng, 0, 3);
      double lo = x + uniform(rng, 0.1, 1.0), hi = lo + uniform(rng, 0.0, 1.0);  // exclude x
      if (kind == 1) lo = -kInf, hi = x - uniform(rng, 0.1, 1.0);
      if (kind == 2) lo = hi = x + uniform(rng, -1.0, 1.0);  // fix
      if (kind == 3) lo = -kInf, hi = kInf;                  // free it
      c.lp.col_lower[idx(j)] = lo, c.lp.col_upper[idx(j)] = hi;
      ASSERT_TRUE(structure_ok(lp_set_column_bounds(solver.ws, j, lo, hi)));
      const LpInfo info = lp_solve(solver.ws);
      const Solution warm = read_solution(solver.ws, info, c.lp);
      const Solution reference = cold(c.lp);
      const ::testing::AssertionResult same = same_result(warm, reference);
      const ::testing::AssertionResult kkt = warm.info.status == LpStatus::kOptimal
                                                 ? verify_optimal(c.lp, warm, kTol)
                                                 : ::testing::AssertionSuccess();
      if ((!info.warm_start || !same || !kkt) && ++failures <= 5) {
        ADD_FAILURE() << "seed " << seed << " change " << change << " column " << j
                      << ": warm_start=" << info.warm_start << "; " << same.message()
                      << kkt.message();
      }
      if (info.status != LpStatus::kOptimal) break;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(LpSolverWarmStart, KeepBasisWithPerturbedCoefficients) {
  int failures = 0;
  for (unsigned k = 0; k < 60; ++k) {
    const unsigned seed = 9000 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    DenseLp lp;
    if (k % 3 == 2) {
      ContactLpOptions o;
      o.contacts = 3 + static_cast<int>(k % 2);
      ContactLp c = make_contact_lp(seed, o);
      double d[3];
      random_direction(rng, d);
      set_direction(c, d);
      lp = c.lp;
    } else {
      lp = make_kkt_optimal(seed, m, n, k % 2 == 0 ? 1.0 : 0.3).lp;
    }
    Solver solver = Solver::for_lp(lp);
    ASSERT_TRUE(structure_ok(load(solver.ws, lp)));
    if (lp_solve(solver.ws).status != LpStatus::kOptimal) continue;
    for (int round = 0; round < 3; ++round) {
      const double eps = round == 0 ? 1e-9 : round == 1 ? 1e-6 : 1e-3;
      for (double& v : lp.a) {
        if (v != 0.0) v *= 1.0 + uniform(rng, -eps, eps);
      }
      ASSERT_TRUE(structure_ok(load(solver.ws, lp, /*keep_basis=*/true)));
      const LpInfo info = lp_solve(solver.ws);
      const Solution warm = read_solution(solver.ws, info, lp);
      const Solution reference = cold(lp);
      const ::testing::AssertionResult same = same_result(warm, reference);
      const ::testing::AssertionResult kkt = warm.info.status == LpStatus::kOptimal
                                                 ? verify_optimal(lp, warm, kTol)
                                                 : ::testing::AssertionSuccess();
      if ((!info.warm_start || !same || !kkt) && ++failures <= 5) {
        ADD_FAILURE() << "seed " << seed << " eps " << eps << ": warm_start=" << info.warm_start
                      << "; " << same.message() << kkt.message();
      }
      if (info.status != LpStatus::kOptimal) break;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(LpSolverWarmStart, KeepBasisWithNewDimensionsStartsCold) {
  const Case a = make_kkt_optimal(11, 8, 12, 1.0);
  const Case b = make_kkt_optimal(12, 9, 12, 1.0);
  Solver solver(20, 20, 400);
  ASSERT_TRUE(structure_ok(load(solver.ws, a.lp)));
  ASSERT_EQ(lp_solve(solver.ws).status, LpStatus::kOptimal);
  ASSERT_TRUE(structure_ok(load(solver.ws, b.lp, /*keep_basis=*/true)));
  const LpInfo info = lp_solve(solver.ws);
  EXPECT_FALSE(info.warm_start);
  ASSERT_EQ(info.status, LpStatus::kOptimal);
  EXPECT_TRUE(objectives_agree(lp_objective(solver.ws), b.known_objective, kTol));
}

TEST(LpSolverWarmStart, DiscardBasisStartsCold) {
  Case c = make_kkt_optimal(13, 10, 20, 1.0);
  Solver solver = Solver::for_lp(c.lp);
  ASSERT_TRUE(structure_ok(load(solver.ws, c.lp)));
  const LpInfo first = lp_solve(solver.ws);
  ASSERT_EQ(first.status, LpStatus::kOptimal);
  EXPECT_FALSE(first.warm_start);
  const LpInfo again = lp_solve(solver.ws);  // nothing changed: warm, no pivots needed
  EXPECT_TRUE(again.warm_start);
  EXPECT_EQ(again.status, LpStatus::kOptimal);
  EXPECT_EQ(again.phase1_iterations, 0);
  EXPECT_EQ(again.iterations, 0);
  lp_discard_basis(solver.ws);
  const LpInfo third = lp_solve(solver.ws);
  EXPECT_FALSE(third.warm_start);
  EXPECT_EQ(third.status, LpStatus::kOptimal);
  EXPECT_EQ(third.iterations, first.iterations);
  EXPECT_TRUE(objectives_agree(third.objective, c.known_objective, kTol));
}

// ---------------------------------------------------------------------------------------------
// Errors.

LpStatus load_and_solve(Solver& solver, const DenseLp& lp) {
  const LpStatus s = load(solver.ws, lp);
  if (!structure_ok(s)) return s;
  return lp_solve(solver.ws).status;
}

DenseLp small_valid_lp() {
  return make_lp(2, 3, {1, 2, 0, 0, 1, 1}, {1, 1, 1}, {0, 0, 0}, {1, kInf, 2}, {0.5, -kInf},
                 {kInf, 3});
}

TEST(LpSolverErrors, NaNInputsAreInvalid) {
  const double nan = std::nan("");
  Solver solver(4, 4, 16);
  ASSERT_TRUE(structure_ok(solver.create_status));
  ASSERT_EQ(load_and_solve(solver, small_valid_lp()), LpStatus::kOptimal);
  {
    DenseLp lp = small_valid_lp();
    lp.at(1, 2) = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN coefficient";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.cost[1] = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN cost";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.col_lower[0] = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN column lower";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.col_upper[2] = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN column upper";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.row_lower[0] = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN row lower";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.row_upper[1] = nan;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "NaN row upper";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.at(0, 0) = kInf;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "infinite coefficient";
  }
  // After lp_end: lp_set_cost / lp_set_column_bounds / lp_set_row_bounds with NaN.
  const DenseLp lp = small_valid_lp();
  ASSERT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  auto after = [&](LpStatus s) { return structure_ok(s) ? lp_solve(solver.ws).status : s; };
  EXPECT_EQ(after(lp_set_cost(solver.ws, 0, nan)), LpStatus::kInvalidInput);
  ASSERT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  EXPECT_EQ(after(lp_set_column_bounds(solver.ws, 1, nan, 1.0)), LpStatus::kInvalidInput);
  ASSERT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  EXPECT_EQ(after(lp_set_row_bounds(solver.ws, 1, 0.0, nan)), LpStatus::kInvalidInput);
}

TEST(LpSolverErrors, InconsistentBoundsAreInvalid) {
  Solver solver(4, 4, 16);
  {
    DenseLp lp = small_valid_lp();
    lp.col_lower[1] = 2.0, lp.col_upper[1] = 1.0;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "column lower > upper";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.row_lower[0] = 4.0, lp.row_upper[0] = 3.0;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "row lower > upper";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.col_lower[0] = kInf, lp.col_upper[0] = kInf;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "column fixed at +inf";
  }
  {
    DenseLp lp = small_valid_lp();
    lp.row_lower[1] = -kInf, lp.row_upper[1] = -kInf;
    EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kInvalidInput) << "row fixed at -inf";
  }
  const DenseLp lp = small_valid_lp();
  ASSERT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  const LpStatus s = lp_set_column_bounds(solver.ws, 0, 1.0, 0.0);
  EXPECT_EQ(structure_ok(s) ? lp_solve(solver.ws).status : s, LpStatus::kInvalidInput);
  ASSERT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  const LpStatus r = lp_set_row_bounds(solver.ws, 0, 1.0, 0.0);
  EXPECT_EQ(structure_ok(r) ? lp_solve(solver.ws).status : r, LpStatus::kInvalidInput);
}

TEST(LpSolverErrors, BadIndicesAreInvalid) {
  Solver solver(4, 4, 16);
  const int rows_bad[1] = {2};
  const int rows_neg[1] = {-1};
  const double one[1] = {1.0};
  ASSERT_TRUE(structure_ok(lp_begin(solver.ws, 2, 1)));
  EXPECT_EQ(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 1, rows_bad, one), LpStatus::kInvalidInput);
  ASSERT_TRUE(structure_ok(lp_begin(solver.ws, 2, 1)));
  EXPECT_EQ(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 1, rows_neg, one), LpStatus::kInvalidInput);
  ASSERT_TRUE(structure_ok(lp_begin(solver.ws, 2, 1)));
  EXPECT_EQ(lp_add_column(solver.ws, 0.0, 1.0, 1.0, -1, rows_neg, one), LpStatus::kInvalidInput);
  ASSERT_EQ(load_and_solve(solver, small_valid_lp()), LpStatus::kOptimal);
  EXPECT_EQ(lp_set_row_bounds(solver.ws, 2, 0.0, 1.0), LpStatus::kInvalidInput);
  EXPECT_EQ(lp_set_row_bounds(solver.ws, -1, 0.0, 1.0), LpStatus::kInvalidInput);
  EXPECT_EQ(lp_set_cost(solver.ws, 3, 1.0), LpStatus::kInvalidInput);
  EXPECT_EQ(lp_set_column_bounds(solver.ws, -1, 0.0, 1.0), LpStatus::kInvalidInput);
  EXPECT_EQ(lp_begin(solver.ws, -1, 2), LpStatus::kInvalidInput);
}

TEST(LpSolverErrors, CapacityExceeded) {
  Solver solver(5, 5, 10);
  ASSERT_TRUE(structure_ok(solver.create_status));
  EXPECT_EQ(lp_begin(solver.ws, 6, 3), LpStatus::kCapacityExceeded);
  EXPECT_EQ(lp_begin(solver.ws, 3, 6), LpStatus::kCapacityExceeded);
  // 3 x 4 dense = 12 non-zeros > 10.
  DenseLp lp(3, 4);
  for (double& v : lp.a) v = 1.0;
  for (int j = 0; j < 4; ++j) lp.col_upper[idx(j)] = 1.0, lp.cost[idx(j)] = 1.0;
  for (int i = 0; i < 3; ++i) lp.row_lower[idx(i)] = 0.0, lp.row_upper[idx(i)] = 4.0;
  EXPECT_EQ(load(solver.ws, lp), LpStatus::kCapacityExceeded);
  // At exactly the capacity it works.
  lp.at(0, 0) = 0.0, lp.at(1, 1) = 0.0;
  EXPECT_EQ(load_and_solve(solver, lp), LpStatus::kOptimal);
  DenseLp full(5, 2);
  for (double& v : full.a) v = 1.0;
  full.col_upper = {1.0, 1.0}, full.row_lower = {0, 0, 0, 0, 0}, full.row_upper = {2, 2, 2, 2, 2};
  EXPECT_EQ(load_and_solve(solver, full), LpStatus::kOptimal);
}

TEST(LpSolverErrors, WrongNumberOfColumns) {
  Solver solver(4, 4, 16);
  const int rows[2] = {0, 1};
  const double vals[2] = {1.0, 1.0};
  // Too few columns before lp_end.
  ASSERT_TRUE(structure_ok(lp_begin(solver.ws, 2, 3)));
  ASSERT_TRUE(structure_ok(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 2, rows, vals)));
  ASSERT_TRUE(structure_ok(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 2, rows, vals)));
  ASSERT_TRUE(structure_ok(lp_set_row_bounds(solver.ws, 0, 0.0, 1.0)));
  ASSERT_TRUE(structure_ok(lp_set_row_bounds(solver.ws, 1, 0.0, 1.0)));
  EXPECT_EQ(lp_end(solver.ws), LpStatus::kInvalidInput);
  EXPECT_NE(lp_solve(solver.ws).status, LpStatus::kOptimal) << "solved an unfinished LP";
  // Too many columns (within the capacity).
  ASSERT_TRUE(structure_ok(lp_begin(solver.ws, 2, 1)));
  ASSERT_TRUE(structure_ok(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 2, rows, vals)));
  EXPECT_EQ(lp_add_column(solver.ws, 0.0, 1.0, 1.0, 2, rows, vals), LpStatus::kInvalidInput);
  // lp_solve before any lp_end.
  Solver fresh(4, 4, 16);
  EXPECT_NE(lp_solve(fresh.ws).status, LpStatus::kOptimal);
}

TEST(LpSolverErrors, IterationLimit) {
  // n free columns x_j with rows x_j <= 1 and costs -1: every x_j must enter the basis, so at
  // least n pivots are needed.
  const int n = 6;
  DenseLp lp(n, n);
  for (int j = 0; j < n; ++j) {
    lp.at(j, j) = 1.0;
    lp.cost[idx(j)] = -1.0;
    lp.col_lower[idx(j)] = -kInf, lp.col_upper[idx(j)] = kInf;
    lp.row_lower[idx(j)] = -kInf, lp.row_upper[idx(j)] = 1.0;
  }
  Solver solver = Solver::for_lp(lp);
  ASSERT_TRUE(structure_ok(load(solver.ws, lp)));
  LpSettings settings;
  settings.max_iterations = 1;
  const LpInfo limited = lp_solve(solver.ws, settings);
  EXPECT_EQ(limited.status, LpStatus::kIterationLimit);
  EXPECT_LE(limited.iterations, 1);
  // Continuing with the default limit finishes the job.
  const LpInfo info = lp_solve(solver.ws);
  ASSERT_EQ(info.status, LpStatus::kOptimal);
  EXPECT_NEAR(info.objective, -static_cast<double>(n), 1e-12);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(lp_row_dual(solver.ws, i), -1.0, 1e-12);
  const Solution fresh = solve_fresh(lp);
  EXPECT_GE(fresh.info.iterations, n);
  EXPECT_TRUE(verify_optimal(lp, fresh, kTol));
}

// ---------------------------------------------------------------------------------------------
// Determinism and memory.

TEST(LpSolverDeterminism, FreshWorkspacesGiveBitIdenticalResults) {
  for (unsigned k = 0; k < 30; ++k) {
    const unsigned seed = 9500 + k;
    Rng rng(seed);
    int m = 0, n = 0;
    random_size(rng, m, n);
    const Case c = k % 3 == 0   ? make_feasible_random(seed, m, n, 0.5, false)
                   : k % 3 == 1 ? make_kkt_optimal(seed, m, n, 0.4)
                                : make_infeasible_farkas(seed, m, n, 1.0);
    const LpCapacity cap{c.lp.rows, c.lp.cols, std::max(c.lp.nonzeros(), 1)};
    // Two workspaces at different (odd) memory offsets.
    const std::size_t bytes = lp_memsize(cap);
    std::vector<std::byte> mem1(bytes + 16), mem2(bytes + 16);
    LpWorkspace ws1{}, ws2{};
    ASSERT_TRUE(structure_ok(lp_create(cap, mem1.data() + 1, bytes, &ws1)));
    ASSERT_TRUE(structure_ok(lp_create(cap, mem2.data() + 7, bytes, &ws2)));
    ASSERT_TRUE(structure_ok(load(ws1, c.lp)));
    ASSERT_TRUE(structure_ok(load(ws2, c.lp)));
    const LpInfo i1 = lp_solve(ws1);
    const LpInfo i2 = lp_solve(ws2);
    ASSERT_EQ(i1.status, i2.status) << "seed " << seed;
    EXPECT_EQ(i1.iterations, i2.iterations) << "seed " << seed;
    if (i1.status != LpStatus::kOptimal) continue;
    for (int j = 0; j < c.lp.cols; ++j) {
      const double x1 = lp_column_value(ws1, j), x2 = lp_column_value(ws2, j);
      EXPECT_EQ(std::memcmp(&x1, &x2, sizeof(double)), 0) << "seed " << seed << " x" << j;
    }
    for (int i = 0; i < c.lp.rows; ++i) {
      const double y1 = lp_row_dual(ws1, i), y2 = lp_row_dual(ws2, i);
      EXPECT_EQ(std::memcmp(&y1, &y2, sizeof(double)), 0) << "seed " << seed << " y" << i;
    }
  }
}

TEST(LpSolverMemory, CreateRejectsTooSmallBuffer) {
  const LpCapacity cap{10, 20, 100};
  const std::size_t bytes = lp_memsize(cap);
  ASSERT_GT(bytes, 0u);
  EXPECT_GE(lp_memsize(LpCapacity{20, 20, 100}), bytes);
  EXPECT_GE(lp_memsize(LpCapacity{10, 40, 100}), bytes);
  EXPECT_GE(lp_memsize(LpCapacity{10, 20, 200}), bytes);
  std::vector<std::byte> mem(bytes);
  LpWorkspace ws{};
  const LpStatus small = lp_create(cap, mem.data(), bytes - 1, &ws);
  EXPECT_FALSE(structure_ok(small)) << to_string(small);
  const LpStatus null = lp_create(cap, nullptr, bytes, &ws);
  EXPECT_FALSE(structure_ok(null)) << to_string(null);
  EXPECT_TRUE(structure_ok(lp_create(cap, mem.data(), bytes, &ws)));
}

TEST(LpSolverMemory, StaysInsideItsBuffer) {
  const LpCapacity cap{30, 60, 30 * 60};
  const std::size_t bytes = lp_memsize(cap);
  constexpr std::size_t kPad = 256;
  std::vector<std::byte> mem(bytes + 2 * kPad, std::byte{0xA5});
  LpWorkspace ws{};
  ASSERT_TRUE(structure_ok(lp_create(cap, mem.data() + kPad + 3, bytes, &ws)));
  for (unsigned k = 0; k < 20; ++k) {
    const unsigned seed = 9700 + k;
    const Case c =
        k % 2 == 0 ? make_kkt_optimal(seed, 30, 60, 1.0) : make_unbounded(seed, 30, 60, 1.0);
    ASSERT_TRUE(structure_ok(load(ws, c.lp)));
    (void)lp_solve(ws);
  }
  for (std::size_t b = 0; b < kPad + 3; ++b) ASSERT_EQ(mem[b], std::byte{0xA5}) << "before " << b;
  for (std::size_t b = kPad + 3 + bytes; b < mem.size(); ++b) {
    ASSERT_EQ(mem[b], std::byte{0xA5}) << "after +" << b - kPad - 3 - bytes;
  }
}

// The header promises no allocation after lp_create().
TEST(LpSolverMemory, NoHeapAllocationAfterCreate) {
  const Case a = make_kkt_optimal(9800, 40, 80, 0.5);
  ContactLpOptions o;
  o.contacts = 4;
  ContactLp contact = make_contact_lp(9801, o);
  const double d[3] = {0.3, -0.8, 0.52};
  set_direction(contact, d);
  Solver solver(60, 120, 60 * 120);
  ASSERT_TRUE(structure_ok(solver.create_status));
  // Prepare the column data before arming the guard.
  struct Column {
    std::vector<int> rows;
    std::vector<double> values;
  };
  auto columns_of = [](const DenseLp& lp) {
    std::vector<Column> cols(idx(lp.cols));
    for (int j = 0; j < lp.cols; ++j) {
      for (int i = 0; i < lp.rows; ++i) {
        if (lp.at(i, j) != 0.0) {
          cols[idx(j)].rows.push_back(i), cols[idx(j)].values.push_back(lp.at(i, j));
        }
      }
    }
    return cols;
  };
  const std::vector<Column> ca = columns_of(a.lp), cc = columns_of(contact.lp);
  LpInfo results[3];
  balance::test::AllocationGuard guard;
  for (int pass = 0; pass < 2; ++pass) {
    const DenseLp& lp = pass == 0 ? a.lp : contact.lp;
    const std::vector<Column>& cols = pass == 0 ? ca : cc;
    bool ok = structure_ok(lp_begin(solver.ws, lp.rows, lp.cols));
    for (int j = 0; j < lp.cols; ++j) {
      const Column& col = cols[idx(j)];
      ok = ok && structure_ok(lp_add_column(solver.ws, lp.col_lower[idx(j)], lp.col_upper[idx(j)],
                                            lp.cost[idx(j)], static_cast<int>(col.rows.size()),
                                            col.rows.data(), col.values.data()));
    }
    for (int i = 0; i < lp.rows; ++i) {
      ok = ok && structure_ok(
                     lp_set_row_bounds(solver.ws, i, lp.row_lower[idx(i)], lp.row_upper[idx(i)]));
    }
    ok = ok && structure_ok(lp_end(solver.ws));
    results[pass] = ok ? lp_solve(solver.ws) : LpInfo{LpStatus::kInvalidInput};
  }
  bool ok = structure_ok(lp_set_cost(solver.ws, contact.com_col, 1.0));
  results[2] = ok ? lp_solve(solver.ws) : LpInfo{LpStatus::kInvalidInput};
  const std::size_t allocations = guard.count();
  guard.release();
  EXPECT_EQ(allocations, 0u) << guard.report();
  EXPECT_EQ(results[0].status, LpStatus::kOptimal);
  EXPECT_EQ(results[1].status, LpStatus::kOptimal);
  EXPECT_EQ(results[2].status, LpStatus::kOptimal);
}

TEST(LpSolverStatus, ToStringNamesEveryStatus) {
  for (LpStatus s : {LpStatus::kOk, LpStatus::kOptimal, LpStatus::kInfeasible, LpStatus::kUnbounded,
                     LpStatus::kIterationLimit, LpStatus::kNumericalFailure,
                     LpStatus::kInvalidInput, LpStatus::kCapacityExceeded, LpStatus::kNotSolved}) {
    ASSERT_NE(to_string(s), nullptr);
    EXPECT_GT(std::strlen(to_string(s)), 0u);
  }
}

}  // namespace
}  // namespace balance::lptest
