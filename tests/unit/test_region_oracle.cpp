// Balance regions against an independent GLPK oracle (test-only dependency).
//
// The oracle (region_glpk_oracle.hpp) is built directly from the definition of the (linearised)
// region Y, with its own LP code (it shares nothing with balance's LP builder or solver): c is in Y
// iff c is in the CoM bounds and, for EVERY acceleration a_j, there are cone multipliers lambda_ijk
// >= 0 with
//   sum_ik lambda_ijk g_ik = m (a_j - g),   sum_ik lambda_ijk r_i x g_ik = c x m (a_j - g),
//   fmin_i <= sum_k lambda_ijk <= fmax_i,
// g_ik = u_i + mu_i (cos th_k t1_i + sin th_k t2_i), th_k = 2 pi k / S, t2 = u x t1. All
// accelerations share the same c (one joint LP). Multipliers are in units of the weight m|g|.
//   * support(d)  = max d . c over Y,
//   * distance(v) = min ||c - v||_inf over Y (0 inside; how far a vertex is outside Y, in m).
//
// Checks (numbered as in the test plan):
//  1. every vertex of every method's region is in Y (distance <= 1e-7 m);
//  2. structure: halfspaces hold at every vertex, unit normals, planar CCW (and convex up to
//     1e-4 m) faces, closed polytope with V - E + F = 2;
//  3. support gaps: 0 <= h_Y(d) - max_v d.v in >= 50 random directions per stance, <= the
//     tolerance for the static polygon and kExact, the per-face guarantee h_Y(a_i) - b_i <=
//     tolerance (exact, static) or <= stats.max_support_gap_m (projection; see face_gap_bound),
//     and the measured gaps by tolerance;
//  7. method agreement on 200 random multi-contact stances;
//  8. the stabiliplus example contact sets (through balance_io when it is built);
// and reproducers of the defects these checks found (RegionBugs.*, RegionContracts.*).
//
// GLPK: floating-point simplex without glp_scale_prob (its automatic scaling made it stop up to
// 4e-4 m short of the optimum), results that would fail a check confirmed by glp_exact.
#include <glpk.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "region_glpk_oracle.hpp"
#include "region_test_stances.hpp"

#ifdef BALANCE_HAVE_IO
#include "contact_set_io.hpp"
#endif

