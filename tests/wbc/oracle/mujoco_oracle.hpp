#pragma once
// URDF -> MJCF conversion (test-side, independent of our loader) and a MuJoCo model owner.
#include <mujoco/mujoco.h>

#include <string>

#include "urdf_tree.hpp"

namespace oracle {

// Nested bodies following the joint origins, a free joint on the root, hinge / slide joints,
// fixed joints as joint-less nested bodies, inertials from the URDF (no geoms), gravity
// -9.81 z, no armature / damping / friction loss.
std::string urdf_to_mjcf(const UrdfTree& tree);

class MujocoModel {
 public:
  // Throws std::runtime_error with MuJoCo's message when the model does not compile.
  explicit MujocoModel(const std::string& mjcf);
  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

// Routes MuJoCo errors to exceptions (its default handler exits the process).
void install_mujoco_handlers();

}  // namespace oracle
