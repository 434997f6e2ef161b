// Properties of the balance regions that need no LP oracle:
//  4. analytic cases: flat feet give the convex hull of the contacts; the static polygon does
//     not depend on the mass nor on a common contact height; with a single zero acceleration
//     the exact 3D region is a vertical prism over the static polygon;
//  5. invariance under a rotation about the gravity axis and a horizontal translation;
//  6. monotonicity: adding an acceleration never enlarges the region;
//  9. bad inputs: kInvalidProblem / kEmpty, never a crash, never NaN;
// 10. determinism: bit-identical results from fresh and reused workspaces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "region_test_stances.hpp"
// White-box, for RegionProperties.FreshWorkspaceContentDoesNotChangeTheProjectionResult only.
#include "../../balance/src/balance_data.hpp"

namespace balance::test {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSlack = 1e-7;

// 2D convex hull (Andrew's monotone chain), counter-clockwise, no collinear points.
std::vector<Vector2d> convex_hull(std::vector<Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

double polygon_area(const std::vector<Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vector2d& u = p[i];
    const Vector2d& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

double distance_to_segment(const Vector2d& x, const Vector2d& a, const Vector2d& b) {
  const Vector2d d = b - a;
  const double t = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - x).norm();
}

double distance_to_boundary(const Vector2d& x, const std::vector<Vector2d>& poly) {
  double best = kInfinity;
  for (std::size_t i = 0; i < poly.size(); ++i)
    best = std::min(best, distance_to_segment(x, poly[i], poly[(i + 1) % poly.size()]));
  return best;
}

std::vector<Vector2d> polygon_of(const Region& r) {
  std::vector<Vector2d> p;
  for (const Vector3d& v : r.vertices) p.emplace_back(v.x(), v.y());
  return p;
}

// Points of the cross-section z = const of a 3D region (edge crossings and vertices on it).
std::vector<Vector2d> slice(const Region& r, double z) {
  std::vector<Vector2d> out;
  for (int f = 0; f + 1 < r.face_start.size(); ++f) {
    const int a = r.face_start[f], b = r.face_start[f + 1];
    for (int k = a; k < b; ++k) {
      const Vector3d& u = r.vertices[r.face_indices[k]];
      const Vector3d& v = r.vertices[r.face_indices[k + 1 < b ? k + 1 : a]];
      if (u.z() == z) out.emplace_back(u.x(), u.y());
      if ((u.z() - z) * (v.z() - z) < 0.0) {
        const double t = (z - u.z()) / (v.z() - u.z());
        const Vector3d p = u + t * (v - u);
        out.emplace_back(p.x(), p.y());
      }
    }
  }
  return out;
}

double support2(const std::vector<Vector2d>& pts, const Vector2d& d) {
  double h = -kInfinity;
  for (const Vector2d& p : pts) h = std::max(h, d.dot(p));
  return h;
}

std::string text(const BalanceProblem& p, RegionMethod m, const std::string& what) {
  return what + " method " + to_string(m) + "\n" + describe(p);
}

class RegionProperties : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = make_balance_data();
    ASSERT_TRUE(data_);
  }
  RegionStatus compute(const BalanceProblem& p, RegionMethod m, double tol, Region& out) {
    RegionSettings s;
    s.tolerance_m = tol;
    return compute_region(p, m, s, *data_, out);
  }
  BalanceDataPtr data_;
};

// ---- 4. Analytic cases ------------------------------------------------------------------------

BalanceProblem flat_feet_problem(std::mt19937& rng, double mu, int sides, bool yaw) {
  BalanceProblem p;
  p.mass_kg = uniform(rng, 20.0, 80.0);
  p.friction_sides = sides;
  const SurfaceParams s{mu, 0.0, kInfinity};
  for (int foot = 0; foot < 2; ++foot) {
    const double y = foot == 0 ? kFootY : -kFootY;
    const Vector3d c(uniform(rng, -0.1, 0.1), y, 0.0);
    const Eigen::Matrix3d R =
        yaw ? Eigen::AngleAxisd(uniform(rng, -0.4, 0.4), Vector3d::UnitZ()).toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    add_rectangle(p, c, R, kFootHalfLength, kFootHalfWidth, 4, s);
  }
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  default_com_box(p);
  return p;
}

