#pragma once
// The GLPK oracle of the balance region (test-only dependency), shared by test_region_oracle.cpp
// and test_region_families.cpp.
//
// It is built here directly from the definition of the (linearised) region Y, with its own LP
// code (it shares nothing with balance's LP builder or solver): c is in Y iff c is in the CoM
// bounds and, for EVERY acceleration a_j, there are cone multipliers lambda_ijk >= 0 with
//   sum_ik lambda_ijk g_ik = m (a_j - g),   sum_ik lambda_ijk r_i x g_ik = c x m (a_j - g),
//   fmin_i <= sum_k lambda_ijk <= fmax_i,
// g_ik = u_i + mu_i (cos th_k t1_i + sin th_k t2_i), th_k = 2 pi k / S, t2 = u x t1. All
// accelerations share the same c (one joint LP). Multipliers are in units of the weight m|g|.
//   * support(d)  = max d . c over Y,
//   * distance(v) = min ||c - v||_inf over Y (0 inside; how far a vertex is outside Y, in m).
// GLPK: floating-point simplex without glp_scale_prob (its automatic scaling made it stop up to
// 4e-4 m short of the optimum), results that would fail a check confirmed by glp_exact.
#include <glpk.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "balance/problem.hpp"

namespace balance::test {

// ---- The oracle --------------------------------------------------------------------------------

class Oracle {
  using Vector3d = Eigen::Vector3d;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

 public:
  // zero_acceleration: the region of the static polygon (a single zero acceleration instead of
  // the problem's set).
  Oracle(const BalanceProblem& p, bool zero_acceleration) {
    glp_term_out(GLP_OFF);
    std::vector<Vector3d> acc;
    if (zero_acceleration)
      acc.push_back(Vector3d::Zero());
    else
      for (const Vector3d& a : p.com_accelerations_mps2) acc.push_back(a);
    support_lp_ = build(p, acc, false);
    distance_lp_ = build(p, acc, true);
  }
  ~Oracle() {
    glp_delete_prob(support_lp_);
    glp_delete_prob(distance_lp_);
  }
  Oracle(const Oracle&) = delete;
  Oracle& operator=(const Oracle&) = delete;

  // h_Y(d); -inf if Y is empty, NaN if GLPK failed. exact: confirmed by the rational simplex.
  double support(const Vector3d& d, bool exact = false) {
    for (int a = 0; a < 3; ++a) glp_set_obj_coef(support_lp_, com_col_ + a, d[a]);
    const int status = solve(support_lp_, GLP_PRIMAL, exact);
    ++solves_;
    if (status == GLP_NOFEAS) return -kInfinity;
    if (status != GLP_OPT) return kNaN;
    return glp_get_obj_val(support_lp_);
  }

  // Y empty (confirmed by the rational simplex when the floating-point one says so).
  [[nodiscard]] bool empty() {
    if (support(Vector3d::UnitZ()) != -kInfinity) return false;
    return support(Vector3d::UnitZ(), true) == -kInfinity;
  }

  // min ||c - v||_inf over Y (over x, y only if free_z); +inf if Y is empty, NaN on failure.
  double distance(const Vector3d& v, bool free_z = false, bool exact = false) {
    for (int a = 0; a < 3; ++a) {
      if (a == 2 && free_z) {
        glp_set_row_bnds(distance_lp_, distance_row_ + 2 * a, GLP_FR, 0.0, 0.0);
        glp_set_row_bnds(distance_lp_, distance_row_ + 2 * a + 1, GLP_FR, 0.0, 0.0);
      } else {
        glp_set_row_bnds(distance_lp_, distance_row_ + 2 * a, GLP_UP, 0.0, v[a]);
        glp_set_row_bnds(distance_lp_, distance_row_ + 2 * a + 1, GLP_LO, v[a], 0.0);
      }
    }
    const int status = solve(distance_lp_, GLP_DUALP, exact);
    ++solves_;
    if (status == GLP_NOFEAS) return kInfinity;
    if (status != GLP_OPT) return kNaN;
    return glp_get_obj_val(distance_lp_);
  }

