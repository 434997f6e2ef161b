// The projection method's support LP decomposed by acceleration (projection_support_lp.hpp).
#include "projection_support_lp.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace balance::detail {
namespace {

// Multiplier floors as in the joint LP (equilibrium_lp.cpp): distinct, 3e-10..6e-10 of the
// weight, against the LP's degeneracy; every solution stays a valid equilibrium.
double ray_floor(int column) {
  const unsigned h = static_cast<unsigned>(column) * 2654435761u;  // Knuth's multiplicative hash
  return 3e-10 * (1.0 + static_cast<double>(h >> 22) / 1024.0);
}

constexpr int kMomentRow0 = 3;
// c* counts as inside P_j when s* <= 1 + this (the support point is then scaled back inside).
constexpr double kInsideSlack = 1e-7;
constexpr int kMaxRounds = 64;

LpStatus build_ray_lp(const ScaledProblem& sp, int j, const Eigen::Vector3d& x_in, bool keep,
                      LpWorkspace& ws) {
  int normal_rows = 0;
  for (int i = 0; i < sp.contacts; ++i)
    normal_rows += (sp.fmin[i] > 0.0 ? 1 : 0) + (sp.fmax[i] < kInfinity ? 1 : 0);
  const int rows = 6 + normal_rows;
  const int cols = sp.contacts * sp.sides + 1;
  if (LpStatus st = lp_begin(ws, rows, cols, keep); st != LpStatus::kOk) return st;
  int rows_of[8];
  double vals[8];
  int row = 6;
  for (int i = 0; i < sp.contacts; ++i) {
    const int lo_row = sp.fmin[i] > 0.0 ? row++ : -1;
    const int hi_row = sp.fmax[i] < kInfinity ? row++ : -1;
    for (int k = 0; k < sp.sides; ++k) {
      const int g = i * sp.sides + k;
      int c = 0;
      for (int a = 0; a < 3; ++a) {
        rows_of[c] = a;
        vals[c++] = sp.generator[g][a];
      }
      for (int a = 0; a < 3; ++a) {
        if (sp.moment[g][a] == 0.0) continue;
        rows_of[c] = kMomentRow0 + a;
        vals[c++] = sp.moment[g][a];
      }
      for (const int r : {lo_row, hi_row}) {
        if (r < 0) continue;
        rows_of[c] = r;
        vals[c++] = 1.0;
      }
      if (LpStatus st = lp_add_column(ws, ray_floor(g), kLpInfinity, 0.0, c, rows_of, vals);
          st != LpStatus::kOk)
        return st;
    }
  }
  // The s column: -w_j in the force rows, w_j x x_in in the moment rows, -fmin / -fmax in the
  // normal-force rows.
  static constexpr int kSColumnCapacity = 6 + 2 * kMaxContactPoints;
  int s_rows[kSColumnCapacity];
  double s_vals[kSColumnCapacity];
  int c = 0;
  const Eigen::Vector3d& w = sp.w[j];
  const Eigen::Vector3d wx = w.cross(x_in);
  for (int a = 0; a < 3; ++a) {
    s_rows[c] = a;
    s_vals[c++] = -w[a];
  }
  for (int a = 0; a < 3; ++a) {
    s_rows[c] = kMomentRow0 + a;
    s_vals[c++] = wx[a];
  }
  row = 6;
  for (int i = 0; i < sp.contacts; ++i) {
    if (sp.fmin[i] > 0.0) {
      s_rows[c] = row++;
      s_vals[c++] = -sp.fmin[i];
    }
    if (sp.fmax[i] < kInfinity) {
      s_rows[c] = row++;
      s_vals[c++] = -sp.fmax[i];
    }
  }
  if (LpStatus st = lp_add_column(ws, 1.0, kLpInfinity, 1.0, c, s_rows, s_vals);
      st != LpStatus::kOk)
    return st;
  for (int a = 0; a < 6; ++a)
    if (LpStatus st = lp_set_row_bounds(ws, a, 0.0, 0.0); st != LpStatus::kOk) return st;
  row = 6;
  for (int i = 0; i < sp.contacts; ++i) {
    if (sp.fmin[i] > 0.0)
      if (LpStatus st = lp_set_row_bounds(ws, row++, 0.0, kLpInfinity); st != LpStatus::kOk)
        return st;
    if (sp.fmax[i] < kInfinity)
      if (LpStatus st = lp_set_row_bounds(ws, row++, -kLpInfinity, 0.0); st != LpStatus::kOk)
        return st;
  }
  return lp_end(ws);
}

// max d . c over the master planes, by its 3-row dual min h . y s.t. sum y_k n_k = d, y >= 0
// (the row duals are c). False unless optimal.
bool solve_master(BalanceData& data, const Eigen::Vector3d& d, RegionStats& stats,
                  Eigen::Vector3d* c, double* h) {
  LpWorkspace& ws = data.small_lp;
  const int n = data.master_count;
  if (lp_begin(ws, 3, n) != LpStatus::kOk) return false;
  const int rows[3] = {0, 1, 2};
  for (int k = 0; k < n; ++k) {
    const Halfspace3& p = data.master_planes[k];
    const double vals[3] = {p.normal.x(), p.normal.y(), p.normal.z()};
    if (lp_add_column(ws, 0.0, kLpInfinity, p.offset, 3, rows, vals) != LpStatus::kOk) return false;
  }
  for (int a = 0; a < 3; ++a)
    if (lp_set_row_bounds(ws, a, d[a], d[a]) != LpStatus::kOk) return false;
  if (lp_end(ws) != LpStatus::kOk) return false;
  const LpInfo info = lp_solve(ws);
  stats.lp_solves++;
  stats.pivots += info.iterations;
  if (info.status != LpStatus::kOptimal) return false;
  *c = Eigen::Vector3d(lp_row_dual(ws, 0), lp_row_dual(ws, 1), lp_row_dual(ws, 2));
  *h = info.objective;
  return true;
}

bool push_plane(BalanceData& data, const Eigen::Vector3d& n, double h) {
  if (data.master_count >= kMaxRegionHalfspaces) return false;
  Halfspace3& p = data.master_planes[data.master_count++];
  p.normal = n;
  p.offset = h;
  return true;
}

}  // namespace