namespace balance::test {
namespace {

using Eigen::Vector3d;

constexpr double kSlack = 1e-7;  // numerical slack of every inequality checked here (m)

// ---- Helpers -----------------------------------------------------------------------------------

// Single cross-section: one acceleration with m(a - g) vertical (the prism's axis is then
// orthogonal to the z bounds, so the region's cross-sections are the section polygon itself).
bool single_vertical_section(const BalanceProblem& p) {
  if (p.com_accelerations_mps2.size() != 1) return false;
  const Vector3d w = p.com_accelerations_mps2[0] - p.gravity_mps2;
  return w.x() == 0.0 && w.y() == 0.0;
}

struct Measured {
  double max = 0.0;
  std::string where;
  void update(double v, const std::string& w) {
    if (v > max) {
      max = v;
      where = w;
    }
  }
};

// ---- One stance, its three regions and oracles -------------------------------------------------

struct Case {
  std::string name;
  BalanceProblem problem;
  RegionSettings settings[3];
  std::unique_ptr<Region> region[3];
  std::unique_ptr<Oracle> oracle;         // the problem's accelerations
  std::unique_ptr<Oracle> static_oracle;  // a single zero acceleration
};

std::unique_ptr<Case> make_case(const std::string& name, const BalanceProblem& p, BalanceData& data,
                                double static_tol, double exact_tol, double projection_tol) {
  auto c = std::make_unique<Case>();
  c->name = name;
  c->problem = p;
  const double tol[3] = {static_tol, exact_tol, projection_tol};
  for (int m = 0; m < 3; ++m) {
    c->settings[m].tolerance_m = tol[m];
    c->region[m] = std::make_unique<Region>();
    (void)compute_region(p, kMethods[m], c->settings[m], data, *c->region[m]);
  }
  c->oracle = std::make_unique<Oracle>(p, false);
  c->static_oracle = std::make_unique<Oracle>(p, true);
  return c;
}

std::string case_text(const Case& c, int m) {
  return c.name + " method " + to_string(kMethods[m]) + " tolerance " +
         std::to_string(c.settings[m].tolerance_m) + " status " + to_string(c.region[m]->status) +
         "\n" + describe(c.problem);
}

// Test 1: distance of every vertex to Y. Returns the worst distance.
double check_vertices_in_y(Case& c, int m, Measured* worst) {
  const Region& r = *c.region[m];
  if (!usable(r.status)) return 0.0;
  const bool is_static = kMethods[m] == RegionMethod::kStaticPolygon;
  Oracle& o = is_static ? *c.static_oracle : *c.oracle;
  double max_d = 0.0;
  for (int v = 0; v < r.vertices.size(); ++v) {
    double d = o.distance(r.vertices[v], is_static);
    if (!(d <= 1e-9)) d = o.distance(r.vertices[v], is_static, true);  // confirm exactly
    EXPECT_TRUE(d <= kSlack) << "vertex " << v << " (" << r.vertices[v].transpose()
                             << ") is outside Y by " << d << " m (inf-norm)\n"
                             << case_text(c, m);
    if (std::isfinite(d)) max_d = std::max(max_d, d);
  }
  if (worst) worst->update(max_d, c.name + " " + to_string(kMethods[m]));
  return max_d;
}

// The guaranteed bound on h_Y(a) - b over the faces a . c <= b of a region: the tolerance
// (exact, static: each face is an edge of a cross-section simplified from the inside), or the
// reported max support gap (projection: Y is inside the outer polytope). Projection faces are
// merged nearly coplanar hull triangles whose mean plane is not one the gap was measured on:
// kFacetAngle x the region's diameter is added for them (the merge angle tolerance of
// region_from_primal_hull is larger, 1e-4 rad, but 1e-6 has sufficed; see
// RegionContracts.ProjectionMaxSupportGapBoundsEveryReturnedFace for the strict version).
constexpr double kFacetAngle = 1e-6;

double diameter(const Region& r) {
  Eigen::AlignedBox3d box;
  for (const Vector3d& v : r.vertices) box.extend(v);
  return r.vertices.empty() ? 0.0 : box.diagonal().norm();
}

double face_gap_bound(const Region& r, RegionMethod m, double tolerance) {
  if (m != RegionMethod::kProjection) return tolerance;
  return r.stats.max_support_gap_m + kFacetAngle * diameter(r);
}

// h_Y(a) - b, confirmed by the exact simplex when the floating-point value is out of
// [-1e-9, bound + kSlack - 1e-9].
double face_gap(Oracle& o, const Halfspace3& hs, double bound) {
  double gap = o.support(hs.normal) - hs.offset;
  if (!(gap >= -1e-9) || !(gap <= bound + kSlack - 1e-9))
    gap = o.support(hs.normal, true) - hs.offset;
  return gap;
}

// Test 3. Returns the max random-direction gap.
struct GapResult {
  double max_direction_gap = 0.0;  // max over random d of h_Y(d) - max_v d.v
  double min_direction_gap = 0.0;  // should be >= -kSlack
  double max_face_gap = 0.0;       // max over faces of h_Y(a) - b
  double face_bound = 0.0;
};

GapResult check_support_gaps(Case& c, int m, int direction_count, int face_count, unsigned seed,
                             bool assert_direction_bound) {
  GapResult g;
  const Region& r = *c.region[m];
  if (!usable(r.status)) return g;
  const bool is_static = kMethods[m] == RegionMethod::kStaticPolygon;
  Oracle& o = is_static ? *c.static_oracle : *c.oracle;
  const double tol = c.settings[m].tolerance_m;
  g.face_bound = face_gap_bound(r, kMethods[m], tol);
  g.min_direction_gap = kInfinity;
  for (const Vector3d& d : directions(seed, direction_count, is_static)) {
    double h = o.support(d);
    double gap = h - vertex_support(r, d);
    if (!(gap >= -1e-9) || (assert_direction_bound && !(gap <= tol + kSlack - 1e-9))) {
      h = o.support(d, true);  // confirm exactly
      gap = h - vertex_support(r, d);
    }
    EXPECT_TRUE(std::isfinite(h)) << "oracle failed in direction " << d.transpose();
    EXPECT_GE(gap, -kSlack) << "region sticks out of Y in direction (" << d.transpose() << ")\n"
                            << case_text(c, m);
    if (assert_direction_bound) {
      EXPECT_LE(gap, tol + kSlack)
          << "support gap above the tolerance in direction (" << d.transpose() << ")\n"
          << case_text(c, m);
    }
    g.max_direction_gap = std::max(g.max_direction_gap, gap);
    g.min_direction_gap = std::min(g.min_direction_gap, gap);
  }
  // Faces (a fixed-seed sample if there are many).
  std::vector<int> faces(static_cast<std::size_t>(r.halfspaces.size()));
  for (int f = 0; f < r.halfspaces.size(); ++f) faces[static_cast<std::size_t>(f)] = f;
  std::mt19937 rng(seed + 7);
  std::shuffle(faces.begin(), faces.end(), rng);
  if (static_cast<int>(faces.size()) > face_count)
    faces.resize(static_cast<std::size_t>(face_count));
  for (int f : faces) {
    const Halfspace3& hs = r.halfspaces[f];
    const double gap = face_gap(o, hs, g.face_bound);
    EXPECT_LE(gap, g.face_bound + kSlack)
        << "face " << f << " (" << hs.normal.transpose() << ") . c <= " << hs.offset
        << ": h_Y(a) - b = " << gap << " above the bound " << g.face_bound << "\n"
        << case_text(c, m);
    EXPECT_GE(gap, -kSlack) << "face " << f << " cuts off region vertices?\n" << case_text(c, m);
    g.max_face_gap = std::max(g.max_face_gap, gap);
  }
  return g;
}

// ---- The shared set of stances of tests 1-3 ---------------------------------------------------

constexpr int kStancesPerKind = 4;
constexpr unsigned kStanceSeed = 20240611;

class RegionOracle : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto t0 = std::chrono::steady_clock::now();
    data_ = new BalanceDataPtr(make_balance_data());
    ASSERT_TRUE(*data_);
    cases_ = new std::vector<std::unique_ptr<Case>>;
    std::mt19937 rng(kStanceSeed);
    for (int i = 0; i < 5 * kStancesPerKind; ++i) {
      const StanceKind kind = kind_of_index(i);
      const BalanceProblem p = make_stance(rng, kind);
      const std::string name = std::string(to_string(kind)) + " #" + std::to_string(i) + " (seed " +
                               std::to_string(kStanceSeed) + ")";
      cases_->push_back(make_case(name, p, **data_, 1e-5, 1e-4, 1e-3));
    }
    // The 17-point stance, and a static-only one (single zero acceleration).
    cases_->push_back(make_case("17-point", seventeen_point_stance(), **data_, 1e-5, 1e-5, 1e-3));
    BalanceProblem s = seventeen_point_stance();
    s.com_accelerations_mps2.clear();
    (void)s.com_accelerations_mps2.push_back(Vector3d::Zero());
    cases_->push_back(make_case("17-point static", s, **data_, 1e-5, 1e-5, 1e-3));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[measure] RegionOracle setup: %zu stances, %.0f ms\n", cases_->size(), ms);
  }
  static void TearDownTestSuite() {
    delete cases_;
    cases_ = nullptr;
    delete data_;
    data_ = nullptr;
  }
  static BalanceDataPtr* data_;
  static std::vector<std::unique_ptr<Case>>* cases_;
};