  [[nodiscard]] long solves() const { return solves_; }

 private:
  glp_prob* build(const BalanceProblem& p, const std::vector<Vector3d>& acc, bool with_distance) {
    glp_prob* lp = glp_create_prob();
    const int n = p.contacts.size(), S = p.friction_sides, K = static_cast<int>(acc.size());
    const double weight = p.mass_kg * p.gravity_mps2.norm();
    const double gnorm = p.gravity_mps2.norm();
    // Generators and their moments about the world origin.
    std::vector<Vector3d> gen(static_cast<std::size_t>(n * S)),
        mom(static_cast<std::size_t>(n * S));
    for (int i = 0; i < n; ++i) {
      const ContactPoint& c = p.contacts[i];
      const Vector3d t2 = c.normal.cross(c.tangent1);
      for (int k = 0; k < S; ++k) {
        const double th = 2.0 * std::numbers::pi * k / S;
        const Vector3d g = c.normal + c.friction * (std::cos(th) * c.tangent1 + std::sin(th) * t2);
        gen[static_cast<std::size_t>(i * S + k)] = g;
        mom[static_cast<std::size_t>(i * S + k)] = c.position_m.cross(g);
      }
    }
    const int lambda_cols = K * n * S;
    com_col_ = lambda_cols + 1;
    const int cols = lambda_cols + 3 + (with_distance ? 1 : 0);
    glp_add_cols(lp, cols);
    for (int col = 1; col <= lambda_cols; ++col) glp_set_col_bnds(lp, col, GLP_LO, 0.0, 0.0);
    for (int a = 0; a < 3; ++a) glp_set_col_bnds(lp, com_col_ + a, GLP_FR, 0.0, 0.0);
    std::vector<int> ia{0}, ja{0};
    std::vector<double> ar{0.0};
    auto add = [&](int row, int col, double value) {
      if (value == 0.0) return;
      ia.push_back(row);
      ja.push_back(col);
      ar.push_back(value);
    };
    auto new_row = [&](int type, double lo, double hi) {
      const int row = glp_add_rows(lp, 1);
      glp_set_row_bnds(lp, row, type, lo, hi);
      return row;
    };
    for (int j = 0; j < K; ++j) {
      const Vector3d w = (acc[static_cast<std::size_t>(j)] - p.gravity_mps2) / gnorm;  // m(a-g)/W
      const int base = j * n * S;
      // Forces.
      for (int a = 0; a < 3; ++a) {
        const int row = new_row(GLP_FX, w[a], w[a]);
        for (int q = 0; q < n * S; ++q) add(row, base + q + 1, gen[static_cast<std::size_t>(q)][a]);
      }
      // Moments: sum lambda (r x g) + w x c = 0, (w x c) = [w]_x c.
      Eigen::Matrix3d wx;
      wx << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
      for (int a = 0; a < 3; ++a) {
        const int row = new_row(GLP_FX, 0.0, 0.0);
        for (int q = 0; q < n * S; ++q) add(row, base + q + 1, mom[static_cast<std::size_t>(q)][a]);
        for (int b = 0; b < 3; ++b) add(row, com_col_ + b, wx(a, b));
      }
      // Normal forces.
      for (int i = 0; i < n; ++i) {
        const ContactPoint& c = p.contacts[i];
        const double lo = c.fmin_N / weight, hi = c.fmax_N / weight;
        if (lo <= 0.0 && !std::isfinite(hi)) continue;
        int row;
        if (!std::isfinite(hi))
          row = new_row(GLP_LO, lo, 0.0);
        else if (lo == hi)
          row = new_row(GLP_FX, lo, hi);
        else
          row = new_row(GLP_DB, lo, hi);
        for (int k = 0; k < S; ++k) add(row, base + i * S + k + 1, 1.0);
      }
    }
    for (const Halfspace3& h : p.com_bounds) {
      const int row = new_row(GLP_UP, 0.0, h.offset);
      for (int a = 0; a < 3; ++a) add(row, com_col_ + a, h.normal[a]);
    }
    if (with_distance) {
      const int t_col = cols;
      glp_set_col_bnds(lp, t_col, GLP_LO, 0.0, 0.0);
      glp_set_obj_coef(lp, t_col, 1.0);
      glp_set_obj_dir(lp, GLP_MIN);
      for (int a = 0; a < 3; ++a) {
        const int r0 = new_row(GLP_UP, 0.0, 0.0);  // c_a - t <= v_a
        const int r1 = new_row(GLP_LO, 0.0, 0.0);  // c_a + t >= v_a
        if (a == 0) distance_row_ = r0;
        add(r0, com_col_ + a, 1.0);
        add(r0, t_col, -1.0);
        add(r1, com_col_ + a, 1.0);
        add(r1, t_col, 1.0);
      }
    } else {
      glp_set_obj_dir(lp, GLP_MAX);
    }
    glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
    // No glp_scale_prob: every coefficient is already of order one, and GLPK's automatic
    // scaling made its floating-point simplex stop up to 4e-4 m short of the optimum here.
    glp_adv_basis(lp, 0);
    return lp;
  }

