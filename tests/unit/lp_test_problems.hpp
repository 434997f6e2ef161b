#pragma once
// Test-only helpers for the LP solver tests (test_lp_solver.cpp, test_lp_solver_glpk.cpp):
// one in-memory LP description (dense matrix + bounds), a loader into our workspace, random
// generators whose answer is known by construction, and an independent optimality check
// (primal feasibility + KKT with the solver's duals).
//
// Conventions the checks assume (the header's comment on lp_row_dual):
//   minimise c^T x,  row_lower <= A x <= row_upper,  col_lower <= x <= col_upper.
//   y = lp_row_dual, z = lp_reduced_cost. Stationarity:  c - A^T y - z = 0.
//   y_i = d(objective)/d(active row bound), so for a minimisation
//     y_i >= 0 if row i is at its lower bound, y_i <= 0 at its upper bound, y_i = 0 if
//     strictly between (any sign for an equality row);
//   z_j >= 0 if x_j is at its lower bound, z_j <= 0 at its upper bound, z_j = 0 if strictly
//     between or free (any sign for a fixed column).
//   A non-zero multiplier on a side whose bound is infinite is a violation.
//
// Success status of the set-up calls (lp_create, lp_begin, lp_add_column, lp_set_row_bounds,
// lp_end, lp_set_cost, lp_set_column_bounds) is LpStatus::kOk (see structure_ok()).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "balance/lp_solver.hpp"

namespace balance::lptest {

inline constexpr double kInf = kLpInfinity;

inline bool structure_ok(LpStatus s) { return s == LpStatus::kOk; }

// ---------------------------------------------------------------------------------------------
// Problem description.
struct DenseLp {
  int rows = 0;
  int cols = 0;
  std::vector<double> a;  // row-major rows x cols
  std::vector<double> cost, col_lower, col_upper, row_lower, row_upper;

  DenseLp() = default;
  DenseLp(int m, int n)
      : rows(m),
        cols(n),
        a(static_cast<std::size_t>(m) * static_cast<std::size_t>(n), 0.0),
        cost(static_cast<std::size_t>(n), 0.0),
        col_lower(static_cast<std::size_t>(n), 0.0),
        col_upper(static_cast<std::size_t>(n), 0.0),
        row_lower(static_cast<std::size_t>(m), 0.0),
        row_upper(static_cast<std::size_t>(m), 0.0) {}

  double& at(int i, int j) {
    return a[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
             static_cast<std::size_t>(j)];
  }
  double at(int i, int j) const {
    return a[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) +
             static_cast<std::size_t>(j)];
  }
  int nonzeros() const {
    int count = 0;
    for (double v : a) count += v != 0.0 ? 1 : 0;
    return count;
  }
  // Appends a copy of row `src` with the given bounds.
  void append_row(const std::vector<double>& coefficients, double lower, double upper) {
    a.insert(a.end(), coefficients.begin(), coefficients.end());
    row_lower.push_back(lower);
    row_upper.push_back(upper);
    ++rows;
  }
  std::vector<double> row(int i) const {
    return std::vector<double>(a.begin() + static_cast<std::ptrdiff_t>(i) * cols,
                               a.begin() + static_cast<std::ptrdiff_t>(i + 1) * cols);
  }
};

inline std::size_t idx(int i) { return static_cast<std::size_t>(i); }

// Text form used for reproducers in tests/data/lp_failures/ (one value per token, "inf"/"-inf").
inline std::string to_text(const DenseLp& lp) {
  std::ostringstream out;
  out.precision(17);
  out << "dense_lp " << lp.rows << " " << lp.cols << "\n";
  auto put = [&out](double v) {
    if (v == kInf) {
      out << "inf";
    } else if (v == -kInf) {
      out << "-inf";
    } else {
      out << v;
    }
  };
  out << "cost";
  for (double v : lp.cost) out << " ", put(v);
  out << "\ncol_lower";
  for (double v : lp.col_lower) out << " ", put(v);
  out << "\ncol_upper";
  for (double v : lp.col_upper) out << " ", put(v);
  out << "\nrow_lower";
  for (double v : lp.row_lower) out << " ", put(v);
  out << "\nrow_upper";
  for (double v : lp.row_upper) out << " ", put(v);
  out << "\nmatrix\n";
  for (int i = 0; i < lp.rows; ++i) {
    for (int j = 0; j < lp.cols; ++j) {
      if (j > 0) out << " ";
      put(lp.at(i, j));
    }
    out << "\n";
  }
  return out.str();
}