BalanceDataPtr* RegionOracle::data_ = nullptr;
std::vector<std::unique_ptr<Case>>* RegionOracle::cases_ = nullptr;

// ---- Oracle self-checks -------------------------------------------------------------------------

// A single flat foot (rectangle 0.22 x 0.13 m, centred at the origin), zero acceleration, no
// force limit: Y is the rectangle x the z range of the bounds.
TEST(OracleSelfCheck, FootRectangleIsAnalytic) {
  BalanceProblem p;
  p.mass_kg = 39.0;
  add_rectangle(p, Vector3d::Zero(), Eigen::Matrix3d::Identity(), kFootHalfLength, kFootHalfWidth,
                4, SurfaceParams{0.7, 0.0, kInfinity});
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  default_com_box(p);
  Oracle o(p, false);
  EXPECT_FALSE(o.empty());
  for (const Vector3d& d : directions(3, 16, false)) {
    const double expected = kFootHalfLength * std::abs(d.x()) + kFootHalfWidth * std::abs(d.y()) +
                            std::max(2.0 * d.z(), 0.0);
    EXPECT_NEAR(o.support(d), expected, 1e-9) << d.transpose();
  }
  EXPECT_NEAR(o.distance(Vector3d(0.2, 0.0, 1.0)), 0.09, 1e-9);
  EXPECT_NEAR(o.distance(Vector3d(0.0, 0.0, 1.0)), 0.0, 1e-12);
  EXPECT_NEAR(o.distance(Vector3d(0.0, 0.1, 2.5)), 0.5, 1e-9);
  EXPECT_NEAR(o.distance(Vector3d(0.0, 0.1, 2.5), true), 0.035, 1e-9);
  // 1 N of force for a 39 kg robot: empty.
  for (ContactPoint& c : p.contacts) c.fmax_N = 0.25;
  Oracle tiny(p, false);
  EXPECT_TRUE(tiny.empty());
  EXPECT_EQ(tiny.distance(Vector3d::Zero()), kInfinity);
}

// GLPK's floating-point simplex alone against the polished (exact rational) oracle.
TEST(OracleSelfCheck, FloatingPointSimplexMatchesExactArithmetic) {
  std::mt19937 rng(99);
  double worst = 0.0;
  int compared = 0;
  for (int i = 0; i < 10; ++i) {
    const BalanceProblem p = make_stance(rng, kind_of_index(i));
    Oracle o(p, false);
    if (o.empty()) continue;
    for (const Vector3d& d : directions(static_cast<unsigned>(i), 5, false)) {
      const double a = o.support(d);
      const double e = o.support(d, true);
      ASSERT_TRUE(std::isfinite(a) && std::isfinite(e)) << describe(p);
      EXPECT_NEAR(a, e, 1e-9) << describe(p);
      worst = std::max(worst, std::abs(a - e));
      ++compared;
    }
    std::printf(
        "[measure] oracle stance %d (%d points, %d accelerations): float %.1f ms, exact "
        "%.1f ms for %ld solves\n",
        i, p.contacts.size(), p.com_accelerations_mps2.size(), o.float_ms(), o.exact_ms(),
        o.solves());
  }
  EXPECT_GT(compared, 20);
  std::printf("[measure] oracle |float simplex - exact| max %.3g m\n", worst);
}

// ---- Tests 1-3 on the shared stances ----------------------------------------------------------

// Test 1.
TEST_F(RegionOracle, EveryVertexIsInY) {
  Measured worst[3];
  int regions = 0, vertices = 0;
  for (auto& c : *cases_) {
    for (int m = 0; m < 3; ++m) {
      if (!usable(c->region[m]->status)) continue;
      ++regions;
      vertices += c->region[m]->vertices.size();
      check_vertices_in_y(*c, m, &worst[m]);
    }
  }
  for (int m = 0; m < 3; ++m)
    std::printf("[measure] test1 %s: max vertex distance outside Y %.3g m (%s)\n",
                to_string(kMethods[m]), worst[m].max, worst[m].where.c_str());
  std::printf("[measure] test1: %d regions, %d vertices checked\n", regions, vertices);
  EXPECT_GT(regions, 40);
}

