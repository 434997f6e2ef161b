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

// ---- Inner approximations of the prisms P_j ---------------------------------------------
// P_j is a prism along w_j, so a point whose projection on the plane orthogonal to w_j lies
// in the 2D convex hull of projected points of P_j is in P_j: its ray LP can be skipped. The
// points are those the LPs certified: support points (in Y) and each ray LP's boundary point.

// Distance margin of the inside test (relative coordinates, m): well above the LPs' 1e-10.
constexpr double kInsideMargin = 1e-9;

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
  return (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
}

Eigen::Vector2d project(const BalanceData& data, int j, const Eigen::Vector3d& c) {
  return {data.block_e1[j].dot(c), data.block_e2[j].dot(c)};
}

bool block_contains(const BalanceData& data, int j, const Eigen::Vector2d& q) {
  const int n = data.block_hull_count[j];
  if (n < 3) return false;
  const Eigen::Vector2d* v = data.block_hull + j * kMaxBlockHullVertices;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = v[k];
    const Eigen::Vector2d& b = v[k + 1 < n ? k + 1 : 0];
    if (!(cross2(a, b, q) >= kInsideMargin * (b - a).norm())) return false;
  }
  return true;
}

// Incremental insertion into the counter-clockwise hull (up to 2 points: a segment).
void block_insert(BalanceData& data, int j, const Eigen::Vector2d& q) {
  Eigen::Vector2d* v = data.block_hull + j * kMaxBlockHullVertices;
  int& n = data.block_hull_count[j];
  if (n < 2) {
    if (n == 0 || (q - v[0]).norm() > kInsideMargin) v[n++] = q;
    return;
  }
  if (n == 2) {
    const double area = cross2(v[0], v[1], q);
    const double len = (v[1] - v[0]).norm();
    if (std::fabs(area) > kInsideMargin * len) {
      v[2] = q;
      n = 3;
      if (area < 0.0) std::swap(v[1], v[2]);
      return;
    }
    // Collinear: keep the two extreme points.
    const Eigen::Vector2d d = v[1] - v[0];
    const double t = d.dot(q - v[0]) / d.squaredNorm();
    if (t < 0.0) v[0] = q;
    if (t > 1.0) v[1] = q;
    return;
  }
  // Edges k -> k + 1 that see q (q strictly outside) form one chain [first, last].
  auto sees = [&](int k) { return cross2(v[k], v[(k + 1) % n], q) < 0.0; };
  int first = -1;
  for (int k = 0; k < n; ++k) {
    if (sees(k) && !sees((k + n - 1) % n)) {
      first = k;
      break;
    }
  }
  if (first < 0) return;  // inside (or every edge sees it: impossible for a convex polygon)
  int last = first;
  while (sees((last + 1) % n) && (last + 1) % n != first) last = (last + 1) % n;
  // Keep vertices last + 1 .. first (around), then q.
  const int end = (last + 1) % n;
  int kept = 0;
  Eigen::Vector2d* tmp = data.polygon_tmp;
  for (int k = end;; k = (k + 1) % n) {
    tmp[kept++] = v[k];
    if (k == first) break;
  }
  if (kept + 1 > kMaxBlockHullVertices) return;  // full: the smaller hull stays valid
  for (int k = 0; k < kept; ++k) v[k] = tmp[k];
  v[kept] = q;
  n = kept + 1;
}

void insert_everywhere(BalanceData& data, const Eigen::Vector3d& c) {
  for (int j = 0; j < data.scaled.accelerations; ++j) block_insert(data, j, project(data, j, c));
}

}  // namespace

void add_known_point(BalanceData& data, const Eigen::Vector3d& c) { insert_everywhere(data, c); }

LpStatus begin_decomposed_support(const ScaledProblem& sp, const Eigen::Vector3d& x_in,
                                  bool keep_basis, BalanceData& data) {
  data.ray_origin = x_in;
  data.master_count = 0;
  for (const Halfspace3& b : sp.bounds) (void)push_plane(data, b.normal, b.offset);
  for (int j = 0; j < sp.accelerations; ++j) {
    if (LpStatus st = build_ray_lp(sp, j, x_in, keep_basis, data.ray_lp[j]); st != LpStatus::kOk)
      return st;
    const Eigen::Vector3d u = sp.w[j].normalized();
    const Eigen::Vector3d e1 = u.unitOrthogonal();
    data.block_e1[j] = e1;
    data.block_e2[j] = u.cross(e1);
    data.block_hull_count[j] = 0;
  }
  insert_everywhere(data, x_in);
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
      if (block_contains(data, j, project(data, j, top))) continue;  // s_j = 1
      LpWorkspace& ws = data.ray_lp[j];
      const Eigen::Vector3d rhs = -sp.w[j].cross(v);
      for (int a = 0; a < 3; ++a) (void)lp_set_row_bounds(ws, kMomentRow0 + a, rhs[a], rhs[a]);
      const LpInfo info = lp_solve(ws, settings);
      stats.lp_solves++;
      stats.pivots += info.iterations;
      if (info.status != LpStatus::kOptimal) return RegionStatus::kSolverFailure;
      const double s = lp_column_value(ws, ws.cols - 1);
      s_max = std::fmax(s_max, s);
      block_insert(data, j, project(data, j, x_in + v / std::fmax(s, 1.0)));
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
      insert_everywhere(data, *c);
      *h = top_h;
      return RegionStatus::kOk;
    }
  }
  return RegionStatus::kSolverFailure;
}

}  // namespace balance::detail
