#pragma once
// The paper's experiment stances for an HRP-4-class robot (39 kg): two feet (8 points), plus
// the right hand on a 70 cm table 40 cm ahead and 30 cm right (13 points), plus the left hand
// on the side of a box at 85 cm, 40 cm ahead, 30 cm left, pushing along +x (17 points).
#include <Eigen/Core>

#include "balance/problem.hpp"

namespace balance::stances {

enum class Stance { kTwoFeet, kFeetAndTable, kFeetTableAndBox };

// Accelerations: the 8 vertices of +-0.4 (x), +-0.3 (y), +-0.3 (z) m/s^2, or only zero.
inline BalanceProblem hrp4_stance(Stance stance, bool robust) {
  BalanceProblem p;
  p.mass_kg = 39.0;
  p.gravity_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  p.friction_sides = 8;
  set_com_box(p, Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(1.0, 1.0, 2.0));
  // HRP-4 sole: about 0.225 m x 0.125 m, feet 0.19 m apart.
  const double hx = 0.1125, hy = 0.0625;
  for (const double y : {0.095, -0.095}) {
    const Eigen::Vector3d corners[4] = {
        {hx, y + hy, 0.0}, {-hx, y + hy, 0.0}, {-hx, y - hy, 0.0}, {hx, y - hy, 0.0}};
    (void)add_surface_contact(p, corners, 4, Eigen::Vector3d::UnitZ(), 0.7, 0.0, 400.0);
  }
  if (stance != Stance::kTwoFeet) {
    // Right palm on the table: a 6 cm x 4 cm rectangle and its centre.
    const Eigen::Vector3d c(0.40, -0.30, 0.70);
    const Eigen::Vector3d pts[5] = {
        c + Eigen::Vector3d(0.03, 0.02, 0), c + Eigen::Vector3d(-0.03, 0.02, 0),
        c + Eigen::Vector3d(-0.03, -0.02, 0), c + Eigen::Vector3d(0.03, -0.02, 0), c};
    (void)add_surface_contact(p, pts, 5, Eigen::Vector3d::UnitZ(), 0.5, 0.0, 100.0);
  }
  if (stance == Stance::kFeetTableAndBox) {
    // Left palm on the box side (normal -x: the box pushes back on the hand).
    const Eigen::Vector3d c(0.40, 0.30, 0.85);
    const Eigen::Vector3d pts[4] = {
        c + Eigen::Vector3d(0, 0.03, 0.02), c + Eigen::Vector3d(0, -0.03, 0.02),
        c + Eigen::Vector3d(0, -0.03, -0.02), c + Eigen::Vector3d(0, 0.03, -0.02)};
    (void)add_surface_contact(p, pts, 4, -Eigen::Vector3d::UnitX(), 0.5, 0.0, 100.0);
  }
  if (robust) {
    for (int k = 0; k < 8; ++k)
      (void)p.com_accelerations_mps2.push_back(
          Eigen::Vector3d((k & 1) ? -0.4 : 0.4, (k & 2) ? -0.3 : 0.3, (k & 4) ? -0.3 : 0.3));
  } else {
    (void)p.com_accelerations_mps2.push_back(Eigen::Vector3d::Zero());
  }
  return p;
}

}  // namespace balance::stances