  // GLPK's floating-point simplex, warm-started from the last basis (primal feasibility and
  // dual tolerances 1e-9; measured against the exact simplex in OracleSelfCheck). exact: then
  // GLPK's rational simplex from that basis, so the status and the value are exact for the LP as
  // stored (slow: used to confirm a result that would fail a check). Returns the GLPK status, or
  // -1 if GLPK failed.
  int solve(glp_prob* lp, int method, bool exact) {
    const auto t0 = std::chrono::steady_clock::now();
    // A warm-started solve takes milliseconds; GLPK occasionally stalls on these degenerate LPs
    // (robot_8.xml), so an iteration limit and restarts with other settings, then the exact
    // solver.
    bool solved = false;
    for (int attempt = 0; attempt < 3 && !solved; ++attempt) {
      glp_smcp parm;
      glp_init_smcp(&parm);
      parm.msg_lev = GLP_MSG_OFF;
      parm.meth = method;
      parm.tol_bnd = 1e-9;
      parm.tol_dj = 1e-9;
      parm.it_lim = 5000;  // deterministic, unlike a time limit; a stall cycles much longer
      parm.tm_lim = 30000;
      if (attempt == 1) {
        glp_adv_basis(lp, 0);
        parm.meth = GLP_PRIMAL;
        parm.pricing = GLP_PT_STD;
      } else if (attempt == 2) {
        glp_std_basis(lp);
        parm.meth = GLP_DUALP;
        parm.it_lim = 100000;
      }
      if (attempt > 0) ++restarts_;
      const int ret = glp_simplex(lp, &parm);
      solved = ret == 0 && (glp_get_status(lp) == GLP_OPT || glp_get_status(lp) == GLP_NOFEAS);
    }
    if (!solved) exact = true;
    const auto t1 = std::chrono::steady_clock::now();
    float_ms_ += std::chrono::duration<double, std::milli>(t1 - t0).count();
    if (!exact) return glp_get_status(lp);
    glp_smcp e;
    glp_init_smcp(&e);
    e.msg_lev = GLP_MSG_OFF;
    e.tm_lim = 60000;
    const int ret_exact = glp_exact(lp, &e);
    exact_ms_ +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    ++exact_solves_;
    if (ret_exact != 0) return -1;
    return glp_get_status(lp);
  }

 public:
  [[nodiscard]] double float_ms() const { return float_ms_; }
  [[nodiscard]] double exact_ms() const { return exact_ms_; }
  [[nodiscard]] long exact_solves() const { return exact_solves_; }
  [[nodiscard]] long restarts() const { return restarts_; }

 private:
  double float_ms_ = 0.0, exact_ms_ = 0.0;
  long exact_solves_ = 0;
  long restarts_ = 0;
  glp_prob* support_lp_ = nullptr;
  glp_prob* distance_lp_ = nullptr;
  int com_col_ = 0;
  int distance_row_ = 0;
  long solves_ = 0;
};

}  // namespace balance::test
