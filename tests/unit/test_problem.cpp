// Unit tests of balance/problem.hpp: check_problem, default_tangent, make_contact,
// add_surface_contact, set_com_box, to_string(ProblemError).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "balance/problem.hpp"

namespace {

using balance::BalanceProblem;
using balance::ContactPoint;
using balance::ProblemError;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Three valid contacts on the ground, one acceleration, a box of CoM bounds.
BalanceProblem valid_problem() {
  BalanceProblem p;
  p.mass_kg = 39.0;
  for (int i = 0; i < 3; ++i) {
    ContactPoint c;
    c.position_m = Vector3d(0.1 * i, 0.2 * (i - 1), 0.0);
    c.normal = Vector3d::UnitZ();
    c.tangent1 = Vector3d::UnitX();
    c.friction = 0.7;
    c.fmin_N = 0.0;
    c.fmax_N = 400.0;
    EXPECT_TRUE(p.contacts.push_back(c));
  }
  EXPECT_TRUE(p.com_accelerations_mps2.push_back(Vector3d::Zero()));
  balance::set_com_box(p, Vector3d(-1, -1, 0), Vector3d(1, 1, 2));
  return p;
}

void expect_error(const BalanceProblem& p, ProblemError error, int index) {
  const balance::ProblemCheck check = balance::check_problem(p);
  EXPECT_FALSE(check.ok());
  EXPECT_EQ(check.error, error) << "got " << balance::to_string(check.error);
  EXPECT_EQ(check.index, index);
}

TEST(CheckProblem, ValidProblemPasses) {
  const balance::ProblemCheck check = balance::check_problem(valid_problem());
  EXPECT_TRUE(check.ok()) << balance::to_string(check.error);
  EXPECT_EQ(check.index, -1);
}

TEST(CheckProblem, InfiniteFmaxAndEqualBoundsAreValid) {
  BalanceProblem p = valid_problem();
  p.contacts[0].fmax_N = balance::kInfinity;
  p.contacts[1].fmin_N = 5.0;
  p.contacts[1].fmax_N = 5.0;
  p.contacts[2].friction = 0.0;
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(CheckProblem, NonVerticalGravityIsNotReported) {
  // kGravityNotVertical belongs to the static method, not to check_problem.
  BalanceProblem p = valid_problem();
  p.gravity_mps2 = Vector3d(1.0, 0.0, -9.0);
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(CheckProblem, Mass) {
  BalanceProblem p = valid_problem();
  p.mass_kg = 0.0;
  expect_error(p, ProblemError::kNonPositiveMass, -1);
  p.mass_kg = -1.0;
  expect_error(p, ProblemError::kNonPositiveMass, -1);
  p.mass_kg = kNaN;
  expect_error(p, ProblemError::kNonFiniteValue, -1);
  p.mass_kg = balance::kInfinity;
  expect_error(p, ProblemError::kNonFiniteValue, -1);
}

TEST(CheckProblem, Gravity) {
  BalanceProblem p = valid_problem();
  p.gravity_mps2 = Vector3d::Zero();
  expect_error(p, ProblemError::kZeroGravity, -1);
  p.gravity_mps2 = Vector3d(0, kNaN, -9.81);
  expect_error(p, ProblemError::kNonFiniteValue, -1);
}

TEST(CheckProblem, FrictionSides) {
  BalanceProblem p = valid_problem();
  p.friction_sides = balance::kMinFrictionSides;
  EXPECT_TRUE(balance::check_problem(p).ok());
  p.friction_sides = balance::kMaxFrictionSides;
  EXPECT_TRUE(balance::check_problem(p).ok());
  p.friction_sides = balance::kMinFrictionSides - 1;
  expect_error(p, ProblemError::kBadFrictionSides, -1);
  p.friction_sides = balance::kMaxFrictionSides + 1;
  expect_error(p, ProblemError::kBadFrictionSides, -1);
}

TEST(CheckProblem, NoContacts) {
  BalanceProblem p = valid_problem();
  p.contacts.clear();
  expect_error(p, ProblemError::kNoContacts, -1);
}

TEST(CheckProblem, ContactNonFiniteFieldsReportTheContactIndex) {
  {
    BalanceProblem p = valid_problem();
    p.contacts[2].position_m.y() = kNaN;
    expect_error(p, ProblemError::kNonFiniteValue, 2);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[1].normal.x() = balance::kInfinity;
    expect_error(p, ProblemError::kNonFiniteValue, 1);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[1].tangent1.x() = kNaN;
    expect_error(p, ProblemError::kNonFiniteValue, 1);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[0].friction = kNaN;
    expect_error(p, ProblemError::kNonFiniteValue, 0);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[0].friction = balance::kInfinity;
    expect_error(p, ProblemError::kNonFiniteValue, 0);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[2].fmin_N = balance::kInfinity;
    expect_error(p, ProblemError::kNonFiniteValue, 2);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[2].fmax_N = kNaN;
    expect_error(p, ProblemError::kNonFiniteValue, 2);
  }
}

TEST(CheckProblem, NormalMustBeUnit) {
  BalanceProblem p = valid_problem();
  p.contacts[1].normal = Vector3d::Zero();
  p.contacts[1].tangent1 = Vector3d::UnitX();
  expect_error(p, ProblemError::kZeroNormal, 1);
  p.contacts[1].normal = Vector3d(0, 0, 2);
  expect_error(p, ProblemError::kZeroNormal, 1);
  p.contacts[1].normal = Vector3d(0, 0, 1.0 + 1e-8);  // beyond the 1e-9 tolerance
  expect_error(p, ProblemError::kZeroNormal, 1);
  p.contacts[1].normal = Vector3d(0, 0, 1.0 + 1e-11);  // within it
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(CheckProblem, TangentMustBeUnitAndOrthogonal) {
  BalanceProblem p = valid_problem();
  p.contacts[0].tangent1 = Vector3d(2, 0, 0);
  expect_error(p, ProblemError::kBadTangent, 0);
  p.contacts[0].tangent1 = Vector3d(0, 0, 1);  // unit but equal to the normal
  expect_error(p, ProblemError::kBadTangent, 0);
  const double a = 1e-6;  // unit, but 1e-6 rad away from orthogonal
  p.contacts[0].tangent1 = Vector3d(std::cos(a), 0, std::sin(a));
  expect_error(p, ProblemError::kBadTangent, 0);
  p.contacts[0].tangent1 = Vector3d(0, -1, 0);
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(CheckProblem, FrictionAndForceBounds) {
  {
    BalanceProblem p = valid_problem();
    p.contacts[2].friction = -0.1;
    expect_error(p, ProblemError::kNegativeFriction, 2);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[1].fmin_N = -1.0;
    expect_error(p, ProblemError::kNegativeFmin, 1);
  }
  {
    BalanceProblem p = valid_problem();
    p.contacts[0].fmin_N = 50.0;
    p.contacts[0].fmax_N = 10.0;
    expect_error(p, ProblemError::kFminAboveFmax, 0);
  }
}

TEST(CheckProblem, Accelerations) {
  BalanceProblem p = valid_problem();
  p.com_accelerations_mps2.clear();
  expect_error(p, ProblemError::kNoAccelerations, -1);
  ASSERT_TRUE(p.com_accelerations_mps2.push_back(Vector3d(0.4, 0, 0)));
  ASSERT_TRUE(p.com_accelerations_mps2.push_back(Vector3d(0, kNaN, 0)));
  expect_error(p, ProblemError::kNonFiniteValue, 1);
  p.com_accelerations_mps2[1] = Vector3d(0, 0.3, 0);
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(CheckProblem, ComBounds) {
  BalanceProblem p = valid_problem();
  p.com_bounds.clear();
  expect_error(p, ProblemError::kNoComBounds, -1);

  p = valid_problem();
  p.com_bounds[3].normal = Vector3d::Zero();
  expect_error(p, ProblemError::kZeroBoundNormal, 3);

  p = valid_problem();
  p.com_bounds[4].offset = kNaN;
  expect_error(p, ProblemError::kNonFiniteValue, 4);

  p = valid_problem();
  p.com_bounds[5].offset = balance::kInfinity;
  expect_error(p, ProblemError::kNonFiniteValue, 5);

  p = valid_problem();
  p.com_bounds[0].normal = Vector3d(kNaN, 0, 0);
  expect_error(p, ProblemError::kNonFiniteValue, 0);

  // A non-unit bound normal is allowed (only non-zero is required).
  p = valid_problem();
  p.com_bounds[0].normal = Vector3d(2, 0, 0);
  p.com_bounds[0].offset = 2.0;
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(ProblemErrorToString, EveryValueHasADistinctMessage) {
  std::set<std::string> seen;
  const int last = static_cast<int>(ProblemError::kGravityNotVertical);
  for (int e = 0; e <= last; ++e) {
    const char* s = balance::to_string(static_cast<ProblemError>(e));
    ASSERT_NE(s, nullptr);
    EXPECT_GT(std::string(s).size(), 3u);
    EXPECT_TRUE(seen.insert(s).second) << "duplicate message: " << s;
  }
}

// Hand-computed from t1 = normalize(u x e), e = x if |u_x| < 0.9 else y.
TEST(DefaultTangent, MatchesTheContractOnAxes) {
  // z x x = y
  EXPECT_TRUE(balance::default_tangent(Vector3d::UnitZ()).isApprox(Vector3d(0, 1, 0), 1e-15));
  // -z x x = -y
  EXPECT_TRUE(balance::default_tangent(-Vector3d::UnitZ()).isApprox(Vector3d(0, -1, 0), 1e-15));
  // y x x = -z
  EXPECT_TRUE(balance::default_tangent(Vector3d::UnitY()).isApprox(Vector3d(0, 0, -1), 1e-15));
  // |u_x| >= 0.9: x x y = z, -x x y = -z
  EXPECT_TRUE(balance::default_tangent(Vector3d::UnitX()).isApprox(Vector3d(0, 0, 1), 1e-15));
  EXPECT_TRUE(balance::default_tangent(-Vector3d::UnitX()).isApprox(Vector3d(0, 0, -1), 1e-15));
}

TEST(DefaultTangent, SwitchesAxisAtPointNine) {
  // u = (0.9, 0, sqrt(1 - 0.81)): |u_x| = 0.9 is not < 0.9, so e = y:
  // u x y = (-u_z, 0, u_x) / |.| = (-sqrt(0.19), 0, 0.9).
  const Vector3d u(0.9, 0.0, std::sqrt(0.19));
  EXPECT_TRUE(balance::default_tangent(u).isApprox(Vector3d(-std::sqrt(0.19), 0, 0.9), 1e-14));
  // Just below: e = x: u x x = (0, u_z, -u_y) -> (0, 1, 0) for u_y = 0.
  const Vector3d w(0.899, 0.0, std::sqrt(1 - 0.899 * 0.899));
  EXPECT_TRUE(balance::default_tangent(w).isApprox(Vector3d(0, 1, 0), 1e-14));
}

TEST(DefaultTangent, UnitAndOrthogonalForManyNormals) {
  // Deterministic sweep over the sphere.
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double az = 2.0 * std::numbers::pi * i / 40.0;
      const double el = std::numbers::pi * j / 20.0 - std::numbers::pi / 2.0;
      const Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Vector3d t = balance::default_tangent(u);
      EXPECT_NEAR(t.norm(), 1.0, 1e-12);
      EXPECT_NEAR(t.dot(u), 0.0, 1e-12);
    }
  }
}

TEST(MakeContact, NormalisesTheNormalAndUsesTheDefaultTangent) {
  ContactPoint c;
  ASSERT_TRUE(balance::make_contact(Vector3d(1, 2, 3), Vector3d(3, 0, 4), 0.5, 1.0, 20.0, &c));
  EXPECT_EQ(c.position_m, Vector3d(1, 2, 3));
  EXPECT_TRUE(c.normal.isApprox(Vector3d(0.6, 0, 0.8), 1e-15));
  // (0.6, 0, 0.8) x (1, 0, 0) = (0, 0.8, 0) -> (0, 1, 0)
  EXPECT_TRUE(c.tangent1.isApprox(Vector3d(0, 1, 0), 1e-15));
  EXPECT_EQ(c.friction, 0.5);
  EXPECT_EQ(c.fmin_N, 1.0);
  EXPECT_EQ(c.fmax_N, 20.0);
}

TEST(MakeContact, TinyAndHugeNormalsAreNormalisedExactly) {
  ContactPoint c;
  ASSERT_TRUE(balance::make_contact(Vector3d::Zero(), Vector3d(0, 1e-200, 1e-200), 0.5, 0, 1, &c));
  EXPECT_NEAR(c.normal.norm(), 1.0, 1e-15);
  EXPECT_TRUE(c.normal.isApprox(Vector3d(0, 1, 1).normalized(), 1e-15));
  ASSERT_TRUE(balance::make_contact(Vector3d::Zero(), Vector3d(1e300, 0, 1e300), 0.5, 0, 1, &c));
  EXPECT_TRUE(c.normal.isApprox(Vector3d(1, 0, 1).normalized(), 1e-15));
}

TEST(MakeContact, RejectsZeroAndNonFiniteNormals) {
  ContactPoint c;
  c.friction = 0.123;
  EXPECT_FALSE(balance::make_contact(Vector3d::Zero(), Vector3d::Zero(), 0.5, 0, 1, &c));
  EXPECT_FALSE(balance::make_contact(Vector3d::Zero(), Vector3d(0, kNaN, 1), 0.5, 0, 1, &c));
  EXPECT_FALSE(
      balance::make_contact(Vector3d::Zero(), Vector3d(0, 0, balance::kInfinity), 0.5, 0, 1, &c));
  EXPECT_EQ(c.friction, 0.123);  // untouched on failure
  EXPECT_FALSE(balance::make_contact(Vector3d::Zero(), Vector3d::UnitZ(), 0.5, 0, 1, nullptr));
}

TEST(AddSurfaceContact, AppendsEveryVertexWithTheSameFrame) {
  BalanceProblem p = valid_problem();
  const Vector3d verts[4] = {{0.5, 0.1, 0.7}, {0.6, 0.1, 0.7}, {0.6, 0.2, 0.7}, {0.5, 0.2, 0.7}};
  ASSERT_TRUE(balance::add_surface_contact(p, verts, 4, Vector3d(0, 0, 2), 0.6, 1.0, 50.0));
  ASSERT_EQ(p.contacts.size(), 7);
  for (int k = 0; k < 4; ++k) {
    const ContactPoint& c = p.contacts[3 + k];
    EXPECT_EQ(c.position_m, verts[k]);
    EXPECT_TRUE(c.normal.isApprox(Vector3d::UnitZ(), 1e-15));
    EXPECT_TRUE(c.tangent1.isApprox(Vector3d::UnitY(), 1e-15));
    EXPECT_EQ(c.friction, 0.6);
    EXPECT_EQ(c.fmin_N, 1.0);
    EXPECT_EQ(c.fmax_N, 50.0);
  }
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(AddSurfaceContact, AllOrNothingAtCapacity) {
  BalanceProblem p;
  Vector3d verts[balance::kMaxContactPoints];
  for (int k = 0; k < balance::kMaxContactPoints; ++k) verts[k] = Vector3d(0.01 * k, 0, 0);
  ASSERT_TRUE(balance::add_surface_contact(p, verts, balance::kMaxContactPoints - 2,
                                           Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_EQ(p.contacts.size(), balance::kMaxContactPoints - 2);
  // Three more would exceed the capacity: nothing is added.
  EXPECT_FALSE(balance::add_surface_contact(p, verts, 3, Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_EQ(p.contacts.size(), balance::kMaxContactPoints - 2);
  // Exactly two fit.
  EXPECT_TRUE(balance::add_surface_contact(p, verts, 2, Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_EQ(p.contacts.size(), balance::kMaxContactPoints);
  EXPECT_FALSE(balance::add_surface_contact(p, verts, 1, Vector3d::UnitZ(), 0.5, 0, 10));
}

TEST(AddSurfaceContact, RejectsBadInputWithoutSideEffects) {
  BalanceProblem p = valid_problem();
  const Vector3d verts[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(balance::add_surface_contact(p, verts, 3, Vector3d::Zero(), 0.5, 0, 10));
  EXPECT_FALSE(balance::add_surface_contact(p, verts, 0, Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_FALSE(balance::add_surface_contact(p, verts, -1, Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_FALSE(balance::add_surface_contact(p, nullptr, 3, Vector3d::UnitZ(), 0.5, 0, 10));
  EXPECT_EQ(p.contacts.size(), 3);
}

TEST(SetComBox, SixUnitHalfspacesDescribingTheBox) {
  BalanceProblem p;
  Vector3d dummy_lo(-9, -9, -9), dummy_hi(9, 9, 9);
  balance::set_com_box(p, dummy_lo, dummy_hi);
  const Vector3d lo(-0.5, -0.25, 0.1), hi(0.75, 0.3, 1.2);
  balance::set_com_box(p, lo, hi);  // replaces, does not append
  ASSERT_EQ(p.com_bounds.size(), 6);
  for (const balance::Halfspace3& h : p.com_bounds) EXPECT_NEAR(h.normal.norm(), 1.0, 0.0);

  auto inside = [&](const Vector3d& c) {
    for (const balance::Halfspace3& h : p.com_bounds) {
      if (h.normal.dot(c) > h.offset + 1e-12) return false;
    }
    return true;
  };
  EXPECT_TRUE(inside(0.5 * (lo + hi)));
  // All 8 corners are inside (on the boundary).
  for (int m = 0; m < 8; ++m) {
    const Vector3d corner((m & 1) ? hi.x() : lo.x(), (m & 2) ? hi.y() : lo.y(),
                          (m & 4) ? hi.z() : lo.z());
    EXPECT_TRUE(inside(corner)) << m;
  }
  // Stepping out through each face violates the box.
  for (int axis = 0; axis < 3; ++axis) {
    Vector3d c = 0.5 * (lo + hi);
    c[axis] = hi[axis] + 1e-6;
    EXPECT_FALSE(inside(c)) << "above axis " << axis;
    c[axis] = lo[axis] - 1e-6;
    EXPECT_FALSE(inside(c)) << "below axis " << axis;
  }
}

}  // namespace