LpStatus begin_decomposed_support(const ScaledProblem& sp, const Eigen::Vector3d& x_in,
                                  bool keep_basis, BalanceData& data) {
  data.ray_origin = x_in;
  data.master_count = 0;
  for (const Halfspace3& b : sp.bounds) (void)push_plane(data, b.normal, b.offset);
  for (int j = 0; j < sp.accelerations; ++j) {
    if (LpStatus st = build_ray_lp(sp, j, x_in, keep_basis, data.ray_lp[j]); st != LpStatus::kOk)
      return st;
  }
  return LpStatus::kOk;
}

void add_support_plane(BalanceData& data, const Eigen::Vector3d& n, double h) {
  (void)push_plane(data, n, h);  // a full list only weakens the master (more rounds)
}

RegionStatus decomposed_support(BalanceData& data, const Eigen::Vector3d& d,
                                const LpSettings& settings, RegionStats& stats, Eigen::Vector3d* c,
                                double* h) {
  const ScaledProblem& sp = data.scaled;
  const Eigen::Vector3d& x_in = data.ray_origin;
  for (int round = 0; round < kMaxRounds; ++round) {
    Eigen::Vector3d top;
    double top_h = 0.0;
    if (!solve_master(data, d, stats, &top, &top_h)) return RegionStatus::kSolverFailure;
    const Eigen::Vector3d v = top - x_in;
    double s_max = 1.0;
    int cuts = 0;
    for (int j = 0; j < sp.accelerations; ++j) {
      LpWorkspace& ws = data.ray_lp[j];
      const Eigen::Vector3d rhs = -sp.w[j].cross(v);
      for (int a = 0; a < 3; ++a) (void)lp_set_row_bounds(ws, kMomentRow0 + a, rhs[a], rhs[a]);
      const LpInfo info = lp_solve(ws, settings);
      stats.lp_solves++;
      stats.pivots += info.iterations;
      if (info.status != LpStatus::kOptimal) return RegionStatus::kSolverFailure;
      const double s = lp_column_value(ws, ws.cols - 1);
      s_max = std::fmax(s_max, s);
      if (!(s > 1.0 + kInsideSlack)) continue;
      const Eigen::Vector3d y(lp_row_dual(ws, kMomentRow0), lp_row_dual(ws, kMomentRow0 + 1),
                              lp_row_dual(ws, kMomentRow0 + 2));
      const Eigen::Vector3d g = sp.w[j].cross(y);
      // S is homogeneous of degree 1 up to the floors: g . v = s* checks the duals.
      const double norm = g.norm();
      if (!(norm > 0.0) || !(std::fabs(g.dot(v) - s) <= 1e-6 * s))
        return RegionStatus::kSolverFailure;
      if (!push_plane(data, g / norm, (g.dot(top) + 1.0 - s) / norm))
        return RegionStatus::kSolverFailure;
      ++cuts;
    }
    if (cuts == 0) {
      *c = x_in + v / s_max;
      *h = top_h;
      return RegionStatus::kOk;
    }
  }
  return RegionStatus::kSolverFailure;
}

}  // namespace balance::detail
