#pragma once
// URDF loader (configure time only; may allocate). Builds the fixed-capacity Model from the
// document of the project's one URDF reader (wbc/urdf_document.hpp): the root link is the
// floating base, revolute/continuous/prismatic joints become bodies in file order of the joints
// (the joint index is the order of the movable joints in the file), fixed joints are merged into
// their parent body (their links stay as frames). Geometry (visual / collision, meshes) plays no
// part in the Model.
#include "wbc/model.hpp"
#include "wbc/urdf_document.hpp"

namespace wbc {

// The Model of a document read by read_urdf_*. The caller's model is written only on success.
[[nodiscard]] UrdfStatus build_model(const UrdfDocument& document, Model& model,
                                     UrdfError* error = nullptr);

// read_urdf_* then build_model.
[[nodiscard]] UrdfStatus load_urdf_file(const char* path, Model& model, UrdfError* error = nullptr);
[[nodiscard]] UrdfStatus load_urdf_string(const char* xml, Model& model,
                                          UrdfError* error = nullptr);

}  // namespace wbc