// If BALANCE_LP_FAILURE_DIR is set, failing LPs are written there as <name>.txt.
inline void dump_failure(const std::string& name, const DenseLp& lp, const std::string& note) {
  const char* dir = std::getenv("BALANCE_LP_FAILURE_DIR");
  if (dir == nullptr || *dir == '\0') return;
  const std::string path = std::string(dir) + "/" + name + ".txt";
  if (std::FILE* f = std::fopen(path.c_str(), "w")) {
    const std::string text = "# " + note + "\n" + to_text(lp);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
}

// ---------------------------------------------------------------------------------------------
// Our solver over caller-owned memory.
struct Solver {
  LpCapacity capacity;
  std::vector<std::byte> memory;
  LpWorkspace ws{};
  LpStatus create_status = LpStatus::kNotSolved;

  explicit Solver(LpCapacity cap) : capacity(cap), memory(lp_memsize(cap)) {
    create_status = lp_create(capacity, memory.data(), memory.size(), &ws);
  }
  Solver(int max_rows, int max_cols, int max_nonzeros)
      : Solver(LpCapacity{max_rows, max_cols, max_nonzeros}) {}
  static Solver for_lp(const DenseLp& lp) {
    return Solver(std::max(lp.rows, 1), std::max(lp.cols, 1), std::max(lp.nonzeros(), 1));
  }
};

// Loads lp (lp_begin, one lp_add_column per column with the non-zeros, row bounds, lp_end).
// Returns the first status that is not ok, or the status of lp_end.
inline LpStatus load(LpWorkspace& ws, const DenseLp& lp, bool keep_basis = false) {
  LpStatus s = lp_begin(ws, lp.rows, lp.cols, keep_basis);
  if (!structure_ok(s)) return s;
  std::vector<int> rows_of_col;
  std::vector<double> vals_of_col;
  for (int j = 0; j < lp.cols; ++j) {
    rows_of_col.clear();
    vals_of_col.clear();
    for (int i = 0; i < lp.rows; ++i) {
      const double v = lp.at(i, j);
      if (v != 0.0) {  // NaN != 0 too: NaN coefficients are passed on
        rows_of_col.push_back(i);
        vals_of_col.push_back(v);
      }
    }
    s = lp_add_column(ws, lp.col_lower[idx(j)], lp.col_upper[idx(j)], lp.cost[idx(j)],
                      static_cast<int>(rows_of_col.size()), rows_of_col.data(), vals_of_col.data());
    if (!structure_ok(s)) return s;
  }
  for (int i = 0; i < lp.rows; ++i) {
    s = lp_set_row_bounds(ws, i, lp.row_lower[idx(i)], lp.row_upper[idx(i)]);
    if (!structure_ok(s)) return s;
  }
  return lp_end(ws);
}

struct Solution {
  LpInfo info;
  std::vector<double> x, row_activity, row_dual, reduced_cost;
  double objective = 0.0;
};

inline Solution read_solution(const LpWorkspace& ws, const LpInfo& info, const DenseLp& lp) {
  Solution s;
  s.info = info;
  if (info.status != LpStatus::kOptimal) return s;
  for (int j = 0; j < lp.cols; ++j) {
    s.x.push_back(lp_column_value(ws, j));
    s.reduced_cost.push_back(lp_reduced_cost(ws, j));
  }
  for (int i = 0; i < lp.rows; ++i) {
    s.row_activity.push_back(lp_row_activity(ws, i));
    s.row_dual.push_back(lp_row_dual(ws, i));
  }
  s.objective = lp_objective(ws);
  return s;
}

// Cold solve in a fresh workspace sized for lp.
inline Solution solve_fresh(const DenseLp& lp, const LpSettings& settings = LpSettings{}) {
  Solver solver = Solver::for_lp(lp);
  Solution out;
  if (!structure_ok(solver.create_status)) {
    out.info.status = solver.create_status;
    return out;
  }
  const LpStatus loaded = load(solver.ws, lp);
  if (!structure_ok(loaded)) {
    out.info.status = loaded;
    return out;
  }
  const LpInfo info = lp_solve(solver.ws, settings);
  return read_solution(solver.ws, info, lp);
}

// ---------------------------------------------------------------------------------------------
// Independent optimality certificate: primal feasibility, stationarity, dual signs w.r.t. the
// active bounds, complementarity and zero duality gap. Does not trust the solver's objective.
inline ::testing::AssertionResult verify_optimal(const DenseLp& lp, const Solution& s,
                                                 double tol = 1e-7) {
  std::ostringstream err;
  err.precision(12);
  int problems = 0;
  auto fail = [&](const std::string& what) {
    if (problems < 8) err << "  " << what << "\n";
    ++problems;
  };
  if (s.info.status != LpStatus::kOptimal) {
    return ::testing::AssertionFailure() << "status " << to_string(s.info.status);
  }
  const std::size_t m = idx(lp.rows);
  const std::size_t n = idx(lp.cols);
  if (s.x.size() != n || s.row_dual.size() != m) {
    return ::testing::AssertionFailure() << "solution size";
  }
  auto near_bound = [tol](double v, double bound, double scale) {
    return std::isfinite(bound) &&
           std::abs(v - bound) <= tol * (1.0 + std::max(scale, std::abs(bound)));
  };
  // Primal: columns.
  double primal_obj = 0.0, primal_obj_scale = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double xj = s.x[j];
    if (!std::isfinite(xj)) {
      fail("x[" + std::to_string(j) + "] not finite");
      continue;
    }
    const double lo = lp.col_lower[j], hi = lp.col_upper[j];
    if (xj < lo - tol * (1.0 + std::abs(lo)) || xj > hi + tol * (1.0 + std::abs(hi))) {
      std::ostringstream o;
      o.precision(12);
      o << "column " << j << " x=" << xj << " outside [" << lo << ", " << hi << "]";
      fail(o.str());
    }
    primal_obj += lp.cost[j] * xj;
    primal_obj_scale += std::abs(lp.cost[j] * xj);
  }
  // Primal: rows (activity recomputed from x).
  std::vector<double> r(m, 0.0), r_scale(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const double aij = lp.at(static_cast<int>(i), static_cast<int>(j));
      r[i] += aij * s.x[j];
      r_scale[i] += std::abs(aij * s.x[j]);
    }
    const double lo = lp.row_lower[i], hi = lp.row_upper[i];
    const double scale_lo = 1.0 + std::max(std::abs(lo), r_scale[i]);
    const double scale_hi = 1.0 + std::max(std::abs(hi), r_scale[i]);
    if (r[i] < lo - tol * scale_lo || r[i] > hi + tol * scale_hi) {
      std::ostringstream o;
      o.precision(12);
      o << "row " << i << " A x=" << r[i] << " outside [" << lo << ", " << hi << "]";
      fail(o.str());
    }
    if (std::abs(s.row_activity[i] - r[i]) > tol * (1.0 + r_scale[i])) {
      std::ostringstream o;
      o.precision(12);
      o << "row " << i << " lp_row_activity=" << s.row_activity[i] << " but A x=" << r[i];
      fail(o.str());
    }
  }
  if (std::abs(s.objective - primal_obj) > tol * (1.0 + primal_obj_scale)) {
    std::ostringstream o;
    o.precision(15);
    o << "lp_objective=" << s.objective << " but c.x=" << primal_obj;
    fail(o.str());
  }
  // Dual scale: the size of the numbers entering stationarity.
  double dual_scale = 1.0;
  for (std::size_t i = 0; i < m; ++i) dual_scale = std::max(dual_scale, std::abs(s.row_dual[i]));
  for (std::size_t j = 0; j < n; ++j) dual_scale = std::max(dual_scale, std::abs(lp.cost[j]));
  const double dtol = tol * dual_scale;
  double dual_obj = 0.0, dual_obj_scale = 0.0;
  // Stationarity and column multipliers.
  for (std::size_t j = 0; j < n; ++j) {
    double aty = 0.0, aty_scale = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double t = lp.at(static_cast<int>(i), static_cast<int>(j)) * s.row_dual[i];
      aty += t;
      aty_scale += std::abs(t);
    }
    const double zj = s.reduced_cost[j];
    if (!std::isfinite(zj) ||
        std::abs(lp.cost[j] - aty - zj) > tol * (1.0 + std::abs(lp.cost[j]) + aty_scale)) {
      std::ostringstream o;
      o.precision(12);
      o << "stationarity column " << j << " (bounds [" << lp.col_lower[j] << ", " << lp.col_upper[j]
        << "], x=" << s.x[j] << "): c=" << lp.cost[j] << " A^T y=" << aty << " z=" << zj
        << " (c - A^T y = " << lp.cost[j] - aty << ")";
      fail(o.str());
    }
    const double lo = lp.col_lower[j], hi = lp.col_upper[j];
    const double scale = std::abs(s.x[j]);
    double active = s.x[j];
    if (zj > dtol) {
      if (!near_bound(s.x[j], lo, scale)) {
        std::ostringstream o;
        o.precision(12);
        o << "column " << j << " z=" << zj << " > 0 but x=" << s.x[j] << " not at lower " << lo;
        fail(o.str());
      }
      active = lo;
    } else if (zj < -dtol) {
      if (!near_bound(s.x[j], hi, scale)) {
        std::ostringstream o;
        o.precision(12);
        o << "column " << j << " z=" << zj << " < 0 but x=" << s.x[j] << " not at upper " << hi;
        fail(o.str());
      }
      active = hi;
    }
    if (std::isfinite(active)) {
      dual_obj += zj * active;
      dual_obj_scale += std::abs(zj * active);
    }
  }
  // Row multipliers.
  for (std::size_t i = 0; i < m; ++i) {
    const double yi = s.row_dual[i];
    if (!std::isfinite(yi)) {
      fail("row dual " + std::to_string(i) + " not finite");
      continue;
    }
    const double lo = lp.row_lower[i], hi = lp.row_upper[i];
    double active = r[i];
    if (yi > dtol) {
      if (!near_bound(r[i], lo, r_scale[i])) {
        std::ostringstream o;
        o.precision(12);
        o << "row " << i << " y=" << yi << " > 0 but A x=" << r[i] << " not at lower " << lo;
        fail(o.str());
      }
      active = lo;
    } else if (yi < -dtol) {
      if (!near_bound(r[i], hi, r_scale[i])) {
        std::ostringstream o;
        o.precision(12);
        o << "row " << i << " y=" << yi << " < 0 but A x=" << r[i] << " not at upper " << hi;
        fail(o.str());
      }
      active = hi;
    }
    if (std::isfinite(active)) {
      dual_obj += yi * active;
      dual_obj_scale += std::abs(yi * active);
    }
  }
  // Zero duality gap: c^T x equals the dual objective built from the active bounds.
  if (std::abs(primal_obj - dual_obj) > tol * (1.0 + std::max(primal_obj_scale, dual_obj_scale))) {
    std::ostringstream o;
    o.precision(15);
    o << "duality gap: primal " << primal_obj << " dual " << dual_obj;
    fail(o.str());
  }
  if (problems == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << problems << " KKT violations:\n" << err.str();
}

