#pragma once
// Random stances by family for the family property test (test-only). Every stance is drawn
// from its own std::mt19937 seeded by (seed, index), so a failure is reproduced from its index.
//
// Families (issue 12): two flat feet; a foot on a step (height 0..0.2 m, tilted up to 20 deg
// about x and, independently, about y, any yaw up to 0.3 rad); a palm on a table; a box push (a
// palm on a table and a palm on the side of a box); a palm on a wall; a knee on the floor or a
// thigh on a seat. The families after the first two stand on flat feet or on a step at random.
// Friction 0.2..1.0 per surface, 4 / 6 / 8 / 16 cone sides, 1 / 4 / 8 CoM accelerations, force
// bounds drawn per surface (fmin 0 or up to 2 % of the weight over the surface, fmax absent or
// 0.15..1.5 weights per surface for the legs, 20..150 N per point for the hands), mass
// 30..80 kg. Half of the stances are written as a user writes a contact set: positions rounded
// to the millimetre and normals to two decimals (not unit; make_contact normalises them), which
// is how the failure of issue 12 came in.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "region_test_stances.hpp"

namespace balance::test {

enum class Family { kFlat, kStep, kTablePalm, kBoxPush, kWallPalm, kKneeOrThigh };
inline constexpr int kFamilyCount = 6;

inline const char* to_string(Family f) {
  switch (f) {
    case Family::kFlat:
      return "flat";
    case Family::kStep:
      return "step";
    case Family::kTablePalm:
      return "table-palm";
    case Family::kBoxPush:
      return "box-push";
    case Family::kWallPalm:
      return "wall-palm";
    case Family::kKneeOrThigh:
      return "knee-or-thigh";
  }
  return "?";
}

struct FamilyStance {
  Family family = Family::kFlat;
  BalanceProblem problem;
};

namespace family_detail {

inline constexpr double kDeg = std::numbers::pi / 180.0;

struct Placement {
  bool rounded = false;  // positions to the mm, normals to 2 decimals
};

inline double round_to(double v, double step) { return std::round(v / step) * step; }

// Points of a rectangle (corners first, then edge midpoints), like add_rectangle, with the
// user-style rounding.
inline void add_patch(BalanceProblem& p, const Placement& pl, const Eigen::Vector3d& center,
                      const Eigen::Matrix3d& R, double hx, double hy, int count,
                      const SurfaceParams& s) {
  const double local[8][2] = {{hx, hy},  {-hx, hy},  {-hx, -hy}, {hx, -hy},
                              {0.0, hy}, {-hx, 0.0}, {0.0, -hy}, {hx, 0.0}};
  Eigen::Vector3d n = R.col(2);
  if (pl.rounded)
    for (int a = 0; a < 3; ++a) n[a] = round_to(n[a], 0.01);
  for (int k = 0; k < count && k < 8; ++k) {
    Eigen::Vector3d pos = center + R * Eigen::Vector3d(local[k][0], local[k][1], 0.0);
    if (pl.rounded)
      for (int a = 0; a < 3; ++a) pos[a] = round_to(pos[a], 0.001);
    ContactPoint c;
    if (!make_contact(pos, n, s.friction, s.fmin_N, s.fmax_N, &c)) continue;
    if (!p.contacts.push_back(c)) return;
  }
}

inline Eigen::Matrix3d yaw(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

inline int foot_points(std::mt19937& rng) {
  const int options[] = {4, 4, 4, 6, 8};
  return options[uniform_int(rng, 0, 4)];
}

// A surface's friction and force bounds. leg: fmax relative to the weight, shared by its points.
inline SurfaceParams params(std::mt19937& rng, double weight_N, int points, bool leg) {
  SurfaceParams s;
  s.friction = uniform(rng, 0.2, 1.0);
  s.fmin_N = coin(rng, 0.6) ? 0.0 : uniform(rng, 0.0, 0.02 * weight_N / points);
  if (leg)
    s.fmax_N = coin(rng, 0.2) ? kInfinity : uniform(rng, 0.15, 1.5) * weight_N / points;
  else
    s.fmax_N = coin(rng, 0.1) ? kInfinity : uniform(rng, 20.0, 150.0);
  if (s.fmin_N > s.fmax_N) s.fmin_N = 0.0;
  return s;
}

// Right foot flat; left foot flat (step = false) or on a step.
inline void add_feet(std::mt19937& rng, BalanceProblem& p, const Placement& pl, double weight_N,
                     bool step) {
  const int right = foot_points(rng), left = foot_points(rng);
  add_patch(p, pl, Eigen::Vector3d(uniform(rng, -0.1, 0.1), -uniform(rng, 0.08, 0.15), 0.0),
            yaw(uniform(rng, -0.3, 0.3)), kFootHalfLength, kFootHalfWidth, right,
            params(rng, weight_N, right, true));
  Eigen::Vector3d c(uniform(rng, -0.1, 0.1), uniform(rng, 0.08, 0.15), 0.0);
  Eigen::Matrix3d R = yaw(uniform(rng, -0.3, 0.3));
  if (step) {
    c = Eigen::Vector3d(uniform(rng, -0.15, 0.3), uniform(rng, 0.08, 0.3), uniform(rng, 0.0, 0.2));
    const double tilt_x = uniform(rng, -20.0, 20.0) * kDeg,
                 tilt_y = uniform(rng, -20.0, 20.0) * kDeg;
    R = Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()).toRotationMatrix() *
        Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()).toRotationMatrix() * R;
  }
  add_patch(p, pl, c, R, kFootHalfLength, kFootHalfWidth, left, params(rng, weight_N, left, true));
}

inline void add_table_palm(std::mt19937& rng, BalanceProblem& p, const Placement& pl,
                           double weight_N, double side) {
  const int n = uniform_int(rng, 1, 5);
  const Eigen::Vector3d c(uniform(rng, 0.25, 0.5), side * uniform(rng, 0.1, 0.4),
                          uniform(rng, 0.6, 0.9));
  const Eigen::Matrix3d R = random_tilt(rng, 5.0 * kDeg) * yaw(uniform(rng, -0.5, 0.5));
  add_patch(p, pl, c, R, 0.04, 0.03, n, params(rng, weight_N, n, false));
}

// The palm pushes the side of a box along +x: normal -x (yawed), vertical patch.
inline void add_box_palm(std::mt19937& rng, BalanceProblem& p, const Placement& pl, double weight_N,
                         double side) {
  const int n = uniform_int(rng, 2, 5);
  const Eigen::Vector3d c(uniform(rng, 0.3, 0.5), side * uniform(rng, 0.15, 0.35),
                          uniform(rng, 0.6, 1.0));
  const Eigen::Vector3d normal = yaw(uniform(rng, -0.3, 0.3)) * -Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  R.col(2) = normal;
  R.col(0) = Eigen::Vector3d::UnitZ().cross(normal).normalized();
  R.col(1) = normal.cross(R.col(0));
  add_patch(p, pl, c, R, 0.03, 0.04, n, params(rng, weight_N, n, false));
}

inline void add_wall_palm(std::mt19937& rng, BalanceProblem& p, const Placement& pl,
                          double weight_N) {
  const int n = uniform_int(rng, 1, 5);
  const int side = uniform_int(rng, 0, 2);  // 0: front, 1: left, 2: right
  const double dist = uniform(rng, 0.4, 0.6), h = uniform(rng, 0.9, 1.5);
  const double along = uniform(rng, -0.3, 0.3);
  Eigen::Vector3d normal, c;
  if (side == 0) {
    normal = -Eigen::Vector3d::UnitX();
    c = Eigen::Vector3d(dist, along, h);
  } else {
    const double sy = side == 1 ? 1.0 : -1.0;
    normal = Eigen::Vector3d(0.0, -sy, 0.0);
    c = Eigen::Vector3d(along, sy * dist, h);
  }
  Eigen::Matrix3d R;
  R.col(2) = normal;
  R.col(0) = Eigen::Vector3d::UnitZ().cross(normal).normalized();
  R.col(1) = normal.cross(R.col(0));
  add_patch(p, pl, c, R, 0.04, 0.04, n, params(rng, weight_N, n, false));
}

// Kneeling: one foot flat, the other leg's knee (and toes) on the floor. Or sitting: both feet
// flat or one on a step, a thigh on a seat 0.4..0.6 m high, tilted up to 30 deg.
inline void add_knee_or_thigh(std::mt19937& rng, BalanceProblem& p, const Placement& pl,
                              double weight_N) {
  if (coin(rng, 0.5)) {
    const int foot = foot_points(rng);
    add_patch(p, pl, Eigen::Vector3d(uniform(rng, 0.0, 0.25), -uniform(rng, 0.08, 0.15), 0.0),
              yaw(uniform(rng, -0.3, 0.3)), kFootHalfLength, kFootHalfWidth, foot,
              params(rng, weight_N, foot, true));
    const int knee = uniform_int(rng, 2, 4);
    const double kx = uniform(rng, -0.25, 0.05), ky = uniform(rng, 0.05, 0.2);
    add_patch(p, pl, Eigen::Vector3d(kx, ky, 0.0), random_tilt(rng, 10.0 * kDeg), 0.025, 0.025,
              knee, params(rng, weight_N, knee, true));
    const int toes = uniform_int(rng, 1, 2);
    add_patch(p, pl, Eigen::Vector3d(kx - uniform(rng, 0.3, 0.4), ky, 0.0),
              Eigen::Matrix3d::Identity(), 0.01, 0.04, toes, params(rng, weight_N, toes, true));
  } else {
    add_feet(rng, p, pl, weight_N, coin(rng, 0.3));
    const int thigh = uniform_int(rng, 2, 4);
    const Eigen::Vector3d c(uniform(rng, -0.35, -0.15), uniform(rng, -0.15, 0.15),
                            uniform(rng, 0.4, 0.6));
    add_patch(p, pl, c, random_tilt(rng, 30.0 * kDeg) * yaw(uniform(rng, -0.5, 0.5)), 0.08, 0.04,
              thigh, params(rng, weight_N, thigh, true));
  }
}

inline void accelerations(std::mt19937& rng, BalanceProblem& p) {
  const int counts[] = {1, 4, 8};
  const int count = counts[uniform_int(rng, 0, 2)];
  p.com_accelerations_mps2.clear();
  if (count == 1) {
    const Eigen::Vector3d a =
        coin(rng, 0.5) ? Eigen::Vector3d::Zero()
                       : Eigen::Vector3d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5),
                                         uniform(rng, -0.5, 0.5));
    (void)p.com_accelerations_mps2.push_back(a);
    return;
  }
  const Eigen::Vector3d h(uniform(rng, 0.1, 0.5), uniform(rng, 0.1, 0.5), uniform(rng, 0.1, 0.5));
  int order[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  std::shuffle(order, order + 8, rng);
  for (int k = 0; k < count; ++k) {
    const int v = order[k];
    (void)p.com_accelerations_mps2.push_back(Eigen::Vector3d(
        (v & 1) ? h.x() : -h.x(), (v & 2) ? h.y() : -h.y(), (v & 4) ? h.z() : -h.z()));
  }
}

}  // namespace family_detail

