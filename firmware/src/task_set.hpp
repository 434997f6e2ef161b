#pragma once
// Edits of the controller's task set (wbc::ControllerInput) that the scenario makes: find and
// remove a contact (with its force task, the other force tasks renumbered), a force task, a
// frame task; a contact constraint from a surface. Private to the scenario's sources.
#include "wbc/controller.hpp"
#include "wbc/surfaces.hpp"

namespace firmware::detail {

// Index of the contact / force task / frame task, -1 when absent.
[[nodiscard]] int find_contact(const wbc::ControllerInput& in, int frame);
[[nodiscard]] int find_force_task(const wbc::ControllerInput& in, int contact);
[[nodiscard]] int find_frame_task(const wbc::ControllerInput& in, int frame);

void remove_force_task(wbc::ControllerInput& in, int contact);
// Removes the contact of `frame` and its force task; later contacts move down one place.
void remove_contact(wbc::ControllerInput& in, int frame);
void remove_frame_task(wbc::ControllerInput& in, int frame);

// A contact on surface `s` (its points, all axes constrained) with friction `friction`.
[[nodiscard]] wbc::ContactConstraint contact_of(const wbc::Surface& s, double friction);

}  // namespace firmware::detail