TEST_F(RegionProperties, FlatFeetStaticPolygonIsConvexHullOfContacts) {
  std::mt19937 rng(11);
  auto r = std::make_unique<Region>();
  const double mus[3] = {1.0, 0.3, 1.0};
  const int sides[3] = {16, 4, 8};
  for (int i = 0; i < 12; ++i) {
    const BalanceProblem p = flat_feet_problem(rng, mus[i % 3], sides[i % 3], i >= 3);
    ASSERT_EQ(compute(p, RegionMethod::kStaticPolygon, 1e-6, *r), RegionStatus::kOk) << describe(p);
    std::vector<Vector2d> pts;
    for (const ContactPoint& c : p.contacts) pts.emplace_back(c.position_m.x(), c.position_m.y());
    const std::vector<Vector2d> hull = convex_hull(pts);
    const std::vector<Vector2d> poly = polygon_of(*r);
    const double ah = polygon_area(hull), ap = polygon_area(poly);
    EXPECT_NEAR(ap / ah, 1.0, 1e-6) << "area " << ap << " vs hull " << ah << "\n" << describe(p);
    double worst = 0.0;
    for (const Vector2d& v : poly) worst = std::max(worst, distance_to_boundary(v, hull));
    for (const Vector2d& v : hull) worst = std::max(worst, distance_to_boundary(v, poly));
    EXPECT_LE(worst, 1e-6) << describe(p);
    EXPECT_EQ(poly.size(), hull.size()) << describe(p);
  }
}

TEST_F(RegionProperties, StaticPolygonDoesNotDependOnMassNorCommonHeight) {
  std::mt19937 rng(12);
  auto a = std::make_unique<Region>(), b = std::make_unique<Region>();
  for (int i = 0; i < 10; ++i) {
    // Any contact geometry: the mass only scales the forces (no fmin / fmax).
    BalanceProblem p = make_stance(rng, kind_of_index(i));
    for (ContactPoint& c : p.contacts) {
      c.fmin_N = 0.0;
      c.fmax_N = kInfinity;
    }
    ASSERT_TRUE(usable(compute(p, RegionMethod::kStaticPolygon, 1e-6, *a))) << describe(p);
    BalanceProblem q = p;
    q.mass_kg = p.mass_kg * 3.7;
    ASSERT_TRUE(usable(compute(q, RegionMethod::kStaticPolygon, 1e-6, *b))) << describe(q);
    double diff = 0.0;
    for (const Vector3d& d : directions(5, 64, true))
      diff = std::max(diff, std::abs(vertex_support(*a, d) - vertex_support(*b, d)));
    EXPECT_LE(diff, 1e-9) << "mass " << p.mass_kg << " vs " << q.mass_kg << "\n" << describe(p);
  }
  // Coplanar horizontal contacts at any common height.
  for (int i = 0; i < 6; ++i) {
    BalanceProblem p = flat_feet_problem(rng, 0.7, 8, true);
    p.contacts[0].fmax_N = 150.0;  // force limits are allowed here
    ASSERT_TRUE(usable(compute(p, RegionMethod::kStaticPolygon, 1e-6, *a))) << describe(p);
    BalanceProblem q = p;
    const double z0 = uniform(rng, -0.5, 1.5);
    for (ContactPoint& c : q.contacts) c.position_m.z() += z0;
    ASSERT_TRUE(usable(compute(q, RegionMethod::kStaticPolygon, 1e-6, *b))) << describe(q);
    double diff = 0.0;
    for (const Vector3d& d : directions(6, 64, true))
      diff = std::max(diff, std::abs(vertex_support(*a, d) - vertex_support(*b, d)));
    EXPECT_LE(diff, 1e-9) << "height " << z0 << "\n" << describe(p);
  }
}

