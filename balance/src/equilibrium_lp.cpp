#include "equilibrium_lp.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace balance::detail {

void scale_problem(const BalanceProblem& problem, bool static_only, ScaledProblem* sp) {
  const int n = problem.contacts.size();
  const int s = problem.friction_sides;
  sp->contacts = n;
  sp->sides = s;
  const double g_norm = problem.gravity_mps2.norm();
  sp->weight_N = problem.mass_kg * g_norm;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const ContactPoint& c : problem.contacts) centroid += c.position_m;
  centroid /= static_cast<double>(n);
  sp->origin_m = centroid;
  sp->generator.clear();
  sp->moment.clear();
  sp->fmin.clear();
  sp->fmax.clear();
  for (const ContactPoint& c : problem.contacts) {
    const Eigen::Vector3d t2 = c.normal.cross(c.tangent1);
    const Eigen::Vector3d r = c.position_m - centroid;
    for (int k = 0; k < s; ++k) {
      const double th = 2.0 * std::numbers::pi * k / s;
      const Eigen::Vector3d g =
          c.normal + c.friction * (std::cos(th) * c.tangent1 + std::sin(th) * t2);
      (void)sp->generator.push_back(g);
      (void)sp->moment.push_back(r.cross(g));
    }
    (void)sp->fmin.push_back(c.fmin_N / sp->weight_N);
    (void)sp->fmax.push_back(c.fmax_N == kInfinity ? kInfinity : c.fmax_N / sp->weight_N);
  }
  sp->w.clear();
  sp->use_static = static_only;
  if (static_only) {
    (void)sp->w.push_back(-problem.gravity_mps2 / g_norm);
  } else {
    for (const Eigen::Vector3d& a : problem.com_accelerations_mps2)
      (void)sp->w.push_back((a - problem.gravity_mps2) / g_norm);
  }
  sp->accelerations = sp->w.size();
  sp->bounds.clear();
  sp->general_bounds.clear();
  sp->box_lo = Eigen::Vector3d::Constant(-kInfinity);
  sp->box_hi = Eigen::Vector3d::Constant(kInfinity);
  for (const Halfspace3& h : problem.com_bounds) {
    const double len = h.normal.norm();
    Halfspace3 b;
    b.normal = h.normal / len;
    b.offset = h.offset / len - b.normal.dot(centroid);
    const int index = sp->bounds.size();
    (void)sp->bounds.push_back(b);
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (std::fabs(std::fabs(b.normal[a]) - 1.0) < 1e-15 &&
          b.normal.squaredNorm() - b.normal[a] * b.normal[a] == 0.0)
        axis = a;
    }
    if (axis < 0) {
      (void)sp->general_bounds.push_back(index);
    } else if (b.normal[axis] > 0.0) {
      sp->box_hi[axis] = std::fmin(sp->box_hi[axis], b.offset);
    } else {
      sp->box_lo[axis] = std::fmax(sp->box_lo[axis], -b.offset);
    }
  }
}