inline FamilyStance make_family_stance(unsigned seed, int index) {
  using namespace family_detail;
  std::seed_seq seq{seed, static_cast<unsigned>(index)};
  std::mt19937 rng(seq);
  FamilyStance s;
  s.family = static_cast<Family>(index % kFamilyCount);
  BalanceProblem& p = s.problem;
  const int sides[] = {4, 6, 8, 16};
  p.friction_sides = sides[uniform_int(rng, 0, 3)];
  p.mass_kg = uniform(rng, 30.0, 80.0);
  const double weight = p.mass_kg * 9.81;
  Placement pl;
  pl.rounded = coin(rng, 0.5);
  const double side = coin(rng, 0.5) ? 1.0 : -1.0;
  switch (s.family) {
    case Family::kFlat:
      add_feet(rng, p, pl, weight, false);
      break;
    case Family::kStep:
      add_feet(rng, p, pl, weight, true);
      break;
    case Family::kTablePalm:
      add_feet(rng, p, pl, weight, coin(rng, 0.3));
      add_table_palm(rng, p, pl, weight, side);
      break;
    case Family::kBoxPush:
      add_feet(rng, p, pl, weight, coin(rng, 0.3));
      add_table_palm(rng, p, pl, weight, -side);
      add_box_palm(rng, p, pl, weight, side);
      break;
    case Family::kWallPalm:
      add_feet(rng, p, pl, weight, coin(rng, 0.3));
      add_wall_palm(rng, p, pl, weight);
      break;
    case Family::kKneeOrThigh:
      add_knee_or_thigh(rng, p, pl, weight);
      break;
  }
  accelerations(rng, p);
  default_com_box(p);
  return s;
}

}  // namespace balance::test
