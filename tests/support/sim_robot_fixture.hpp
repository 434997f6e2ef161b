#pragma once
// Test helper: the simulator's robot (sim::RobotDescription) read once from a URDF with the
// project's reader (firmware/sim_robot_description.hpp), as the programs do.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "firmware/sim_robot_description.hpp"

namespace test_support {

inline const sim::RobotDescription& sim_robot(const char* urdf_path) {
  static std::map<std::string, sim::RobotDescription> cache;
  auto it = cache.find(urdf_path);
  if (it == cache.end()) {
    sim::RobotDescription robot;
    wbc::UrdfError error;
    if (firmware::read_sim_robot(urdf_path, robot, &error) != wbc::UrdfStatus::kOk) {
      std::fprintf(stderr, "cannot read %s: %s\n", urdf_path, error.message);
      std::abort();
    }
    it = cache.emplace(urdf_path, std::move(robot)).first;
  }
  return it->second;
}

}  // namespace test_support
