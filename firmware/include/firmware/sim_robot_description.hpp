#pragma once
// The simulator's robot (sim::RobotDescription) from the project's one URDF reader
// (wbc/urdf_document.hpp): the program level joins the two, since sim/ reads no file and
// depends on nothing of wbc/. Configure time only (allocates).
#include "sim/robot_description.hpp"
#include "wbc/urdf_document.hpp"

namespace firmware {

// A field-by-field copy: links and joints in file order, inertials with their origin, collision
// boxes, the <limit> attributes as written.
[[nodiscard]] sim::RobotDescription to_sim_robot(const wbc::UrdfDocument& document);

// read_urdf_file, then to_sim_robot; `out` is written only on success.
[[nodiscard]] wbc::UrdfStatus read_sim_robot(const char* urdf_path, sim::RobotDescription& out,
                                             wbc::UrdfError* error = nullptr);

}  // namespace firmware