// Test 2.
TEST_F(RegionOracle, RegionsAreWellFormedPolytopes) {
  int usable_regions = 0;
  double dent[3] = {0, 0, 0};
  for (auto& c : *cases_) {
    for (int m = 0; m < 3; ++m) {
      const Region& r = *c->region[m];
      EXPECT_TRUE(all_finite(r)) << case_text(*c, m);
      if (!usable(r.status)) {
        EXPECT_TRUE(r.vertices.empty() && r.halfspaces.empty()) << case_text(*c, m);
        continue;
      }
      ++usable_regions;
      EXPECT_EQ(r.dimension, kMethods[m] == RegionMethod::kStaticPolygon ? 2 : 3);
      const std::string err = check_region_structure(r, kSlack, 1e-4, &dent[m]);
      EXPECT_EQ(err, "") << case_text(*c, m);
    }
  }
  for (int m = 1; m < 3; ++m)
    std::printf("[measure] test2 %s: largest face-loop dent %.3g m\n", to_string(kMethods[m]),
                dent[m]);
  EXPECT_GT(usable_regions, 40);
}

// Statuses against the oracle: empty Y <=> kEmpty.
TEST_F(RegionOracle, StatusesMatchTheOracle) {
  for (auto& c : *cases_) {
    const bool empty3 = c->oracle->empty();
    const bool empty2 = c->static_oracle->empty();
    for (int m = 0; m < 3; ++m) {
      const bool empty = kMethods[m] == RegionMethod::kStaticPolygon ? empty2 : empty3;
      const RegionStatus st = c->region[m]->status;
      if (empty) {
        EXPECT_EQ(st, RegionStatus::kEmpty) << case_text(*c, m);
      } else {
        EXPECT_NE(st, RegionStatus::kEmpty) << case_text(*c, m);
      }
      EXPECT_NE(st, RegionStatus::kSolverFailure) << case_text(*c, m);
      EXPECT_NE(st, RegionStatus::kCapacityExceeded) << case_text(*c, m);
    }
  }
}

// Test 3.
TEST_F(RegionOracle, SupportGaps) {
  Measured dir_gap[3], face_gap[3], exact_multi_ratio;
  double min_gap = kInfinity;
  for (std::size_t i = 0; i < cases_->size(); ++i) {
    Case& c = *(*cases_)[i];
    for (int m = 0; m < 3; ++m) {
      // The full bound in every direction: guaranteed for a single cross-section (the static
      // polygon, kExact with one vertical m(a - g)); for kExact with several prisms the
      // intersection of inner-simplified prisms could lose more than the tolerance at sharp
      // wedges, but it has not here (the measured ratio is printed): asserted too.
      const bool guaranteed =
          kMethods[m] == RegionMethod::kStaticPolygon ||
          (kMethods[m] == RegionMethod::kExact && single_vertical_section(c.problem));
      const bool assert_bound = guaranteed || kMethods[m] == RegionMethod::kExact;
      const GapResult g =
          check_support_gaps(c, m, 50, 24, static_cast<unsigned>(1000 + i), assert_bound);
      if (!usable(c.region[m]->status)) continue;
      dir_gap[m].update(g.max_direction_gap, c.name);
      face_gap[m].update(g.max_face_gap - g.face_bound, c.name);
      min_gap = std::min(min_gap, g.min_direction_gap);
      if (kMethods[m] == RegionMethod::kExact && !guaranteed)
        exact_multi_ratio.update(g.max_direction_gap / c.settings[m].tolerance_m, c.name);
    }
  }
  for (int m = 0; m < 3; ++m)
    std::printf("[measure] test3 %s: max direction gap %.3g m (%s); max face gap - bound %.3g m\n",
                to_string(kMethods[m]), dir_gap[m].max, dir_gap[m].where.c_str(), face_gap[m].max);
  std::printf("[measure] test3 exact, several prisms: max direction gap / tolerance %.3g (%s)\n",
              exact_multi_ratio.max, exact_multi_ratio.where.c_str());
  std::printf("[measure] test3 min direction gap %.3g m\n", min_gap);
}

// Test 3, by tolerance: the gaps in random directions shrink with the tolerance. Exact at
// 1e-3 .. 1e-6, projection at 1e-3 .. 1e-5, static at 1e-3 .. 1e-6.
TEST(RegionOracleTolerance, SupportGapShrinksWithTolerance) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  std::mt19937 rng(4242);
  std::vector<BalanceProblem> stances;
  for (int i = 0; i < 5; ++i) stances.push_back(make_stance(rng, kind_of_index(i)));
  stances.push_back(seventeen_point_stance());
  const double tols[4] = {1e-3, 1e-4, 1e-5, 1e-6};
  const RegionMethod methods[3] = {RegionMethod::kStaticPolygon, RegionMethod::kExact,
                                   RegionMethod::kProjection};
  auto region = std::make_unique<Region>();
  for (int m = 0; m < 3; ++m) {
    double max_gap[4] = {0, 0, 0, 0}, max_face[4] = {0, 0, 0, 0}, max_ratio[4] = {0, 0, 0, 0};
    const int n_tol = methods[m] == RegionMethod::kProjection ? 3 : 4;
    for (std::size_t s = 0; s < stances.size(); ++s) {
      const BalanceProblem& p = stances[s];
      Oracle o(p, methods[m] == RegionMethod::kStaticPolygon);
      const bool planar = methods[m] == RegionMethod::kStaticPolygon;
      const std::vector<Vector3d> dirs = directions(static_cast<unsigned>(77 + s), 50, planar);
      std::vector<double> h;
      for (const Vector3d& d : dirs) h.push_back(o.support(d));
      double previous = kInfinity;
      for (int t = 0; t < n_tol; ++t) {
        RegionSettings settings;
        settings.tolerance_m = tols[t];
        const RegionStatus st = compute_region(p, methods[m], settings, *data, *region);
        if (!usable(st)) {
          EXPECT_EQ(t, 0) << "status changed with the tolerance: " << to_string(st);
          break;
        }
        double gap = 0.0;
        for (std::size_t k = 0; k < dirs.size(); ++k) {
          const double g = h[k] - vertex_support(*region, dirs[k]);
          EXPECT_GE(g, -kSlack) << describe(p);
          gap = std::max(gap, g);
        }
        const double bound = face_gap_bound(*region, methods[m], tols[t]);
        double face = 0.0;
        for (int f = 0; f < region->halfspaces.size(); f += 1 + region->halfspaces.size() / 20)
          face = std::max(face, face_gap(o, region->halfspaces[f], bound));
        EXPECT_LE(face, bound + kSlack) << to_string(methods[m]) << " tol " << tols[t] << "\n"
                                        << describe(p);
        if (methods[m] == RegionMethod::kProjection) {
          EXPECT_LE(region->stats.max_support_gap_m, tols[t]);
        }
        // Shrinks: no larger than at a 10x coarser tolerance (+ slack), and below the coarser
        // tolerance itself.
        EXPECT_LE(gap, previous + kSlack) << to_string(methods[m]) << " tol " << tols[t] << "\n"
                                          << describe(p);
        if (t > 0) {
          EXPECT_LE(gap, tols[t - 1] + kSlack) << to_string(methods[m]) << describe(p);
        }
        previous = gap;
        max_gap[t] = std::max(max_gap[t], gap);
        max_face[t] = std::max(max_face[t], face);
        max_ratio[t] = std::max(max_ratio[t], gap / tols[t]);
      }
    }
    for (int t = 0; t < n_tol; ++t)
      std::printf(
          "[measure] test3 %s tol %.0e: max direction gap %.3g m (%.3g x tol), max face "
          "gap %.3g m\n",
          to_string(methods[m]), tols[t], max_gap[t], max_ratio[t], max_face[t]);
  }
}

