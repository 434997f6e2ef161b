// Instruction counts of the balance library's cyclic functions on the paper's stances
// (tests/bench/hrp4_stances.hpp): compute_region (exact, static, projection) and the warm
// re-solve of a support LP, plus their worst cases. Run by run_timing.py under callgrind;
// argv[1] selects the case.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "../bench/hrp4_stances.hpp"
#include "balance/balance_region.hpp"
#include "balance/lp_solver.hpp"
#include "callgrind_count.hpp"

namespace {

using balance::RegionMethod;
using balance::stances::Stance;

Stance stance_of(int points) {
  return points == 8    ? Stance::kTwoFeet
         : points == 13 ? Stance::kFeetAndTable
                        : Stance::kFeetTableAndBox;
}

// The capacity's worst case: 32 contact points (the two soles as 4 x 3 grids, both palms as
// 4-point rectangles), 16 friction sides, 8 accelerations.
balance::BalanceProblem capacity_problem() {
  balance::BalanceProblem p = balance::stances::hrp4_stance(Stance::kFeetTableAndBox, true);
  p.friction_sides = balance::kMaxFrictionSides;
  p.contacts.clear();
  for (const double yc : {0.095, -0.095})
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) {
        balance::ContactPoint c;
        (void)balance::make_contact(
            Eigen::Vector3d(-0.1125 + 0.075 * i, yc - 0.0625 + 0.0625 * j, 0.0),
            Eigen::Vector3d::UnitZ(), 0.7, 0.0, 400.0, &c);
        (void)p.contacts.push_back(c);
      }
  const Eigen::Vector3d table(0.40, -0.30, 0.70), box(0.40, 0.30, 0.85);
  for (int k = 0; k < 4; ++k) {
    const double sx = (k & 1) ? 0.03 : -0.03, sy = (k & 2) ? 0.02 : -0.02;
    balance::ContactPoint c;
    (void)balance::make_contact(table + Eigen::Vector3d(sx, sy, 0), Eigen::Vector3d::UnitZ(), 0.5,
                                0.0, 100.0, &c);
    (void)p.contacts.push_back(c);
    (void)balance::make_contact(box + Eigen::Vector3d(0, sx, sy), -Eigen::Vector3d::UnitX(), 0.5,
                                0.0, 100.0, &c);
    (void)p.contacts.push_back(c);
  }
  return p;
}

int run_region(const char* label, const balance::BalanceProblem& problem, RegionMethod method,
               double tolerance_m) {
  auto data = balance::make_balance_data();
  auto region = std::make_unique<balance::Region>();
  balance::RegionSettings settings;
  settings.tolerance_m = tolerance_m;
  if (!data) return 1;
  // One uncounted call first: the counted one is the cyclic call on a used workspace.
  if (balance::compute_region(problem, method, settings, *data, *region) !=
      balance::RegionStatus::kOk) {
    std::fprintf(stderr, "%s: compute_region failed\n", label);
    return 1;
  }
  balance::RegionStatus st = balance::RegionStatus::kOk;
  timing::count(label,
                [&] { st = balance::compute_region(problem, method, settings, *data, *region); });
  if (st != balance::RegionStatus::kOk) return 1;
  timing::info(label, "contact_points", problem.contacts.size());
  timing::info(label, "accelerations", problem.com_accelerations_mps2.size());
  timing::info(label, "lp_solves", region->stats.lp_solves);
  timing::info(label, "pivots", static_cast<double>(region->stats.pivots));
  timing::info(label, "iterations", region->stats.iterations);
  timing::info(label, "halfspaces", region->halfspaces.size());
  return 0;
}

// The support LP of one stance and acceleration built on the LP's public API: the weights of
// the friction-cone edges (u + mu (cos t1 + sin t2), so u . g = 1 and a contact's normal force
// is the sum of its weights) and the CoM; equilibrium of forces and moments about the origin,
// sum f = w and sum p x f + w x c = 0 with w = m (a - g) (in weights, w / (m |g|)).
struct SupportLp {
  std::vector<std::byte> memory;
  balance::LpWorkspace ws;
  int com = 0;
};

