#include "wbc/model.hpp"

#include <cstddef>

namespace wbc {

bool Name::assign(const char* s) {
  text.fill('\0');
  if (s == nullptr) return true;
  std::size_t n = 0;
  while (s[n] != '\0') {
    // Keep one byte for the terminating zero.
    if (n + 1 >= text.size()) {
      text.fill('\0');
      return false;
    }
    ++n;
  }
  for (std::size_t i = 0; i < n; ++i) text[i] = s[i];
  return true;
}

bool Name::equals(const char* s) const {
  if (s == nullptr) return text[0] == '\0';
  std::size_t i = 0;
  for (; i < text.size(); ++i) {
    if (text[i] != s[i]) return false;
    if (s[i] == '\0') return true;
  }
  // `text` is always zero-terminated, so the loop returns before this.
  return false;
}

int Model::find_joint(const char* name) const {
  for (int j = 0; j < n_joints; ++j) {
    if (joint_names[static_cast<std::size_t>(j)].equals(name)) return j;
  }
  return -1;
}

int Model::find_frame(const char* name) const {
  for (int i = 0; i < frames.size(); ++i) {
    if (frames[i].name.equals(name)) return i;
  }
  return -1;
}

int Model::find_body(const char* name) const {
  for (int i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name.equals(name)) return i;
  }
  return -1;
}

Configuration neutral_configuration(const Model& model) {
  Configuration c;
  c.base_position_m.setZero();
  c.base_orientation.setIdentity();
  c.joint_positions.setZero(model.n_joints);
  return c;
}

int add_frame(Model& model, const char* name, int body, const Isometry3& body_to_frame) {
  if (body < 0 || body >= model.bodies.size()) return -1;
  if (name == nullptr || name[0] == '\0') return -1;
  if (model.find_frame(name) >= 0) return -1;
  Frame f;
  if (!f.name.assign(name)) return -1;
  f.body = body;
  f.body_to_frame = body_to_frame;
  if (!model.frames.push_back(f)) return -1;
  return model.frames.size() - 1;
}

}  // namespace wbc