// ---- Test 7: method agreement on random multi-contact stances ---------------------------------

TEST(MethodAgreement, ExactAndProjectionOnRandomStances) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  constexpr int kStances = 200;
  constexpr unsigned kSeed = 777;
  std::mt19937 rng(kSeed);
  RegionSettings exact_settings, projection_settings;
  exact_settings.tolerance_m = 1e-5;
  projection_settings.tolerance_m = 1e-3;
  auto exact = std::make_unique<Region>();
  auto projection = std::make_unique<Region>();
  int ok = 0, empty = 0, no_interior = 0, oracle_empty = 0, points = 0, accs = 0;
  double worst_proj_in_exact = -kInfinity, worst_exact_in_proj = -kInfinity, dent = 0.0;
  double time_exact = 0.0, time_projection = 0.0;
  for (int i = 0; i < kStances; ++i) {
    // Every 4th stance is a general multi-contact one; the rest cycle through the kinds.
    const StanceKind kind = i % 4 == 0 ? StanceKind::kMultiContact : kind_of_index(i / 4 + i);
    BalanceProblem p = make_stance(rng, kind);
    if (i % 25 == 13) {  // a few stances without enough force: Y is empty
      for (ContactPoint& c : p.contacts) c.fmax_N = 0.2 * p.mass_kg * 9.81 / p.contacts.size();
    }
    points += p.contacts.size();
    accs += p.com_accelerations_mps2.size();
    const std::string text = std::string(to_string(kind)) + " stance #" + std::to_string(i) +
                             " (seed " + std::to_string(kSeed) + ")\n" + describe(p);
    auto t0 = std::chrono::steady_clock::now();
    const RegionStatus se = compute_region(p, RegionMethod::kExact, exact_settings, *data, *exact);
    auto t1 = std::chrono::steady_clock::now();
    const RegionStatus sp =
        compute_region(p, RegionMethod::kProjection, projection_settings, *data, *projection);
    auto t2 = std::chrono::steady_clock::now();
    time_exact += std::chrono::duration<double, std::milli>(t1 - t0).count();
    time_projection += std::chrono::duration<double, std::milli>(t2 - t1).count();
    Oracle o(p, false);
    const bool y_empty = o.empty();
    oracle_empty += y_empty ? 1 : 0;
    if (y_empty) {
      EXPECT_EQ(se, RegionStatus::kEmpty) << text;
      EXPECT_EQ(sp, RegionStatus::kEmpty) << text;
    }
    const bool ue = usable(se), up = usable(sp);
    EXPECT_EQ(ue, up) << "exact " << to_string(se) << ", projection " << to_string(sp) << "\n"
                      << text;
    if (!ue || !up) {
      EXPECT_EQ(se, sp) << text;
      if (se == RegionStatus::kEmpty) ++empty;
      if (se == RegionStatus::kNoInterior) ++no_interior;
      if (!y_empty) {
        EXPECT_NE(se, RegionStatus::kEmpty) << "oracle: Y is not empty\n" << text;
      }
      continue;
    }
    ++ok;
    EXPECT_EQ(check_region_structure(*exact, kSlack, 1e-4, &dent), "") << "exact\n" << text;
    EXPECT_EQ(check_region_structure(*projection, kSlack, 1e-4, &dent), "") << "projection\n"
                                                                            << text;
    // Projection vertices are in Y; every exact face is within the exact tolerance of Y.
    double a = -kInfinity;
    for (const Vector3d& v : projection->vertices) a = std::max(a, halfspace_violation(*exact, v));
    EXPECT_LE(a, exact_settings.tolerance_m + kSlack) << text;
    // Exact vertices are in Y; every projection face is within max_support_gap_m of Y.
    double b = -kInfinity;
    for (const Vector3d& v : exact->vertices) b = std::max(b, halfspace_violation(*projection, v));
    EXPECT_LE(b, projection->stats.max_support_gap_m + exact_settings.tolerance_m + kSlack) << text;
    worst_proj_in_exact = std::max(worst_proj_in_exact, a);
    worst_exact_in_proj = std::max(worst_exact_in_proj, b - projection->stats.max_support_gap_m);
  }
  std::printf(
      "[measure] test7: %d stances (%d points, %d accelerations in total): %d ok, %d "
      "empty (oracle: %d), %d no interior\n",
      kStances, points, accs, ok, empty, oracle_empty, no_interior);
  std::printf(
      "[measure] test7: max over projection vertices of exact violation %.3g m; max over "
      "exact vertices of projection violation - gap %.3g m\n",
      worst_proj_in_exact, worst_exact_in_proj);
  std::printf(
      "[measure] test7: exact %.1f ms, projection %.1f ms in total; largest face-loop "
      "dent %.3g m\n",
      time_exact, time_projection, dent);
  EXPECT_GT(ok, kStances / 2);
  EXPECT_GT(oracle_empty, 0);
}