TEST_F(RegionProperties, ZeroAccelerationExactRegionIsVerticalPrismOverStaticPolygon) {
  std::mt19937 rng(13);
  auto r3 = std::make_unique<Region>(), r2 = std::make_unique<Region>();
  for (int i = 0; i < 10; ++i) {
    BalanceProblem p = make_stance(rng, kind_of_index(i));
    p.com_accelerations_mps2.clear();
    (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
    const RegionStatus s3 = compute(p, RegionMethod::kExact, 1e-5, *r3);
    const RegionStatus s2 = compute(p, RegionMethod::kStaticPolygon, 1e-5, *r2);
    ASSERT_EQ(usable(s3), usable(s2)) << to_string(s3) << " vs " << to_string(s2) << describe(p);
    if (!usable(s3)) continue;
    for (const Halfspace3& h : r3->halfspaces)
      EXPECT_TRUE(std::abs(h.normal.z()) <= 1e-9 || std::abs(std::abs(h.normal.z()) - 1.0) <= 1e-12)
          << "face normal (" << h.normal.transpose() << ") neither horizontal nor vertical\n"
          << describe(p);
    const std::vector<Vector2d> low = slice(*r3, 0.5), high = slice(*r3, 1.5);
    ASSERT_GE(low.size(), 3u);
    ASSERT_GE(high.size(), 3u);
    double diff_z = 0.0, diff_static = 0.0;
    for (const Vector3d& d3 : directions(7, 64, true)) {
      const Vector2d d(d3.x(), d3.y());
      diff_z = std::max(diff_z, std::abs(support2(low, d) - support2(high, d)));
      diff_static = std::max(diff_static, std::abs(support2(low, d) - vertex_support(*r2, d3)));
    }
    EXPECT_LE(diff_z, 1e-9) << describe(p);
    EXPECT_LE(diff_static, 1e-5 + kSlack) << describe(p);
  }
}

// ---- 5. Invariance: rotation about gravity, horizontal translation -----------------------------

BalanceProblem transformed(const BalanceProblem& p, const Eigen::Matrix3d& R, const Vector3d& t) {
  BalanceProblem q = p;
  for (ContactPoint& c : q.contacts) {
    c.position_m = R * c.position_m + t;
    c.normal = R * c.normal;
    c.tangent1 = R * c.tangent1;  // the friction polygon turns with the contact
  }
  for (Vector3d& a : q.com_accelerations_mps2) a = R * a;
  for (Halfspace3& h : q.com_bounds) {
    h.normal = R * h.normal;
    h.offset += h.normal.dot(t);
  }
  return q;
}

TEST_F(RegionProperties, InvariantUnderRotationAboutGravityAndHorizontalTranslation) {
  std::mt19937 rng(14);
  auto a = std::make_unique<Region>(), b = std::make_unique<Region>();
  double worst_support[3] = {0, 0, 0}, worst_containment[3] = {0, 0, 0};
  int compared[3] = {0, 0, 0};
  for (int i = 0; i < 15; ++i) {
    const BalanceProblem p = make_stance(rng, kind_of_index(i));
    const double angle = uniform(rng, -std::numbers::pi, std::numbers::pi);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix();
    const Vector3d t(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), 0.0);
    const BalanceProblem q = transformed(p, R, t);
    for (int m = 0; m < 3; ++m) {
      const double tol = kMethods[m] == RegionMethod::kProjection ? 1e-3 : 1e-5;
      const RegionStatus sa = compute(p, kMethods[m], tol, *a);
      const RegionStatus sb = compute(q, kMethods[m], tol, *b);
      ASSERT_EQ(sa, sb) << "rotation " << angle << " translation " << t.transpose() << "\n"
                        << text(p, kMethods[m], "stance " + std::to_string(i));
      if (!usable(sa)) continue;
      ++compared[m];
      const bool planar = kMethods[m] == RegionMethod::kStaticPolygon;
      // Support functions: h_b(R d) = h_a(d) + (R d) . t.
      double diff = 0.0;
      for (const Vector3d& d : directions(static_cast<unsigned>(100 + i), 64, planar))
        diff = std::max(
            diff, std::abs(vertex_support(*b, R * d) - vertex_support(*a, d) - (R * d).dot(t)));
      // Mutual containment within the guaranteed face gaps (tolerance, or the reported gap).
      const double gap_a =
          kMethods[m] == RegionMethod::kProjection ? a->stats.max_support_gap_m : tol;
      const double gap_b =
          kMethods[m] == RegionMethod::kProjection ? b->stats.max_support_gap_m : tol;
      double in_a = -kInfinity, in_b = -kInfinity;
      for (const Vector3d& v : b->vertices)
        in_a = std::max(in_a, halfspace_violation(*a, R.transpose() * (v - t)));
      for (const Vector3d& v : a->vertices)
        in_b = std::max(in_b, halfspace_violation(*b, R * v + t));
      EXPECT_LE(in_a, gap_a + 1e-6) << text(p, kMethods[m], "stance " + std::to_string(i));
      EXPECT_LE(in_b, gap_b + 1e-6) << text(p, kMethods[m], "stance " + std::to_string(i));
      if (kMethods[m] != RegionMethod::kProjection) {
        EXPECT_LE(diff, 1e-6 + tol)
            << "rotation " << angle << " translation " << t.transpose() << "\n"
            << text(p, kMethods[m], "stance " + std::to_string(i));
      }
      worst_support[m] = std::max(worst_support[m], diff);
      worst_containment[m] = std::max(worst_containment[m], std::max(in_a - gap_a, in_b - gap_b));
    }
  }
  for (int m = 0; m < 3; ++m)
    std::printf(
        "[measure] test5 %s: %d pairs, max support difference %.3g m, max containment "
        "excess %.3g m\n",
        to_string(kMethods[m]), compared[m], worst_support[m], worst_containment[m]);
  EXPECT_GT(compared[1], 8);
}

