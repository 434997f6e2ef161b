#pragma once
// Exact geometric predicates of the 3D hull (not a public header): the orientation of a point
// against a triangle with Shewchuk's adaptive expansion arithmetic behind a static filter, and
// a triangle's unit normal that stays accurate for slivers.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace balance::hull_detail {

using Vec3 = Eigen::Vector3d;

constexpr double kUnitRoundoff = 1.1102230246251565e-16;  // 2^-53
// Shewchuk's orient3d error bound A is (7 + 56 u) u; a little slack costs nothing.
constexpr double kOrientBound = (8.0 + 64.0 * kUnitRoundoff) * kUnitRoundoff;

// Exact cross product components of (b - a) x (c - a), as expansions (non-overlapping
// components in increasing magnitude).
struct ExactCross {
  double c[3][16];
  int n[3];
};

void exact_cross(const Vec3& a, const Vec3& b, const Vec3& c, ExactCross& out);
// The rounded sum of an expansion's components.
double expansion_estimate(const double* e, int n);
// The exact sign-carrying value of orient() below, for the cases its filter cannot decide.
double orient_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

// Sign of ((b - a) x (c - a)) . (p - a): > 0 if p is above the counter-clockwise triangle abc.
inline double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
  const double vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
  const double wx = p.x() - a.x(), wy = p.y() - a.y(), wz = p.z() - a.z();
  const double uyvz = uy * vz, uzvy = uz * vy;
  const double uzvx = uz * vx, uxvz = ux * vz;
  const double uxvy = ux * vy, uyvx = uy * vx;
  const double det = wx * (uyvz - uzvy) + wy * (uzvx - uxvz) + wz * (uxvy - uyvx);
  const double permanent = std::abs(wx) * (std::abs(uyvz) + std::abs(uzvy)) +
                           std::abs(wy) * (std::abs(uzvx) + std::abs(uxvz)) +
                           std::abs(wz) * (std::abs(uxvy) + std::abs(uyvx));
  const double bound = kOrientBound * permanent;
  if (det > bound || -det > bound) return det;
  return orient_exact(a, b, c, p);
}

// Unit normal of the counter-clockwise triangle abc: cross product of the two shortest edges
// (they meet at the vertex opposite the longest edge), recomputed exactly for thin triangles
// where the rounded cross product would lose its direction. Returns false if it vanishes.
bool triangle_normal(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec3* normal, Vec3* base);

}  // namespace balance::hull_detail
