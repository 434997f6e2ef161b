#pragma once
// The bridge from the controller's contacts to balance/: the balance problem (point contacts
// with normals, friction and normal-force bounds) of the current contact set, placed by the
// current kinematics. The firmware submits it to the balance worker; the controller consumes
// the worker's newest region. No allocation.
#include "balance/problem.hpp"
#include "wbc/controller.hpp"

namespace wbc {

struct BalanceProblemSettings {
  int friction_sides = 8;
  // CoM bounds of the region (an axis-aligned box, world frame).
  Vector3 com_lower_m = Vector3(-2.0, -2.0, 0.0);
  Vector3 com_upper_m = Vector3(2.0, 2.0, 2.0);
};

// Fills `problem` from `contacts` (after forward_kinematics on `data`): every polygon corner
// becomes a point contact with the surface normal, the contact's friction, and the contact's
// normal-force bounds shared equally among its corners. The acceleration set is left as the
// caller set it (zero acceleration if empty). False when the contact set is empty, a frame is
// unknown or the capacity of balance/ is exceeded.
[[nodiscard]] bool make_balance_problem(const Model& model, const Data& data,
                                        const ContactConstraint* contacts, int contact_count,
                                        const BalanceProblemSettings& settings,
                                        balance::BalanceProblem& problem);

}  // namespace wbc