// ---- 6. Monotonicity in the acceleration set -------------------------------------------------

TEST_F(RegionProperties, AddingAnAccelerationNeverEnlargesTheRegion) {
  std::mt19937 rng(15);
  auto small = std::make_unique<Region>(), large = std::make_unique<Region>();
  int checked = 0;
  double worst[2] = {-kInfinity, -kInfinity};
  for (int i = 0; i < 30; ++i) {
    BalanceProblem p = make_stance(rng, kind_of_index(i));
    while (p.com_accelerations_mps2.size() >= kMaxAccelerations)
      p.com_accelerations_mps2.pop_back();
    BalanceProblem q = p;
    (void)q.com_accelerations_mps2.push_back(
        Vector3d(uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6)));
    for (int m = 1; m < 3; ++m) {
      const double tol = kMethods[m] == RegionMethod::kProjection ? 1e-3 : 1e-5;
      const RegionStatus sa = compute(p, kMethods[m], tol, *large);  // fewer accelerations
      const RegionStatus sb = compute(q, kMethods[m], tol, *small);
      if (sa == RegionStatus::kEmpty) {
        EXPECT_EQ(sb, RegionStatus::kEmpty) << describe(q);
      }
      if (!usable(sa) || !usable(sb)) continue;
      ++checked;
      const double bound =
          kMethods[m] == RegionMethod::kProjection ? large->stats.max_support_gap_m : tol;
      double v = -kInfinity;
      for (const Vector3d& x : small->vertices) v = std::max(v, halfspace_violation(*large, x));
      EXPECT_LE(v, bound + kSlack)
          << text(q, kMethods[m], "stance " + std::to_string(i) + " (last acceleration added)");
      worst[m - 1] = std::max(worst[m - 1], v - bound);
    }
  }
  std::printf("[measure] test6: %d pairs, max violation - bound: exact %.3g m, projection %.3g m\n",
              checked, worst[0], worst[1]);
  EXPECT_GT(checked, 20);
}

// ---- 9. Bad inputs ----------------------------------------------------------------------------