// ---- Strict contracts (reproducers of defects found by the tests above) -----------------------

// stats.max_support_gap_m of the projection method should bound h_Y(a) - b for every RETURNED
// face a . c <= b (the face gaps above allow kFacetAngle x diameter more, because the returned
// faces are merged hull triangles with a mean plane).
TEST(RegionContracts, ProjectionMaxSupportGapBoundsEveryReturnedFace) {
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  std::mt19937 rng(4242);  // the stances of SupportGapShrinksWithTolerance
  auto region = std::make_unique<Region>();
  double worst = -kInfinity;
  std::string where;
  for (int i = 0; i < 5; ++i) {
    const BalanceProblem p = make_stance(rng, kind_of_index(i));
    Oracle o(p, false);
    for (double tol : {1e-3, 1e-4}) {
      RegionSettings s;
      s.tolerance_m = tol;
      if (!usable(compute_region(p, RegionMethod::kProjection, s, *data, *region))) continue;
      const double bound = region->stats.max_support_gap_m;
      for (int f = 0; f < region->halfspaces.size(); ++f) {
        const double gap = face_gap(o, region->halfspaces[f], bound);
        EXPECT_LE(gap, bound + kSlack)
            << "stance " << i << " of std::mt19937(4242), projection, tolerance " << tol
            << ": face " << f << " (" << region->halfspaces[f].normal.transpose()
            << ") . c <= " << region->halfspaces[f].offset << " has h_Y(a) - b = " << gap
            << " > max_support_gap_m = " << bound << "\n"
            << describe(p);
        if (gap - bound > worst) {
          worst = gap - bound;
          where = "stance " + std::to_string(i) + " tol " + std::to_string(tol);
        }
      }
    }
  }
  std::printf(
      "[measure] projection: max over returned faces of (h_Y(a) - b) - max_support_gap_m "
      "= %.3g m (%s)\n",
      worst, where.c_str());
}

// A contact with every field given (bit-exact reproducers).
void add_point(BalanceProblem& p, const Vector3d& r, const Vector3d& u, const Vector3d& t1,
               double mu, double fmin, double fmax) {
  ContactPoint c;
  c.position_m = r;
  c.normal = u;
  c.tangent1 = t1;
  c.friction = mu;
  c.fmin_N = fmin;
  c.fmax_N = fmax;
  ASSERT_TRUE(p.contacts.push_back(c));
}

// Reproducer (minimised from MethodAgreement stance #8, seed 777): two feet points and a hand on
// a wall and one on a table, a single zero acceleration, 16 friction sides. kExact returns
// kEmpty while Y has a large interior (the static polygon and the projection method are fine;
// with 3..12 sides, fmin = 0 on the table contact, no fmax, mass 40 or a = (1e-3, 0, 0) kExact
// is fine too; a = (0, 0, 0.1) still fails). Both cross-sections are for a vertical m(a - g):
// the static polygon uses the (x, y) basis, kExact plane_basis(w) = (y, -x).
TEST(RegionBugs, ExactSectionEmptyAlthoughYHasInterior) {
  BalanceProblem p;
  p.mass_kg = 67.976511496777633;
  p.friction_sides = 16;
  const Vector3d z = Vector3d::UnitZ(), y(0.0, 1.0, 0.0), wall(0.0, -1.0, 0.0);
  const double mu1 = 0.65111309965119935, f1 = 707.58490905091639;
  const double mu2 = 0.78441787079658432, f2 = 578.23886842302636;
  add_point(p, {0.083954307231808092, 0.16500000000000001, 0.0}, z, y, mu1, 0.0, f1);
  add_point(p, {-0.13604569276819189, 0.10000000000000001, 0.0}, z, y, mu1, 0.0, f1);
  add_point(p, {0.083954307231808092, 0.10000000000000001, 0.0}, z, y, mu1, 0.0, f1);
  add_point(p, {0.27898462241314481, 0.50400248533864522, 1.2269880179895039}, wall, z, mu2, 0.0,
            f2);
  add_point(p, {0.19898462241314482, 0.50400248533864522, 1.2269880179895039}, wall, z, mu2, 0.0,
            f2);
  add_point(p, {0.19898462241314482, 0.50400248533864522, 1.1469880179895038}, wall, z, mu2, 0.0,
            f2);
  add_point(p, {0.19898462241314482, 0.50400248533864522, 1.1869880179895038}, wall, z, mu2, 0.0,
            f2);
  add_point(p, {0.23898462241314483, 0.50400248533864522, 1.1469880179895038}, wall, z, mu2, 0.0,
            f2);
  add_point(p, {0.47157138524888503, -0.26430347740867188, 0.69999999999999996}, z, y,
            0.58311413978942728, 2.8691784642960112, 961.01187792658448);
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  default_com_box(p);
  ASSERT_TRUE(check_problem(p).ok());
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  Oracle o(p, false);
  ASSERT_FALSE(o.empty());
  const double width_x = o.support(Vector3d::UnitX()) + o.support(-Vector3d::UnitX());
  const double width_y = o.support(Vector3d::UnitY()) + o.support(-Vector3d::UnitY());
  EXPECT_GT(width_x, 0.5);
  EXPECT_GT(width_y, 0.5);
  auto r = std::make_unique<Region>();
  RegionSettings s;
  s.tolerance_m = 1e-5;
  EXPECT_EQ(compute_region(p, RegionMethod::kStaticPolygon, s, *data, *r), RegionStatus::kOk);
  EXPECT_EQ(compute_region(p, RegionMethod::kExact, s, *data, *r), RegionStatus::kOk)
      << "Y is " << width_x << " m wide in x and " << width_y << " m in y";
  s.tolerance_m = 1e-3;
  EXPECT_EQ(compute_region(p, RegionMethod::kProjection, s, *data, *r), RegionStatus::kOk);
}