bool build_support_lp(const balance::BalanceProblem& p, SupportLp& lp) {
  const int sides = p.friction_sides, points = p.contacts.size();
  const int rows = 6 + points, cols = points * sides + 3;
  // Dense force and moment rows, as the library's own support LPs (joint_lp_capacity).
  const balance::LpCapacity cap{rows, cols, cols * 7, 6};
  lp.memory.resize(balance::lp_memsize(cap));
  if (balance::lp_create(cap, lp.memory.data(), lp.memory.size(), &lp.ws) !=
          balance::LpStatus::kOk ||
      balance::lp_begin(lp.ws, rows, cols) != balance::LpStatus::kOk)
    return false;
  const double weight_N = p.mass_kg * p.gravity_mps2.norm();
  const Eigen::Vector3d w = (p.mass_kg / weight_N) * (p.com_accelerations_mps2[0] - p.gravity_mps2);
  for (int i = 0; i < points; ++i) {
    const balance::ContactPoint& c = p.contacts[i];
    const Eigen::Vector3d t2 = c.normal.cross(c.tangent1);
    for (int k = 0; k < sides; ++k) {
      const double th = 2.0 * M_PI * k / sides;
      const Eigen::Vector3d g =
          c.normal + c.friction * (std::cos(th) * c.tangent1 + std::sin(th) * t2);
      const Eigen::Vector3d m = c.position_m.cross(g);
      const int idx[7] = {0, 1, 2, 3, 4, 5, 6 + i};
      const double val[7] = {g.x(), g.y(), g.z(), m.x(), m.y(), m.z(), 1.0};
      if (balance::lp_add_column(lp.ws, 0.0, balance::kLpInfinity, 0.0, 7, idx, val) !=
          balance::LpStatus::kOk)
        return false;
    }
  }
  lp.com = points * sides;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d col = w.cross(Eigen::Vector3d::Unit(a));
    const int idx[3] = {3, 4, 5};
    const double val[3] = {col.x(), col.y(), col.z()};
    if (balance::lp_add_column(lp.ws, -1.0, 1.0, 0.0, 3, idx, val) != balance::LpStatus::kOk)
      return false;
  }
  for (int r = 0; r < 3; ++r) (void)balance::lp_set_row_bounds(lp.ws, r, w[r], w[r]);
  for (int r = 3; r < 6; ++r) (void)balance::lp_set_row_bounds(lp.ws, r, 0.0, 0.0);
  for (int i = 0; i < points; ++i)
    (void)balance::lp_set_row_bounds(lp.ws, 6 + i, p.contacts[i].fmin_N / weight_N,
                                     p.contacts[i].fmax_N / weight_N);
  return balance::lp_end(lp.ws) == balance::LpStatus::kOk;
}

// Directions on a golden-angle spiral: deterministic and evenly spread over the sphere.
Eigen::Vector3d direction(int i, int n) {
  const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z),
               phi = 2.399963229728653 * i;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Warm: each solve starts from the previous direction's optimal basis (the projection method's
// inner step); cold: from the logical basis (the worst case of one support LP).
int run_support_lp(const char* label, bool cold) {
  const balance::BalanceProblem p = balance::stances::hrp4_stance(Stance::kFeetTableAndBox, false);
  SupportLp lp;
  if (!build_support_lp(p, lp) || balance::lp_solve(lp.ws).status != balance::LpStatus::kOptimal) {
    std::fprintf(stderr, "%s: the support LP did not solve\n", label);
    return 1;
  }
  constexpr int kDirections = 64;
  int max_pivots = 0, total = 0;
  for (int i = 0; i < kDirections; ++i) {
    const Eigen::Vector3d d = direction(i, kDirections);
    for (int a = 0; a < 3; ++a) (void)balance::lp_set_cost(lp.ws, lp.com + a, -d[a]);
    if (cold) balance::lp_discard_basis(lp.ws);
    balance::LpInfo info;
    timing::count(label, [&] { info = balance::lp_solve(lp.ws); });
    if (info.status != balance::LpStatus::kOptimal) return 1;
    max_pivots = std::max(max_pivots, info.iterations);
    total += info.iterations;
  }
  timing::info(label, "rows", lp.ws.rows);
  timing::info(label, "cols", lp.ws.cols);
  timing::info(label, "pivots_mean", total / double(kDirections));
  timing::info(label, "pivots_max", max_pivots);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <case>\n", argv[0]);
    return 2;
  }
  const char* c = argv[1];
  constexpr double kTickTolerance_m = 1e-3;  // the firmware's exact-method tolerance
  int points = 0;
  char label[64];
  if (std::sscanf(c, "region_exact_%d", &points) == 1 &&
      (points == 8 || points == 13 || points == 17)) {
    std::snprintf(label, sizeof label, "region_exact_%d", points);
    return run_region(label, balance::stances::hrp4_stance(stance_of(points), true),
                      RegionMethod::kExact, kTickTolerance_m);
  }
  if (std::sscanf(c, "region_static_%d", &points) == 1 &&
      (points == 8 || points == 13 || points == 17)) {
    std::snprintf(label, sizeof label, "region_static_%d", points);
    return run_region(label, balance::stances::hrp4_stance(stance_of(points), false),
                      RegionMethod::kStaticPolygon, balance::RegionSettings{}.tolerance_m);
  }
  if (std::strcmp(c, "region_projection_17") == 0)
    return run_region(c, balance::stances::hrp4_stance(Stance::kFeetTableAndBox, true),
                      RegionMethod::kProjection, kTickTolerance_m);
  if (std::strcmp(c, "region_exact_worst") == 0)
    return run_region(c, capacity_problem(), RegionMethod::kExact,
                      balance::RegionSettings{}.tolerance_m);
  if (std::strcmp(c, "lp_warm_resolve") == 0) return run_support_lp(c, false);
  if (std::strcmp(c, "lp_cold_solve") == 0) return run_support_lp(c, true);
  std::fprintf(stderr, "unknown case %s\n", c);
  return 2;
}