namespace {

// Lower bound of multiplier `column`: 0, or with perturbation a tiny distinct positive floor
// (3e-10..6e-10 of the weight). The joint LP is massively degenerate (many multipliers basic at
// zero); distinct floors break the ties and halve the pivots of warm re-solves. Any solution
// is still a valid equilibrium (forces slightly inside their cones), so the region found is
// conservative by about 1e-8 m.
double multiplier_floor(bool perturb, int column) {
  if (!perturb) return 0.0;
  const unsigned h = static_cast<unsigned>(column) * 2654435761u;  // Knuth's multiplicative hash
  return 3e-10 * (1.0 + static_cast<double>(h >> 22) / 1024.0);
}

// Adds the multiplier columns of acceleration j: eq rows at row0, the normal-force rows
// numbered from *normal_row (advanced).
LpStatus add_multipliers(const ScaledProblem& sp, LpWorkspace& ws, int row0, int* normal_row,
                         bool perturb) {
  int rows[7];
  double vals[7];
  for (int i = 0; i < sp.contacts; ++i) {
    const bool ranged = needs_normal_row(sp, i);
    for (int k = 0; k < sp.sides; ++k) {
      const int g = i * sp.sides + k;
      int c = 0;
      for (int a = 0; a < 3; ++a) {
        rows[c] = row0 + a;
        vals[c++] = sp.generator[g][a];
      }
      for (int a = 0; a < 3; ++a) {
        if (sp.moment[g][a] == 0.0) continue;
        rows[c] = row0 + 3 + a;
        vals[c++] = sp.moment[g][a];
      }
      if (ranged) {
        rows[c] = *normal_row;
        vals[c++] = 1.0;
      }
      const LpStatus st = lp_add_column(ws, multiplier_floor(perturb, ws.cols_added), kLpInfinity,
                                        0.0, c, rows, vals);
      if (st != LpStatus::kOk) return st;
    }
    if (ranged) ++*normal_row;
  }
  return LpStatus::kOk;
}

LpStatus set_equilibrium_rows(const ScaledProblem& sp, LpWorkspace& ws, int j, int row0,
                              int* normal_row) {
  for (int a = 0; a < 3; ++a) {
    if (LpStatus st = lp_set_row_bounds(ws, row0 + a, sp.w[j][a], sp.w[j][a]); st != LpStatus::kOk)
      return st;
    if (LpStatus st = lp_set_row_bounds(ws, row0 + 3 + a, 0.0, 0.0); st != LpStatus::kOk) return st;
  }
  for (int i = 0; i < sp.contacts; ++i) {
    if (!needs_normal_row(sp, i)) continue;
    if (LpStatus st = lp_set_row_bounds(ws, (*normal_row)++, sp.fmin[i], sp.fmax[i]);
        st != LpStatus::kOk)
      return st;
  }
  return LpStatus::kOk;
}

int normal_rows(const ScaledProblem& sp) {
  int r = 0;
  for (int i = 0; i < sp.contacts; ++i) r += needs_normal_row(sp, i) ? 1 : 0;
  return r;
}

// [w]x column a: the coefficient of c_a in the moment rows.
Eigen::Vector3d cross_column(const Eigen::Vector3d& w, int a) {
  return w.cross(Eigen::Vector3d::Unit(a));
}

}  // namespace

LpStatus build_joint_lp(const ScaledProblem& sp, LpWorkspace& ws, int* com_col, bool keep_basis) {
  const int k = sp.accelerations;
  const int per_acc_normal = normal_rows(sp);
  const int eq_rows = 6 * k;
  const int normal_row0 = eq_rows;
  const int bound_row0 = eq_rows + k * per_acc_normal;
  const int rows = bound_row0 + sp.general_bounds.size();
  const int cols = k * sp.contacts * sp.sides + 3;
  if (LpStatus st = lp_begin(ws, rows, cols, keep_basis); st != LpStatus::kOk) return st;
  int normal_row = normal_row0;
  for (int j = 0; j < k; ++j) {
    if (LpStatus st = add_multipliers(sp, ws, 6 * j, &normal_row, true); st != LpStatus::kOk)
      return st;
  }
  *com_col = cols - 3;
  int r[2 * kMaxAccelerations + kMaxComBoundRows];
  double v[2 * kMaxAccelerations + kMaxComBoundRows];
  for (int a = 0; a < 3; ++a) {
    int c = 0;
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector3d col = cross_column(sp.w[j], a);
      for (int b = 0; b < 3; ++b) {
        if (col[b] == 0.0) continue;
        r[c] = 6 * j + 3 + b;
        v[c++] = col[b];
      }
    }
    for (int g = 0; g < sp.general_bounds.size(); ++g) {
      const double coef = sp.bounds[sp.general_bounds[g]].normal[a];
      if (coef == 0.0) continue;
      r[c] = bound_row0 + g;
      v[c++] = coef;
    }
    if (LpStatus st = lp_add_column(ws, sp.box_lo[a], sp.box_hi[a], 0.0, c, r, v);
        st != LpStatus::kOk)
      return st;
  }
  normal_row = normal_row0;
  for (int j = 0; j < k; ++j) {
    if (LpStatus st = set_equilibrium_rows(sp, ws, j, 6 * j, &normal_row); st != LpStatus::kOk)
      return st;
  }
  for (int g = 0; g < sp.general_bounds.size(); ++g) {
    if (LpStatus st = lp_set_row_bounds(ws, bound_row0 + g, -kLpInfinity,
                                        sp.bounds[sp.general_bounds[g]].offset);
        st != LpStatus::kOk)
      return st;
  }
  return lp_end(ws);
}