BalanceProblem valid_problem() {
  BalanceProblem p;
  p.mass_kg = 39.0;
  add_rectangle(p, Vector3d(0.0, kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, 4, SurfaceParams{});
  add_rectangle(p, Vector3d(0.0, -kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, 4, SurfaceParams{});
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  default_com_box(p);
  return p;
}

void expect_cleared(const Region& r, const std::string& what) {
  EXPECT_TRUE(r.vertices.empty()) << what;
  EXPECT_TRUE(r.halfspaces.empty()) << what;
  EXPECT_TRUE(r.face_indices.empty()) << what;
  EXPECT_TRUE(all_finite(r)) << what;
}

TEST_F(RegionProperties, InvalidInputsAreRejected) {
  auto r = std::make_unique<Region>();
  struct Bad {
    const char* what;
    BalanceProblem p;
  };
  std::vector<Bad> bad;
  auto add = [&](const char* what, auto edit) {
    BalanceProblem p = valid_problem();
    edit(p);
    bad.push_back({what, p});
  };
  add("NaN in a position", [](BalanceProblem& p) { p.contacts[3].position_m.y() = kNaN; });
  add("infinite position", [](BalanceProblem& p) { p.contacts[0].position_m.x() = kInfinity; });
  add("zero normal", [](BalanceProblem& p) { p.contacts[2].normal = Vector3d::Zero(); });
  add("non-unit normal", [](BalanceProblem& p) { p.contacts[2].normal = Vector3d(0, 0, 2); });
  add("bad tangent", [](BalanceProblem& p) { p.contacts[1].tangent1 = Vector3d::UnitZ(); });
  add("fmin > fmax", [](BalanceProblem& p) {
    p.contacts[1].fmin_N = 10.0;
    p.contacts[1].fmax_N = 5.0;
  });
  add("negative fmin", [](BalanceProblem& p) { p.contacts[1].fmin_N = -1.0; });
  add("NaN fmax", [](BalanceProblem& p) { p.contacts[1].fmax_N = kNaN; });
  add("negative friction", [](BalanceProblem& p) { p.contacts[4].friction = -0.1; });
  add("NaN friction", [](BalanceProblem& p) { p.contacts[4].friction = kNaN; });
  add("no contacts", [](BalanceProblem& p) { p.contacts.clear(); });
  add("no accelerations", [](BalanceProblem& p) { p.com_accelerations_mps2.clear(); });
  add("NaN acceleration", [](BalanceProblem& p) { p.com_accelerations_mps2[0].z() = kNaN; });
  add("no CoM bounds", [](BalanceProblem& p) { p.com_bounds.clear(); });
  add("zero CoM bound normal",
      [](BalanceProblem& p) { p.com_bounds[2].normal = Vector3d::Zero(); });
  add("NaN CoM bound offset", [](BalanceProblem& p) { p.com_bounds[2].offset = kNaN; });
  add("friction_sides 2", [](BalanceProblem& p) { p.friction_sides = 2; });
  add("friction_sides 17", [](BalanceProblem& p) { p.friction_sides = 17; });
  add("mass 0", [](BalanceProblem& p) { p.mass_kg = 0.0; });
  add("NaN mass", [](BalanceProblem& p) { p.mass_kg = kNaN; });
  add("zero gravity", [](BalanceProblem& p) { p.gravity_mps2 = Vector3d::Zero(); });
  for (const Bad& b : bad) {
    for (RegionMethod m : kMethods) {
      // Start from a valid region in `r`, so stale output would show.
      ASSERT_EQ(compute(valid_problem(), m, 1e-4, *r), RegionStatus::kOk);
      const RegionStatus st = compute(b.p, m, 1e-4, *r);
      EXPECT_EQ(st, RegionStatus::kInvalidProblem) << b.what << ", " << to_string(m);
      EXPECT_EQ(r->status, st) << b.what;
      expect_cleared(*r, std::string(b.what) + ", " + to_string(m));
    }
  }
  // Bad settings.
  for (RegionMethod m : kMethods) {
    RegionSettings s;
    for (double tol : {kNaN, -1e-3, kInfinity}) {
      s.tolerance_m = tol;
      EXPECT_EQ(compute_region(valid_problem(), m, s, *data_, *r), RegionStatus::kInvalidProblem)
          << "tolerance " << tol << " " << to_string(m);
      expect_cleared(*r, "bad tolerance");
    }
    s = RegionSettings{};
    s.max_iterations = -1;
    EXPECT_EQ(compute_region(valid_problem(), m, s, *data_, *r), RegionStatus::kInvalidProblem);
  }
  // The static polygon needs vertical gravity; the 3D methods do not.
  BalanceProblem tilted = valid_problem();
  tilted.gravity_mps2 = Vector3d(1.0, 0.0, -9.76);
  EXPECT_EQ(compute(tilted, RegionMethod::kStaticPolygon, 1e-4, *r), RegionStatus::kInvalidProblem);
  EXPECT_TRUE(usable(compute(tilted, RegionMethod::kExact, 1e-4, *r)));
}

// 33 contacts and 9 accelerations cannot even be expressed: the fixed-capacity vectors refuse
// them, and a problem filled to capacity is valid.
TEST_F(RegionProperties, CapacitiesCannotBeExceeded) {
  auto r = std::make_unique<Region>();
  BalanceProblem p = valid_problem();
  p.contacts.clear();
  std::mt19937 rng(16);
  ContactPoint c;
  for (int i = 0; i < kMaxContactPoints; ++i) {
    ASSERT_TRUE(make_contact(Vector3d(uniform(rng, -0.15, 0.15), uniform(rng, -0.2, 0.2), 0.0),
                             Vector3d::UnitZ(), 0.7, 0.0, kInfinity, &c));
    ASSERT_TRUE(p.contacts.push_back(c));
  }
  EXPECT_FALSE(p.contacts.push_back(c)) << "a 33rd contact was accepted";
  EXPECT_FALSE(p.contacts.resize(kMaxContactPoints + 1));
  EXPECT_EQ(p.contacts.size(), kMaxContactPoints);
  for (int j = 1; j < kMaxAccelerations; ++j)
    ASSERT_TRUE(p.com_accelerations_mps2.push_back(Vector3d(0.1 * j - 0.4, 0.05 * j - 0.2, 0.0)));
  EXPECT_FALSE(p.com_accelerations_mps2.push_back(Vector3d::Zero())) << "a 9th acceleration";
  EXPECT_EQ(p.com_accelerations_mps2.size(), kMaxAccelerations);
  EXPECT_FALSE(add_surface_contact(p, &c.position_m, 1, Vector3d::UnitZ(), 0.7, 0.0, kInfinity));
  for (RegionMethod m : kMethods) {
    const RegionStatus st = compute(p, m, 1e-3, *r);
    EXPECT_TRUE(usable(st)) << to_string(st) << " " << to_string(m);
    EXPECT_TRUE(all_finite(*r));
  }
}

TEST_F(RegionProperties, InfeasibleStancesAreEmpty) {
  auto r = std::make_unique<Region>();
  // A single contact carrying at most 1 N under a 39 kg robot.
  BalanceProblem p;
  p.mass_kg = 39.0;
  ContactPoint c;
  ASSERT_TRUE(make_contact(Vector3d::Zero(), Vector3d::UnitZ(), 0.7, 0.0, 1.0, &c));
  ASSERT_TRUE(p.contacts.push_back(c));
  (void)p.com_accelerations_mps2.push_back(Vector3d::Zero());
  default_com_box(p);
  for (RegionMethod m : kMethods) {
    EXPECT_EQ(compute(p, m, 1e-4, *r), RegionStatus::kEmpty) << to_string(m);
    expect_cleared(*r, to_string(m));
  }
  // Two feet whose fmin sum exceeds the weight.
  BalanceProblem q = valid_problem();
  for (ContactPoint& k : q.contacts) k.fmin_N = 100.0;  // 8 x 100 N > 39 x 9.81 N
  for (RegionMethod m : kMethods) {
    EXPECT_EQ(compute(q, m, 1e-4, *r), RegionStatus::kEmpty) << to_string(m);
    expect_cleared(*r, to_string(m));
  }
  // An empty CoM box.
  BalanceProblem e = valid_problem();
  set_com_box(e, Vector3d(0.5, -1.0, 0.0), Vector3d(0.4, 1.0, 2.0));
  for (RegionMethod m : kMethods) {
    EXPECT_EQ(compute(e, m, 1e-4, *r), RegionStatus::kEmpty) << to_string(m);
    expect_cleared(*r, to_string(m));
  }
  // CoM bounds away from the support polygon.
  BalanceProblem f = valid_problem();
  set_com_box(f, Vector3d(0.5, -1.0, 0.0), Vector3d(0.9, 1.0, 2.0));
  for (RegionMethod m : kMethods) {
    EXPECT_EQ(compute(f, m, 1e-4, *r), RegionStatus::kEmpty) << to_string(m);
    expect_cleared(*r, to_string(m));
  }
}

// Degenerate and extreme (but valid) inputs: whatever the status, never NaN, never stale data.
TEST_F(RegionProperties, ExtremeInputsNeverCrashNorGiveNaN) {
  std::mt19937 rng(17);
  auto r = std::make_unique<Region>();
  int counts[8] = {};
  for (int i = 0; i < 60; ++i) {
    BalanceProblem p = make_stance(rng, kind_of_index(i));
    switch (i % 10) {
      case 0:  // free fall for one acceleration: m (a - g) = 0
        p.com_accelerations_mps2[0] = p.gravity_mps2;
        break;
      case 1:  // zero friction
        for (ContactPoint& c : p.contacts) c.friction = 0.0;
        break;
      case 2:  // a single contact point
        while (p.contacts.size() > 1) p.contacts.pop_back();
        break;
      case 3:  // fmin = fmax
        for (ContactPoint& c : p.contacts)
          c.fmin_N = c.fmax_N = p.mass_kg * 9.81 / p.contacts.size();
        break;
      case 4:  // huge coordinates
        for (ContactPoint& c : p.contacts) c.position_m *= 1e4;
        break;
      case 5:  // tiny mass, huge acceleration
        p.mass_kg = 1e-6;
        p.com_accelerations_mps2[0] = Vector3d(50.0, -30.0, 5.0);
        break;
      case 6:  // flat CoM box
        set_com_box(p, Vector3d(-1, -1, 1.0), Vector3d(1, 1, 1.0));
        break;
      case 7:  // all contacts at one point
        for (ContactPoint& c : p.contacts) c.position_m = p.contacts[0].position_m;
        break;
      case 8:  // duplicated accelerations
        while (p.com_accelerations_mps2.size() < kMaxAccelerations)
          (void)p.com_accelerations_mps2.push_back(p.com_accelerations_mps2[0]);
        break;
      default:  // huge friction
        for (ContactPoint& c : p.contacts) c.friction = 1e3;
        break;
    }
    for (RegionMethod m : kMethods) {
      const RegionStatus st = compute(p, m, 1e-4, *r);
      ++counts[static_cast<int>(st)];
      EXPECT_EQ(r->status, st);
      EXPECT_TRUE(all_finite(*r)) << text(p, m, "case " + std::to_string(i % 10));
      if (!usable(st)) {
        expect_cleared(*r, text(p, m, "case " + std::to_string(i % 10)));
      } else {
        EXPECT_EQ(check_region_structure(*r, 1e-6), "")
            << text(p, m, "case " + std::to_string(i % 10));
      }
      EXPECT_NE(st, RegionStatus::kInvalidProblem) << text(p, m, "case " + std::to_string(i % 10));
    }
  }
  std::printf("[measure] test9 extreme inputs: ");
  for (int s = 0; s < 7; ++s)
    std::printf("%s %d; ", to_string(static_cast<RegionStatus>(s)), counts[s]);
  std::printf("\n");
}

// ---- 10. Determinism --------------------------------------------------------------------------

bool identical(const Region& a, const Region& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(),
                       sizeof(*x.data()) * static_cast<std::size_t>(x.size())) == 0;
  };
  return a.status == b.status && same(a.vertices, b.vertices) && same(a.face_start, b.face_start) &&
         same(a.face_indices, b.face_indices) && same(a.halfspaces, b.halfspaces) &&
         a.stats.max_support_gap_m == b.stats.max_support_gap_m &&
         a.stats.measure == b.stats.measure;
}