// Reproducer (minimised from MethodAgreement stance #36, seed 777): kExact returns kNoInterior
// for a single acceleration while Y has an interior.
TEST(RegionBugs, ExactSectionFlatAlthoughYHasInterior) {
  BalanceProblem p;
  p.mass_kg = 64.660331036918251;
  p.friction_sides = 8;
  const Vector3d z = Vector3d::UnitZ(), y(0.0, 1.0, 0.0), wall(0.0, -1.0, 0.0);
  const Vector3d tilted(0.018756082703515482, 0.075828972395685021, 0.99694441986854665);
  const Vector3d tilted_t1(0.0, 0.99711982400600196, -0.075842313877147891);
  const double mu1 = 0.72048520481747702, fmin1 = 1.7377832619453046;
  const double mu2 = 0.84265688133432493, fmin2 = 3.1506669835817198, fmax2 = 235.69570600484261;
  const double mu3 = 0.61302897413911417, fmin3 = 1.377298896213538, fmax3 = 767.92208922461668;
  add_point(p, {0.11, 0.16500000000000001, 0.0}, z, y, mu1, fmin1, kInfinity);
  add_point(p, {-0.11, 0.16500000000000001, 0.0}, z, y, mu1, fmin1, kInfinity);
  add_point(p, {0.010848395977196709, -0.069659279380721265, 0.05316700796547566}, tilted,
            tilted_t1, mu2, fmin2, fmax2);
  add_point(p, {-0.2030503208593778, -0.018207100740238777, 0.053277682329198141}, tilted,
            tilted_t1, mu2, fmin2, fmax2);
  add_point(p, {-0.1909784163911383, 0.53841719626219398, 1.3511972980506783}, wall, z, mu3, fmin3,
            fmax3);
  add_point(p, {-0.27097841639113829, 0.53841719626219398, 1.3511972980506783}, wall, z, mu3, fmin3,
            fmax3);
  add_point(p, {-0.1909784163911383, 0.53841719626219398, 1.2711972980506783}, wall, z, mu3, fmin3,
            fmax3);
  add_point(p, {-0.23097841639113831, 0.53841719626219398, 1.3511972980506783}, wall, z, mu3, fmin3,
            fmax3);
  (void)p.com_accelerations_mps2.push_back(
      Vector3d(-0.2116637655306953, -0.22815115677319861, 0.27619562507791368));
  default_com_box(p);
  ASSERT_TRUE(check_problem(p).ok());
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  Oracle o(p, false);
  ASSERT_FALSE(o.empty());
  // Y contains a ball: the widths along three axes are all large.
  for (int a = 0; a < 3; ++a) {
    const double w = o.support(Vector3d::Unit(a)) + o.support(-Vector3d::Unit(a));
    EXPECT_GT(w, 0.1) << "axis " << a;
  }
  auto r = std::make_unique<Region>();
  RegionSettings s;
  s.tolerance_m = 1e-5;
  EXPECT_EQ(compute_region(p, RegionMethod::kExact, s, *data, *r), RegionStatus::kOk);
  s.tolerance_m = 1e-3;
  EXPECT_EQ(compute_region(p, RegionMethod::kProjection, s, *data, *r), RegionStatus::kOk);
}

// Regression test (reproducer of a defect since fixed in region_from_primal_hull): the 17-point
// stance with a single zero acceleration, kProjection at 1e-3. The region had two vertices
// 4e-8 m apart (near (-0.06, -0.165, 0)); one face used one of them and the neighbouring faces
// the other, so the face loops did not close (edge 5->6 had no twin, V - E + F = 3):
// hull_facets() dropped near-collinear loop points per facet independently (drop_collinear),
// and facets left with fewer than 3 points were skipped. 9 of the 185 usable projection regions
// of MethodAgreement had the same defect.
TEST(RegionBugs, ProjectionFacesCloseOnSeventeenPointStaticStance) {
  BalanceProblem p = seventeen_point_stance();
  p.com_accelerations_mps2.clear();
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  auto r = std::make_unique<Region>();
  RegionSettings s;
  s.tolerance_m = 1e-3;
  ASSERT_EQ(compute_region(p, RegionMethod::kProjection, s, *data, *r), RegionStatus::kOk);
  EXPECT_EQ(check_region_structure(*r), "");
}

