#include "wbc/balance_problem.hpp"

#include <cmath>

namespace wbc {

bool make_balance_problem(const Model& model, const Data& data, const ContactConstraint* contacts,
                          int contact_count, const BalanceProblemSettings& settings,
                          balance::BalanceProblem& problem) {
  problem.contacts.clear();
  problem.mass_kg = model.total_mass_kg;
  problem.gravity_mps2 = model.gravity_mps2;
  problem.friction_sides = settings.friction_sides;
  balance::set_com_box(problem, settings.com_lower_m, settings.com_upper_m);
  if (problem.com_accelerations_mps2.size() == 0)
    (void)problem.com_accelerations_mps2.push_back(Eigen::Vector3d::Zero());
  if (contacts == nullptr || contact_count <= 0) return false;
  for (int c = 0; c < contact_count; ++c) {
    const ContactConstraint& k = contacts[c];
    if (k.frame < 0 || k.frame >= model.frames.size() || k.points_m.size() == 0) return false;
    const Isometry3 pose = frame_placement(model, data, k.frame);
    Eigen::Vector3d corners[kMaxPointsPerContact];
    for (int i = 0; i < k.points_m.size(); ++i)
      corners[i] = pose * Eigen::Vector3d(k.points_m[i].x(), k.points_m[i].y(), 0.0);
    const double share = 1.0 / k.points_m.size();
    const double fmax =
        std::isfinite(k.max_normal_force_N) ? k.max_normal_force_N * share : balance::kInfinity;
    if (!balance::add_surface_contact(problem, corners, k.points_m.size(), pose.linear().col(2),
                                      k.friction, k.min_normal_force_N * share, fmax))
      return false;
  }
  return true;
}

}  // namespace wbc