TEST_F(RegionProperties, ResultsAreBitIdenticalAcrossWorkspaces) {
  std::mt19937 rng(18);
  std::vector<BalanceProblem> stances{seventeen_point_stance()};
  for (int i = 0; i < 6; ++i) stances.push_back(make_stance(rng, kind_of_index(i)));
  auto first = std::make_unique<Region>(), second = std::make_unique<Region>(),
       reused = std::make_unique<Region>(), other = std::make_unique<Region>();
  for (std::size_t s = 0; s < stances.size(); ++s) {
    for (RegionMethod m : kMethods) {
      const double tol = m == RegionMethod::kProjection ? 1e-3 : 1e-5;
      BalanceDataPtr fresh1 = make_balance_data(), fresh2 = make_balance_data();
      ASSERT_TRUE(fresh1 && fresh2);
      RegionSettings set;
      set.tolerance_m = tol;
      (void)compute_region(stances[s], m, set, *fresh1, *first);
      (void)compute_region(stances[s], m, set, *fresh2, *second);
      EXPECT_TRUE(identical(*first, *second)) << text(stances[s], m, "two fresh workspaces");
      // Reuse: the shared workspace has just computed other problems with every method.
      for (RegionMethod m2 : kMethods)
        (void)compute_region(stances[(s + 1) % stances.size()], m2, set, *data_, *other);
      (void)compute_region(stances[s], m, set, *data_, *reused);
      EXPECT_TRUE(identical(*first, *reused)) << text(stances[s], m, "reused workspace");
      (void)compute_region(stances[s], m, set, *data_, *reused);
      EXPECT_TRUE(identical(*first, *reused)) << text(stances[s], m, "same workspace, twice");
    }
  }
}

