// libFuzzer target: the URDF reader (wbc/urdf_document) and the Model built from its document
// (wbc/urdf_loader) on arbitrary text. A crash, a sanitizer report or a broken property is a
// failure.
//
// Properties: a rejected file gives a status and a message; an accepted document is a tree
// (one root, every joint's links in range, each child's parent joint that joint) whose
// collision boxes have positive sizes, and its model is within the compiled capacities.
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
  wbc::UrdfDocument doc;
  const wbc::UrdfStatus read = wbc::read_urdf_string(xml.c_str(), doc, &error);
  if (read != wbc::UrdfStatus::kOk) {
    require(error.status == read);
    require(error.message[0] != '\0');
    return 0;
  }
  const int n_links = static_cast<int>(doc.links.size());
  require(doc.root_link >= 0 && doc.root_link < n_links);
  require(doc.links[static_cast<size_t>(doc.root_link)].parent_joint < 0);
  for (size_t j = 0; j < doc.joints.size(); ++j) {
    const wbc::UrdfJoint& joint = doc.joints[j];
    require(joint.parent_link >= 0 && joint.parent_link < n_links);
    require(joint.child_link >= 0 && joint.child_link < n_links);
    require(doc.links[static_cast<size_t>(joint.child_link)].parent_joint == static_cast<int>(j));
  }
  for (const wbc::UrdfLink& link : doc.links)
    for (const wbc::UrdfCollisionBox& box : link.collision_boxes)
      require(box.size_m.minCoeff() > 0.0);
  const wbc::UrdfStatus status = wbc::build_model(doc, *model, &error);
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
