#include "task_set.hpp"

namespace firmware::detail {

int find_contact(const wbc::ControllerInput& in, int frame) {
  for (int c = 0; c < in.contacts.size(); ++c)
    if (in.contacts[c].frame == frame) return c;
  return -1;
}

int find_force_task(const wbc::ControllerInput& in, int contact) {
  for (int i = 0; i < in.force_tasks.size(); ++i)
    if (in.force_tasks[i].contact == contact) return i;
  return -1;
}

int find_frame_task(const wbc::ControllerInput& in, int frame) {
  for (int i = 0; i < in.frame_tasks.size(); ++i)
    if (in.frame_tasks[i].frame == frame) return i;
  return -1;
}

void remove_force_task(wbc::ControllerInput& in, int contact) {
  const int i = find_force_task(in, contact);
  (void)in.force_tasks.erase(i);  // false when absent (i = -1)
}

void remove_contact(wbc::ControllerInput& in, int frame) {
  const int c = find_contact(in, frame);
  if (c < 0) return;
  remove_force_task(in, c);
  // The measured forces (a plain array, indexed as the contacts) move down with them.
  for (int k = c; k + 1 < in.contacts.size(); ++k)
    in.measured_forces_N[static_cast<std::size_t>(k)] =
        in.measured_forces_N[static_cast<std::size_t>(k + 1)];
  (void)in.contacts.erase(c);
  for (int i = 0; i < in.force_tasks.size(); ++i)
    if (in.force_tasks[i].contact > c) --in.force_tasks[i].contact;
}

void remove_frame_task(wbc::ControllerInput& in, int frame) {
  const int i = find_frame_task(in, frame);
  (void)in.frame_tasks.erase(i);  // false when absent (i = -1)
}

wbc::ContactConstraint contact_of(const wbc::Surface& s, double friction) {
  wbc::ContactConstraint c;
  c.frame = s.frame;
  for (int i = 0; i < s.points_m.size() && i < wbc::kMaxPointsPerContact; ++i)
    (void)c.points_m.push_back(s.points_m[i]);
  c.friction = friction;
  return c;
}

}  // namespace firmware::detail
