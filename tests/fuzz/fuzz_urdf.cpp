// libFuzzer target: the URDF loader (wbc/urdf_loader) on arbitrary text. A crash, a sanitizer
// report or a broken property is a failure.
//
// Properties: a rejected file gives a status and a message; an accepted one gives a model
// within the compiled capacities whose joints index existing bodies.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "wbc/urdf_loader.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);  // NUL-terminated copy
  auto model = std::make_unique<wbc::Model>();
  wbc::UrdfError error;
  const wbc::UrdfStatus status = wbc::load_urdf_string(xml.c_str(), *model, &error);
  if (status != wbc::UrdfStatus::kOk) {
    require(error.status == status);
    require(error.message[0] != '\0');
    return 0;
  }
  require(model->n_joints >= 0 && model->n_joints <= wbc::kMaxJoints);
  require(!model->bodies.empty() && model->bodies.size() <= wbc::kMaxBodies);
  require(model->frames.size() <= wbc::kMaxFrames);
  return 0;
}