inline bool objectives_agree(double a, double b, double rel) {
  return std::abs(a - b) <= rel * (1.0 + std::max(std::abs(a), std::abs(b)));
}

// ---------------------------------------------------------------------------------------------
// Random generators. Each case carries what is known by construction.
enum class Truth {
  kOptimal,
  kInfeasible,
  kUnbounded,
  kFeasible /* optimal or unbounded */,
  kUnknown
};

inline const char* to_string(Truth t) {
  switch (t) {
    case Truth::kOptimal:
      return "optimal";
    case Truth::kInfeasible:
      return "infeasible";
    case Truth::kUnbounded:
      return "unbounded";
    case Truth::kFeasible:
      return "feasible";
    case Truth::kUnknown:
      return "unknown";
  }
  return "?";
}

struct Case {
  DenseLp lp;
  Truth truth = Truth::kUnknown;
  double known_objective = std::nan("");  // kOptimal cases built from KKT
  std::string family;
  unsigned seed = 0;
  std::string name() const { return family + "_seed" + std::to_string(seed); }
};

using Rng = std::mt19937;

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniform_int(Rng& rng, int lo, int hi) {  // inclusive
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
inline bool coin(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }

enum class ColType { kFree, kBoxed, kFixed, kLowerOnly, kUpperOnly };
enum class RowType { kEquality, kRanged, kLowerOnly, kUpperOnly, kFree };

struct TypeMix {
  // Relative weights.
  double col_free = 1, col_boxed = 3, col_fixed = 0.5, col_lower = 3, col_upper = 1;
  double row_eq = 1, row_ranged = 1, row_lower = 2, row_upper = 2, row_free = 0.3;
};

inline ColType pick_col(Rng& rng, const TypeMix& t) {
  std::discrete_distribution<int> d(
      {t.col_free, t.col_boxed, t.col_fixed, t.col_lower, t.col_upper});
  return static_cast<ColType>(d(rng));
}
inline RowType pick_row(Rng& rng, const TypeMix& t) {
  std::discrete_distribution<int> d({t.row_eq, t.row_ranged, t.row_lower, t.row_upper, t.row_free});
  return static_cast<RowType>(d(rng));
}

// Matrix entry: continuous, or small integers (more ties, more degeneracy).
inline double entry(Rng& rng, bool integer) {
  if (integer) {
    int v = 0;
    while (v == 0) v = uniform_int(rng, -4, 4);
    return static_cast<double>(v);
  }
  return uniform(rng, -1.0, 1.0);
}

inline void fill_matrix(Rng& rng, DenseLp& lp, double density, bool integer) {
  for (int i = 0; i < lp.rows; ++i) {
    for (int j = 0; j < lp.cols; ++j) lp.at(i, j) = coin(rng, density) ? entry(rng, integer) : 0.0;
  }
}

inline std::vector<double> activity(const DenseLp& lp, const std::vector<double>& x) {
  std::vector<double> r(idx(lp.rows), 0.0);
  for (int i = 0; i < lp.rows; ++i) {
    for (int j = 0; j < lp.cols; ++j) r[idx(i)] += lp.at(i, j) * x[idx(j)];
  }
  return r;
}

// Column bounds of a type around a point x0 (x0 inside).
inline void col_bounds_around(Rng& rng, ColType type, double x0, double& lo, double& hi) {
  switch (type) {
    case ColType::kFree:
      lo = -kInf, hi = kInf;
      break;
    case ColType::kBoxed:
      lo = x0 - (coin(rng, 0.3) ? 0.0 : uniform(rng, 0.0, 2.0));
      hi = x0 + (coin(rng, 0.3) ? 0.0 : uniform(rng, 0.0, 2.0));
      if (lo == hi) hi = lo + 1.0;
      break;
    case ColType::kFixed:
      lo = hi = x0;
      break;
    case ColType::kLowerOnly:
      lo = x0 - (coin(rng, 0.4) ? 0.0 : uniform(rng, 0.0, 2.0));
      hi = kInf;
      break;
    case ColType::kUpperOnly:
      lo = -kInf;
      hi = x0 + (coin(rng, 0.4) ? 0.0 : uniform(rng, 0.0, 2.0));
      break;
  }
}

inline void row_bounds_around(Rng& rng, RowType type, double r0, double& lo, double& hi) {
  switch (type) {
    case RowType::kEquality:
      lo = hi = r0;
      break;
    case RowType::kRanged:
      lo = r0 - (coin(rng, 0.3) ? 0.0 : uniform(rng, 0.0, 2.0));
      hi = r0 + (coin(rng, 0.3) ? 0.0 : uniform(rng, 0.0, 2.0));
      if (lo == hi) hi = lo + 0.5;
      break;
    case RowType::kLowerOnly:
      lo = r0 - (coin(rng, 0.4) ? 0.0 : uniform(rng, 0.0, 2.0));
      hi = kInf;
      break;
    case RowType::kUpperOnly:
      lo = -kInf;
      hi = r0 + (coin(rng, 0.4) ? 0.0 : uniform(rng, 0.0, 2.0));
      break;
    case RowType::kFree:
      lo = -kInf, hi = kInf;
      break;
  }
}

// Feasible by construction (a known x0 within all bounds); random costs, so the LP is optimal
// or unbounded.
inline Case make_feasible_random(unsigned seed, int m, int n, double density, bool integer,
                                 const TypeMix& mix = TypeMix{}) {
  Rng rng(seed);
  Case c;
  c.seed = seed;
  c.family = "feasible_random";
  c.truth = Truth::kFeasible;
  DenseLp& lp = c.lp;
  lp = DenseLp(m, n);
  fill_matrix(rng, lp, density, integer);
  std::vector<double> x0(idx(n));
  for (int j = 0; j < n; ++j) {
    x0[idx(j)] = integer ? static_cast<double>(uniform_int(rng, -3, 3)) : uniform(rng, -2.0, 2.0);
    col_bounds_around(rng, pick_col(rng, mix), x0[idx(j)], lp.col_lower[idx(j)],
                      lp.col_upper[idx(j)]);
    lp.cost[idx(j)] =
        integer ? static_cast<double>(uniform_int(rng, -5, 5)) : uniform(rng, -1.0, 1.0);
  }
  const std::vector<double> r0 = activity(lp, x0);
  for (int i = 0; i < m; ++i) {
    row_bounds_around(rng, pick_row(rng, mix), r0[idx(i)], lp.row_lower[idx(i)],
                      lp.row_upper[idx(i)]);
  }
  return c;
}

struct DegeneracyOptions {
  double zero_multiplier = 0.0;  // probability that an active bound gets multiplier 0
  double active = 0.6;           // probability that a bound is active at x*
  int duplicate_rows = 0;        // rows appended as copies of existing rows
  int combination_rows = 0;      // rows appended as combinations of two existing rows
  int zero_rows = 0;             // all-zero rows (bounds containing 0)
  int zero_cols = 0;             // columns forced to zero
  bool integer = false;
};

// Optimal by construction: pick x*, an active set, multipliers y, z with the signs of an
// optimum, then c = A^T y + z. The optimum value is c^T x*.
inline Case make_kkt_optimal(unsigned seed, int m, int n, double density,
                             const DegeneracyOptions& opt = DegeneracyOptions{},
                             const TypeMix& mix = TypeMix{}) {
  Rng rng(seed);
  Case c;
  c.seed = seed;
  c.family = "kkt_optimal";
  c.truth = Truth::kOptimal;
  DenseLp& lp = c.lp;
  lp = DenseLp(m, n);
  fill_matrix(rng, lp, density, opt.integer);
  for (int k = 0; k < opt.zero_cols && n > 0; ++k) {
    const int j = uniform_int(rng, 0, n - 1);
    for (int i = 0; i < m; ++i) lp.at(i, j) = 0.0;
  }
  // Extra rows: duplicates, combinations, zero rows.
  for (int k = 0; k < opt.duplicate_rows; ++k) {
    lp.append_row(lp.row(uniform_int(rng, 0, lp.rows - 1)), 0.0, 0.0);
  }
  for (int k = 0; k < opt.combination_rows; ++k) {
    const std::vector<double> r1 = lp.row(uniform_int(rng, 0, lp.rows - 1));
    const std::vector<double> r2 = lp.row(uniform_int(rng, 0, lp.rows - 1));
    const double w1 = opt.integer ? 1.0 : uniform(rng, -2.0, 2.0);
    const double w2 = opt.integer ? -2.0 : uniform(rng, -2.0, 2.0);
    std::vector<double> r(idx(n));
    for (int j = 0; j < n; ++j) r[idx(j)] = w1 * r1[idx(j)] + w2 * r2[idx(j)];
    lp.append_row(r, 0.0, 0.0);
  }
  for (int k = 0; k < opt.zero_rows; ++k) lp.append_row(std::vector<double>(idx(n), 0.0), 0, 0);
  // Shuffle the extra rows into the matrix (row order should not matter).
  {
    std::vector<int> perm(idx(lp.rows));
    for (int i = 0; i < lp.rows; ++i) perm[idx(i)] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    DenseLp shuffled = lp;
    for (int i = 0; i < lp.rows; ++i) {
      for (int j = 0; j < n; ++j) shuffled.at(i, j) = lp.at(perm[idx(i)], j);
    }
    lp = shuffled;
  }
  auto multiplier = [&](double sign) {
    if (coin(rng, opt.zero_multiplier)) return 0.0;
    return sign *
           (opt.integer ? static_cast<double>(uniform_int(rng, 1, 3)) : uniform(rng, 0.1, 2.0));
  };
  std::vector<double> x(idx(n)), z(idx(n), 0.0);
  for (int j = 0; j < n; ++j) {
    const double base =
        opt.integer ? static_cast<double>(uniform_int(rng, -3, 3)) : uniform(rng, -2.0, 2.0);
    const double width =
        opt.integer ? static_cast<double>(uniform_int(rng, 1, 3)) : uniform(rng, 0.2, 2.0);
    double& lo = lp.col_lower[idx(j)];
    double& hi = lp.col_upper[idx(j)];
    switch (pick_col(rng, mix)) {
      case ColType::kFree:
        lo = -kInf, hi = kInf, x[idx(j)] = base;
        break;
      case ColType::kFixed:
        lo = hi = x[idx(j)] = base;
        z[idx(j)] = multiplier(coin(rng, 0.5) ? 1.0 : -1.0);
        break;
      case ColType::kBoxed:
        lo = base, hi = base + width;
        if (coin(rng, opt.active)) {
          if (coin(rng, 0.5)) {
            x[idx(j)] = lo, z[idx(j)] = multiplier(1.0);
          } else {
            x[idx(j)] = hi, z[idx(j)] = multiplier(-1.0);
          }
        } else {
          x[idx(j)] = base + 0.5 * width;
        }
        break;
      case ColType::kLowerOnly:
        lo = base, hi = kInf;
        if (coin(rng, opt.active)) {
          x[idx(j)] = lo, z[idx(j)] = multiplier(1.0);
        } else {
          x[idx(j)] = lo + width;
        }
        break;
      case ColType::kUpperOnly:
        lo = -kInf, hi = base;
        if (coin(rng, opt.active)) {
          x[idx(j)] = hi, z[idx(j)] = multiplier(-1.0);
        } else {
          x[idx(j)] = hi - width;
        }
        break;
    }
  }
  const std::vector<double> r = activity(lp, x);
  std::vector<double> y(idx(lp.rows), 0.0);
  for (int i = 0; i < lp.rows; ++i) {
    const double ri = r[idx(i)];
    const double gap =
        opt.integer ? static_cast<double>(uniform_int(rng, 1, 3)) : uniform(rng, 0.2, 2.0);
    double& lo = lp.row_lower[idx(i)];
    double& hi = lp.row_upper[idx(i)];
    bool zero_row = true;
    for (int j = 0; j < n; ++j) zero_row = zero_row && lp.at(i, j) == 0.0;
    switch (pick_row(rng, mix)) {
      case RowType::kEquality:
        lo = hi = ri;
        y[idx(i)] = multiplier(coin(rng, 0.5) ? 1.0 : -1.0);
        break;
      case RowType::kRanged:
        if (coin(rng, opt.active)) {
          if (coin(rng, 0.5)) {
            lo = ri, hi = ri + gap, y[idx(i)] = multiplier(1.0);
          } else {
            lo = ri - gap, hi = ri, y[idx(i)] = multiplier(-1.0);
          }
        } else {
          lo = ri - gap, hi = ri + gap;
        }
        break;
      case RowType::kLowerOnly:
        hi = kInf;
        if (coin(rng, opt.active)) {
          lo = ri, y[idx(i)] = multiplier(1.0);
        } else {
          lo = ri - gap;
        }
        break;
      case RowType::kUpperOnly:
        lo = -kInf;
        if (coin(rng, opt.active)) {
          hi = ri, y[idx(i)] = multiplier(-1.0);
        } else {
          hi = ri + gap;
        }
        break;
      case RowType::kFree:
        lo = -kInf, hi = kInf;
        break;
    }
    if (zero_row) y[idx(i)] = 0.0;  // keeps c exact; a zero row's dual is arbitrary anyway
  }
  double objective = 0.0;
  for (int j = 0; j < n; ++j) {
    double cj = z[idx(j)];
    for (int i = 0; i < lp.rows; ++i) cj += lp.at(i, j) * y[idx(i)];
    lp.cost[idx(j)] = cj;
    objective += cj * x[idx(j)];
  }
  c.known_objective = objective;
  return c;
}

// Infeasible by a Farkas certificate y: g = A^T y, min over the column box of g^T x is M, and
// max over the row box of y^T s is M - delta < M, although y^T s = g^T x for any A x = s.
// Free columns only touch rows with y_i = 0 (so g_j = 0 exactly); one-sided columns get
// g_j with the sign that keeps M finite.
inline Case make_infeasible_farkas(unsigned seed, int m, int n, double density,
                                   const TypeMix& mix = TypeMix{}) {
  Rng rng(seed);
  Case c;
  c.seed = seed;
  c.family = "infeasible_farkas";
  c.truth = Truth::kInfeasible;
  DenseLp& lp = c.lp;
  lp = DenseLp(m, n);
  std::vector<double> y(idx(m), 0.0);
  double y_norm2 = 0.0;
  for (int i = 0; i < m; ++i) {
    if (coin(rng, 0.6) || (i == m - 1 && y_norm2 == 0.0)) {
      y[idx(i)] = (coin(rng, 0.5) ? 1.0 : -1.0) * uniform(rng, 0.2, 2.0);
      y_norm2 += y[idx(i)] * y[idx(i)];
    }
  }
  fill_matrix(rng, lp, density, false);
  std::vector<double> g(idx(n), 0.0);
  for (int j = 0; j < n; ++j) {
    const ColType type = pick_col(rng, mix);
    const double base = uniform(rng, -2.0, 2.0);
    double& lo = lp.col_lower[idx(j)];
    double& hi = lp.col_upper[idx(j)];
    auto project_to = [&](double target) {
      double dot = 0.0;
      for (int i = 0; i < m; ++i) dot += lp.at(i, j) * y[idx(i)];
      const double t = (target - dot) / y_norm2;
      for (int i = 0; i < m; ++i) {
        if (y[idx(i)] != 0.0) lp.at(i, j) += t * y[idx(i)];
      }
    };
    switch (type) {
      case ColType::kFree:
        lo = -kInf, hi = kInf;
        for (int i = 0; i < m; ++i) {
          if (y[idx(i)] != 0.0) lp.at(i, j) = 0.0;
        }
        break;
      case ColType::kBoxed:
        lo = base, hi = base + uniform(rng, 0.1, 2.0);
        break;
      case ColType::kFixed:
        lo = hi = base;
        break;
      case ColType::kLowerOnly:
        lo = base, hi = kInf;
        project_to(uniform(rng, 0.1, 1.0));
        break;
      case ColType::kUpperOnly:
        lo = -kInf, hi = base;
        project_to(-uniform(rng, 0.1, 1.0));
        break;
    }
  }
  double big_m = 0.0;  // min over the column box of g^T x
  for (int j = 0; j < n; ++j) {
    double gj = 0.0;
    for (int i = 0; i < m; ++i) gj += lp.at(i, j) * y[idx(i)];
    g[idx(j)] = gj;
    if (gj > 0.0) {
      big_m += gj * lp.col_lower[idx(j)];
    } else if (gj < 0.0) {
      big_m += gj * lp.col_upper[idx(j)];
    }
  }
  // Rows: types compatible with the sign of y_i (finite bound on the side y uses).
  double s_max = 0.0;
  for (int i = 0; i < m; ++i) {
    const double center = uniform(rng, -3.0, 3.0);
    const double width = uniform(rng, 0.0, 2.0);
    RowType type = pick_row(rng, mix);
    const double yi = y[idx(i)];
    if (yi > 0.0 && (type == RowType::kLowerOnly || type == RowType::kFree)) {
      type = RowType::kUpperOnly;
    }
    if (yi < 0.0 && (type == RowType::kUpperOnly || type == RowType::kFree)) {
      type = RowType::kLowerOnly;
    }
    double& lo = lp.row_lower[idx(i)];
    double& hi = lp.row_upper[idx(i)];
    switch (type) {
      case RowType::kEquality:
        lo = hi = center;
        break;
      case RowType::kRanged:
        lo = center - width, hi = center + width + 0.1;
        break;
      case RowType::kLowerOnly:
        lo = center, hi = kInf;
        break;
      case RowType::kUpperOnly:
        lo = -kInf, hi = center;
        break;
      case RowType::kFree:
        lo = -kInf, hi = kInf;
        break;
    }
    if (yi > 0.0) s_max += yi * hi;
    if (yi < 0.0) s_max += yi * lo;
  }
  // Shift one row with y_k != 0 (both bounds) so that s_max = M - delta.
  int k = 0;
  while (y[idx(k)] == 0.0) ++k;
  const double delta = uniform(rng, 0.1, 1.0);
  const double shift = (big_m - delta - s_max) / y[idx(k)];
  if (std::isfinite(lp.row_lower[idx(k)])) lp.row_lower[idx(k)] += shift;
  if (std::isfinite(lp.row_upper[idx(k)])) lp.row_upper[idx(k)] += shift;
  for (int j = 0; j < n; ++j) lp.cost[idx(j)] = uniform(rng, -1.0, 1.0);
  return c;
}

// Infeasible by simple contradictions inside an otherwise feasible random LP.
inline Case make_infeasible_simple(unsigned seed, int m, int n, double density) {
  Case c = make_feasible_random(seed, m, n, density, false);
  c.family = "infeasible_simple";
  c.truth = Truth::kInfeasible;
  Rng rng(seed ^ 0x9e3779b9u);
  DenseLp& lp = c.lp;
  const int kind = uniform_int(rng, 0, 2);
  if (kind == 0) {
    // A copy of a row with a disjoint range.
    const int i = uniform_int(rng, 0, lp.rows - 1);
    std::vector<double> row = lp.row(i);
    bool zero = std::all_of(row.begin(), row.end(), [](double v) { return v == 0.0; });
    if (zero) row[idx(uniform_int(rng, 0, n - 1))] = 1.0;
    // row <= u and 2 row >= 2 u + gap.
    if (zero) {
      for (int j = 0; j < n; ++j) lp.at(i, j) = row[idx(j)];
    }
    if (!std::isfinite(lp.row_upper[idx(i)])) lp.row_upper[idx(i)] = 1.0;
    if (lp.row_lower[idx(i)] > lp.row_upper[idx(i)]) lp.row_lower[idx(i)] = -kInf;
    for (double& v : row) v *= 2.0;
    lp.append_row(row, 2.0 * lp.row_upper[idx(i)] + uniform(rng, 0.1, 1.0), kInf);
  } else if (kind == 1) {
    // A singleton row that excludes the column's range.
    const int j = uniform_int(rng, 0, n - 1);
    lp.col_lower[idx(j)] = 0.0;
    lp.col_upper[idx(j)] = 1.0;
    std::vector<double> row(idx(n), 0.0);
    row[idx(j)] = uniform(rng, 0.5, 2.0);
    const double v = row[idx(j)] * uniform(rng, 1.1, 3.0);
    lp.append_row(row, v, coin(rng, 0.5) ? v : kInf);
  } else {
    // Two rows: sum of two boxed columns >= 3 while both are in [0, 1].
    const int j1 = uniform_int(rng, 0, n - 1);
    int j2 = uniform_int(rng, 0, n - 1);
    if (n > 1 && j2 == j1) j2 = (j1 + 1) % n;
    for (int j : {j1, j2}) lp.col_lower[idx(j)] = 0.0, lp.col_upper[idx(j)] = 1.0;
    std::vector<double> row(idx(n), 0.0);
    row[idx(j1)] += 1.0;
    row[idx(j2)] += 1.0;
    lp.append_row(row, 2.0 + uniform(rng, 0.1, 1.0), kInf);  // the row is at most 2
  }
  return c;
}

// Unbounded by construction: feasible x0 plus a ray d (x0 + t d stays feasible for all t >= 0)
// with c^T d < 0. d_j = +-1 on free / one-sided columns; rows either have no entry on the
// support of d, cancel exactly on it (a pair a, -a*d1*d2), or get the side opened that A d
// moves towards.
inline Case make_unbounded(unsigned seed, int m, int n, double density) {
  Rng rng(seed);
  Case c;
  c.seed = seed;
  c.family = "unbounded";
  c.truth = Truth::kUnbounded;
  DenseLp& lp = c.lp;
  lp = DenseLp(m, n);
  fill_matrix(rng, lp, density, false);
  TypeMix mix;
  std::vector<double> x0(idx(n)), d(idx(n), 0.0);
  std::vector<int> support;
  for (int j = 0; j < n; ++j) {
    x0[idx(j)] = uniform(rng, -2.0, 2.0);
    ColType type = pick_col(rng, mix);
    if (j == n - 1 && support.empty() && (type == ColType::kBoxed || type == ColType::kFixed)) {
      type = ColType::kLowerOnly;
    }
    col_bounds_around(rng, type, x0[idx(j)], lp.col_lower[idx(j)], lp.col_upper[idx(j)]);
    const bool in_ray = coin(rng, 0.3) || (j == n - 1 && support.empty());
    if (in_ray) {
      if (type == ColType::kFree) d[idx(j)] = coin(rng, 0.5) ? 1.0 : -1.0;
      if (type == ColType::kLowerOnly) d[idx(j)] = 1.0;
      if (type == ColType::kUpperOnly) d[idx(j)] = -1.0;
      if (d[idx(j)] != 0.0) support.push_back(j);
    }
    lp.cost[idx(j)] = uniform(rng, -1.0, 1.0);
  }
  for (int i = 0; i < m; ++i) {
    const double u = uniform(rng, 0.0, 1.0);
    if (u < 0.35) {
      for (int j : support) lp.at(i, j) = 0.0;  // orthogonal: no entry on the support
    } else if (u < 0.55 && support.size() >= 2) {
      for (int j : support) lp.at(i, j) = 0.0;
      const int j1 = support[idx(uniform_int(rng, 0, static_cast<int>(support.size()) - 1))];
      int j2 = j1;
      while (j2 == j1) {
        j2 = support[idx(uniform_int(rng, 0, static_cast<int>(support.size()) - 1))];
      }
      const double v = uniform(rng, 0.5, 2.0);
      lp.at(i, j1) = v;
      lp.at(i, j2) = -v * d[idx(j1)] * d[idx(j2)];  // a.d = v d1 - v d1 d2 d2 = 0 exactly
    }
  }
  const std::vector<double> r0 = activity(lp, x0);
  const std::vector<double> rd = activity(lp, d);
  for (int i = 0; i < m; ++i) {
    RowType type = pick_row(rng, mix);
    if (rd[idx(i)] > 0.0 && type != RowType::kFree) type = RowType::kLowerOnly;
    if (rd[idx(i)] < 0.0 && type != RowType::kFree) type = RowType::kUpperOnly;
    row_bounds_around(rng, type, r0[idx(i)], lp.row_lower[idx(i)], lp.row_upper[idx(i)]);
  }
  // Make c^T d clearly negative by adjusting one support column's cost.
  double cd = 0.0;
  for (int j : support) cd += lp.cost[idx(j)] * d[idx(j)];
  const int jf = support.front();
  const double target = -uniform(rng, 0.1, 1.0);
  lp.cost[idx(jf)] += (target - cd) / d[idx(jf)];
  return c;
}

// ---------------------------------------------------------------------------------------------
// Contact-force LPs shaped like the projection method's joint LP.
//   columns: lambda_{a,k,s} >= 0 for each acceleration a, contact k, cone side s, then the
//            CoM (cx, cy, cz) free;
//   rows:    per acceleration 6 equilibrium equalities
//              sum lambda v = m (acc - g),  sum lambda (p x v) + w x c = 0  (w = m (acc - g)),
//            then per acceleration and contact  fmin <= sum_s lambda_{a,k,s} <= fmax
//            (v = n + mu (cos t1 + sin t2), so n . v = 1 and the sum is the normal force),
//            then 3 box rows lo <= c <= hi.
//   objective: minimise -d . c (maximise d . c).
struct ContactSpec {
  double px, py, pz, nx, ny, nz, mu, fmin, fmax;
};

struct ContactLpOptions {
  int contacts = 3;
  int sides = 4;
  int accelerations = 1;
  bool flat_ground_only = false;  // all contacts on z = 0 with normal +z (analytic region)
  bool random_accelerations = false;
  bool finite_fmax = true;
  // false (as balance/src/equilibrium_lp.cpp does): forces in units of the weight m |g|, so
  // lambda = O(1); true: forces in newtons (lambda = O(100), a worse-scaled LP).
  bool newton_units = false;
};

struct ContactLp {
  DenseLp lp;
  std::vector<ContactSpec> contacts;
  double mg = 0.0;
  double box_lo[3] = {0, 0, 0};
  double box_hi[3] = {0, 0, 0};
  int com_col = 0;  // first CoM column
};

inline ContactLp make_contact_lp(unsigned seed, const ContactLpOptions& o) {
  Rng rng(seed);
  ContactLp out;
  const double g = 9.81;
  const double mass_kg = uniform(rng, 20.0, 60.0);
  // Weight-scaled units: mass 1/g so that m g = 1.
  const double mass = o.newton_units ? mass_kg : 1.0 / g;
  out.mg = mass * g;
  std::vector<ContactSpec>& cs = out.contacts;
  for (int k = 0; k < o.contacts; ++k) {
    ContactSpec s{};
    const bool ground = o.flat_ground_only || k < 3 || coin(rng, 0.5);
    if (ground) {
      s.px = uniform(rng, -0.4, 0.4), s.py = uniform(rng, -0.3, 0.3), s.pz = 0.0;
      s.nx = 0.0, s.ny = 0.0, s.nz = 1.0;
      if (!o.flat_ground_only && coin(rng, 0.3)) {  // slightly tilted foot
        s.nx = uniform(rng, -0.2, 0.2), s.ny = uniform(rng, -0.2, 0.2);
        s.pz = uniform(rng, 0.0, 0.1);
      }
    } else {  // hand on a wall or a handle
      const double theta = uniform(rng, 0.0, 2.0 * std::numbers::pi);
      s.px = 0.6 * std::cos(theta), s.py = 0.6 * std::sin(theta), s.pz = uniform(rng, 0.5, 1.4);
      s.nx = -std::cos(theta), s.ny = -std::sin(theta), s.nz = uniform(rng, -0.3, 0.3);
    }
    const double norm = std::sqrt(s.nx * s.nx + s.ny * s.ny + s.nz * s.nz);
    s.nx /= norm, s.ny /= norm, s.nz /= norm;
    s.mu = uniform(rng, 0.3, 1.0);
    s.fmin = ground ? 0.0 : (coin(rng, 0.5) ? 0.0 : out.mg * uniform(rng, 0.0, 0.05));
    s.fmax = o.finite_fmax || coin(rng, 0.5) ? out.mg * uniform(rng, 1.05, 2.0) : kInf;
    if (o.flat_ground_only) s.fmin = 0.0;
    cs.push_back(s);
  }
  const int per_acc = o.contacts * o.sides;
  const int n = o.accelerations * per_acc + 3;
  const int m = o.accelerations * (6 + o.contacts) + 3;
  out.com_col = n - 3;
  DenseLp& lp = out.lp;
  lp = DenseLp(m, n);
  for (int j = 0; j < n - 3; ++j) lp.col_lower[idx(j)] = 0.0, lp.col_upper[idx(j)] = kInf;
  for (int j = n - 3; j < n; ++j) lp.col_lower[idx(j)] = -kInf, lp.col_upper[idx(j)] = kInf;
  for (int a = 0; a < o.accelerations; ++a) {
    double acc[3] = {0.0, 0.0, 0.0};
    if (o.random_accelerations && a > 0) {
      acc[0] = uniform(rng, -1.5, 1.5), acc[1] = uniform(rng, -1.5, 1.5);
      acc[2] = uniform(rng, -1.0, 1.0);
    }
    const double w[3] = {mass * acc[0], mass * acc[1], mass * (acc[2] + g)};
    const int r0 = a * (6 + o.contacts);
    for (int k = 0; k < o.contacts; ++k) {
      const ContactSpec& s = cs[idx(k)];
      // Tangents: t1 = normalize(n x e), e = x unless n is close to x; t2 = n x t1.
      double ex = 1.0, ey = 0.0;
      if (std::abs(s.nx) >= 0.9) ex = 0.0, ey = 1.0;
      double t1[3] = {s.ny * 0.0 - s.nz * ey, s.nz * ex - s.nx * 0.0, s.nx * ey - s.ny * ex};
      const double tn = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
      for (double& v : t1) v /= tn;
      const double t2[3] = {s.ny * t1[2] - s.nz * t1[1], s.nz * t1[0] - s.nx * t1[2],
                            s.nx * t1[1] - s.ny * t1[0]};
      for (int side = 0; side < o.sides; ++side) {
        const double ang =
            2.0 * std::numbers::pi * static_cast<double>(side) / static_cast<double>(o.sides);
        const double v[3] = {s.nx + s.mu * (std::cos(ang) * t1[0] + std::sin(ang) * t2[0]),
                             s.ny + s.mu * (std::cos(ang) * t1[1] + std::sin(ang) * t2[1]),
                             s.nz + s.mu * (std::cos(ang) * t1[2] + std::sin(ang) * t2[2])};
        const double pv[3] = {s.py * v[2] - s.pz * v[1], s.pz * v[0] - s.px * v[2],
                              s.px * v[1] - s.py * v[0]};
        const int col = a * per_acc + k * o.sides + side;
        for (int q = 0; q < 3; ++q) lp.at(r0 + q, col) = v[q];
        for (int q = 0; q < 3; ++q) lp.at(r0 + 3 + q, col) = pv[q];
        lp.at(r0 + 6 + k, col) = 1.0;
      }
      lp.row_lower[idx(r0 + 6 + k)] = s.fmin;
      lp.row_upper[idx(r0 + 6 + k)] = s.fmax;
    }
    for (int q = 0; q < 3; ++q) lp.row_lower[idx(r0 + q)] = lp.row_upper[idx(r0 + q)] = w[q];
    // w x c: rows r0+3.. get [w]_x.
    const int cx = n - 3, cy = n - 2, cz = n - 1;
    lp.at(r0 + 3, cy) = -w[2], lp.at(r0 + 3, cz) = w[1];
    lp.at(r0 + 4, cx) = w[2], lp.at(r0 + 4, cz) = -w[0];
    lp.at(r0 + 5, cx) = -w[1], lp.at(r0 + 5, cy) = w[0];
    for (int q = 3; q < 6; ++q) lp.row_lower[idx(r0 + q)] = lp.row_upper[idx(r0 + q)] = 0.0;
  }
  // CoM box rows.
  const double lo[3] = {uniform(rng, -1.0, -0.5), uniform(rng, -1.0, -0.5), uniform(rng, 0.3, 0.6)};
  const double hi[3] = {uniform(rng, 0.5, 1.0), uniform(rng, 0.5, 1.0), uniform(rng, 0.8, 1.2)};
  for (int q = 0; q < 3; ++q) {
    const int row = m - 3 + q;
    lp.at(row, n - 3 + q) = 1.0;
    lp.row_lower[idx(row)] = lo[q];
    lp.row_upper[idx(row)] = hi[q];
    out.box_lo[q] = lo[q];
    out.box_hi[q] = hi[q];
  }
  return out;
}

// Sets the objective to maximise d . c (minimise -d . c).
inline void set_direction(ContactLp& c, const double d[3]) {
  for (double& v : c.lp.cost) v = 0.0;
  for (int q = 0; q < 3; ++q) c.lp.cost[idx(c.com_col + q)] = -d[q];
}

inline void random_direction(Rng& rng, double d[3]) {
  double norm = 0.0;
  while (norm < 1e-3) {
    for (int q = 0; q < 3; ++q) d[q] = uniform(rng, -1.0, 1.0);
    norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  for (int q = 0; q < 3; ++q) d[q] /= norm;
}

// Sizes used by the random families: 1x1 up to 60 x 120.
inline void random_size(Rng& rng, int& m, int& n) {
  const int scale = uniform_int(rng, 0, 3);
  const int max_m = scale == 0 ? 3 : scale == 1 ? 10 : scale == 2 ? 30 : 60;
  m = uniform_int(rng, 1, max_m);
  n = uniform_int(rng, 1, 2 * max_m);
}

}  // namespace balance::lptest