// Regression test (reproducer of a defect since fixed): make_balance_data() left the projection
// method's support cache uninitialised (make_array: new (std::nothrow) T[n]) and
// compute_projection_region() read it for face slots it had never scanned: cache_valid()
// compared support_inner_gen[f] with the face's generation, then dereferenced support_face[f].
// valgrind: "Conditional jump or move depends on uninitialised value(s) at cache_valid
// (projection_region.cpp:63), created by make_array<unsigned int> (balance_region.cpp:61)";
// test_region_oracle crashed (SIGSEGV in compute_projection_region) in about one run in three
// with address-space randomisation. The garbage is made deterministic here: a fresh slot's first
// face had generation 1, so a cache claiming "face 1 of every slot, supported by outer face 1,
// gap 0" was taken as valid for new faces (17-point stance: 110 instead of 106 vertices).
TEST_F(RegionProperties, FreshWorkspaceContentDoesNotChangeTheProjectionResult) {
  const BalanceProblem p = seventeen_point_stance();
  RegionSettings s;
  s.tolerance_m = 1e-3;
  auto clean = std::make_unique<Region>(), poisoned = std::make_unique<Region>();
  BalanceDataPtr a = make_balance_data();
  ASSERT_TRUE(a);
  ASSERT_EQ(compute_region(p, RegionMethod::kProjection, s, *a, *clean), RegionStatus::kOk);
  BalanceDataPtr b = make_balance_data();
  ASSERT_TRUE(b);
  for (int f = 0; f < 2 * kMaxHullPoints; ++f) {  // the arrays' sizes in balance_data_create()
    b->support_value[f] = 0.0;
    b->support_face[f] = 1;
    b->support_gen[f] = 1;
    b->support_inner_gen[f] = 1;
  }
  ASSERT_EQ(compute_region(p, RegionMethod::kProjection, s, *b, *poisoned), RegionStatus::kOk);
  EXPECT_TRUE(identical(*clean, *poisoned))
      << "clean workspace: " << clean->vertices.size() << " vertices, " << clean->stats.iterations
      << " iterations, max gap " << clean->stats.max_support_gap_m << "; same workspace with other "
      << "initial content: " << poisoned->vertices.size() << " vertices, "
      << poisoned->stats.iterations << " iterations, max gap " << poisoned->stats.max_support_gap_m;
}

}  // namespace
}  // namespace balance::test