LpStatus build_section_lp(const ScaledProblem& sp, int j, const Eigen::Vector3d& e1,
                          const Eigen::Vector3d& e2, const HalfPlane* clip, int clip_count,
                          LpWorkspace& ws, int* p_col) {
  const int per_acc_normal = normal_rows(sp);
  const int clip_row0 = 6 + per_acc_normal;
  const int rows = clip_row0 + clip_count;
  const int cols = sp.contacts * sp.sides + 2;
  if (LpStatus st = lp_begin(ws, rows, cols); st != LpStatus::kOk) return st;
  int normal_row = 6;
  if (LpStatus st = add_multipliers(sp, ws, 0, &normal_row, false); st != LpStatus::kOk) return st;
  *p_col = cols - 2;
  const Eigen::Vector3d* axes[2] = {&e1, &e2};
  int r[3 + 64];
  double v[3 + 64];
  for (int a = 0; a < 2; ++a) {
    const Eigen::Vector3d col = sp.w[j].cross(*axes[a]);
    int c = 0;
    for (int b = 0; b < 3; ++b) {
      if (col[b] == 0.0) continue;
      r[c] = 3 + b;
      v[c++] = col[b];
    }
    for (int h = 0; h < clip_count && c < 3 + 64; ++h) {
      if (clip[h].normal[a] == 0.0) continue;
      r[c] = clip_row0 + h;
      v[c++] = clip[h].normal[a];
    }
    if (LpStatus st = lp_add_column(ws, -kLpInfinity, kLpInfinity, 0.0, c, r, v);
        st != LpStatus::kOk)
      return st;
  }
  normal_row = 6;
  if (LpStatus st = set_equilibrium_rows(sp, ws, j, 0, &normal_row); st != LpStatus::kOk) return st;
  for (int h = 0; h < clip_count; ++h) {
    if (LpStatus st = lp_set_row_bounds(ws, clip_row0 + h, -kLpInfinity, clip[h].offset);
        st != LpStatus::kOk)
      return st;
  }
  return lp_end(ws);
}

LpCapacity joint_lp_capacity() {
  LpCapacity c;
  c.max_rows = kMaxJointLpRows;
  c.max_cols = kMaxJointLpCols;
  c.max_nonzeros = (kMaxJointLpCols - 3) * 7 + 3 * (3 * kMaxAccelerations + kMaxComBoundRows);
  // With one acceleration its force and moment rows are dense (pricing runs over them as rows);
  // with several, each block's rows touch only that block's columns and none is dense.
  c.max_dense_rows = 6;
  return c;
}

LpCapacity section_lp_capacity() {
  LpCapacity c;
  c.max_rows = 6 + kMaxContactPoints + 64;
  c.max_cols = kMaxGenerators + 2;
  c.max_nonzeros = kMaxGenerators * 7 + 2 * (3 + 64);
  c.max_dense_rows = 6;  // the force and moment rows: every multiplier has a non-zero there
  return c;
}

LpCapacity ray_lp_capacity() {
  LpCapacity c;
  c.max_rows = 6 + 2 * kMaxContactPoints;
  c.max_cols = kMaxGenerators + 1;
  c.max_nonzeros = kMaxGenerators * 8 + 6 + 2 * kMaxContactPoints;
  c.max_dense_rows = 6;  // the force and moment rows, as in the section LP
  return c;
}

}  // namespace balance::detail