// ---- Test 8: the stabiliplus example contact sets ---------------------------------------------

// Reproducer (issue 12, tests/cli/inputs/tilted_step.json): right foot flat, left foot on a step
// tilted about 17 deg with the normal written to two decimals, friction 0.43, fmax 191 N, 8
// sides. The shadow-vertex sweep cycled at one angle between the two bases of a polygon edge a
// few um long: the entering reduced cost, within the dual tolerance of zero, was divided by a
// tiny pivot element and came back as a wrong-sign reduced cost of the leaving variable, which
// re-entered at once. 1024 swept points later: kCapacityExceeded for kExact and the static
// polygon (4 sides were fine). Each region must now be complete and match the oracle.
TEST(RegionBugs, SweepCycledOnTiltedStep) {
  BalanceProblem p;
  p.mass_kg = 39.0;
  const Vector3d step_normal(-0.25, 0.17, 0.95);
  const Vector3d left[4] = {
      {0.326, 0.185, 0.091}, {0.272, 0.072, 0.097}, {0.077, 0.162, 0.03}, {0.131, 0.274, 0.024}};
  const Vector3d right[4] = {{0.1125, -0.0325, 0.0},
                             {0.1125, -0.1575, 0.0},
                             {-0.1125, -0.1575, 0.0},
                             {-0.1125, -0.0325, 0.0}};
  for (int k = 0; k < 8; ++k) {
    ContactPoint c;
    ASSERT_TRUE(make_contact(k < 4 ? left[k] : right[k - 4],
                             k < 4 ? step_normal : Vector3d::UnitZ(), 0.43, 0.0, 191.0, &c));
    ASSERT_TRUE(p.contacts.push_back(c));
  }
  for (int v = 0; v < 8; ++v)
    (void)p.com_accelerations_mps2.push_back(
        Vector3d((v & 1) ? 0.4 : -0.4, (v & 2) ? 0.3 : -0.3, (v & 4) ? 0.3 : -0.3));
  default_com_box(p);
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  for (int sides : {4, 8, 16}) {
    p.friction_sides = sides;
    auto c =
        make_case("tilted step, " + std::to_string(sides) + " sides", p, *data, 1e-5, 1e-5, 1e-3);
    for (int m = 0; m < 3; ++m) {
      ASSERT_EQ(c->region[m]->status, RegionStatus::kOk) << case_text(*c, m);
      EXPECT_EQ(check_region_structure(*c->region[m], kSlack, 1e-4), "") << case_text(*c, m);
      check_vertices_in_y(*c, m, nullptr);
      (void)check_support_gaps(*c, m, 20, 20, 5, kMethods[m] != RegionMethod::kProjection);
    }
    // The sweep visits each polygon vertex about once: no cycling.
    EXPECT_LT(c->region[0]->stats.pivots, 4 * c->region[0]->stats.iterations + 50)
        << case_text(*c, 0);
  }
}

TEST(Stabiliplus, ExampleContactSetsAgainstTheOracle) {
  const std::filesystem::path dir =
      std::filesystem::path(BALANCE_SHARED_DIR) / "reference" / "stabiliplus-contact-sets";
  if (!std::filesystem::is_directory(dir))
    GTEST_SKIP() << "no stabiliplus contact sets at " << dir.string();
#ifndef BALANCE_HAVE_IO
  GTEST_SKIP() << "balance_io (BALANCE_BUILD_TOOLS) is not built: cannot parse " << dir.string();
#else
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  auto data = make_balance_data();
  ASSERT_TRUE(data);
  int checked = 0;
  for (const auto& f : files) {
    io::ContactSet set;
    const io::IoResult res = io::load_contact_set(f.string(), set);
    ASSERT_TRUE(res.ok) << res.message;
    auto c = make_case(f.filename().string(), set.problem, *data, 1e-5, 1e-4, 1e-3);
    for (int m = 1; m < 3; ++m) {  // exact, projection
      const Region& r = *c->region[m];
      std::printf("[measure] test8 %s %s: status %s, %d vertices, %d faces\n",
                  f.filename().string().c_str(), to_string(kMethods[m]), to_string(r.status),
                  r.vertices.size(), r.halfspaces.size());
      if (c->oracle->empty()) {
        EXPECT_EQ(r.status, RegionStatus::kEmpty) << case_text(*c, m);
        continue;
      }
      ASSERT_TRUE(usable(r.status)) << case_text(*c, m);
      ++checked;
      check_vertices_in_y(*c, m, nullptr);
      EXPECT_EQ(check_region_structure(r), "") << case_text(*c, m);
      const GapResult g = check_support_gaps(*c, m, 50, 40, 5, false);
      std::printf(
          "[measure] test8 %s %s: direction gap max %.3g m, face gap max %.3g (bound %.3g); "
          "oracle %ld solves (%ld restarts), %.0f ms float, %ld exact %.0f ms\n",
          f.filename().string().c_str(), to_string(kMethods[m]), g.max_direction_gap,
          g.max_face_gap, g.face_bound, c->oracle->solves(), c->oracle->restarts(),
          c->oracle->float_ms(), c->oracle->exact_solves(), c->oracle->exact_ms());
    }
  }
  EXPECT_GT(checked, 0);
#endif
}

}  // namespace
}  // namespace balance::test
