#pragma once
// The robot the controller runs: its model, contact surfaces and robot config (frames, posture,
// scene), loaded once at configure time from a robot folder (hrp4/robot_config.hpp; the bundled
// HRP-4 by default) and shared by the backend factory and the loop.
#include <string>

#include "firmware/loop_config.hpp"
#include "hrp4/robot_config.hpp"
#include "wbc/model.hpp"
#include "wbc/surfaces.hpp"

namespace firmware {

struct RobotModel {
  wbc::Model model;
  wbc::SurfaceSet surfaces;
  hrp4::RobotConfig config;
};

// kOk, or kModelError when the folder does not load (the reason on stderr). `dir`: a robot
// folder, found as given, else under the data directory (hrp4/data_dir.hpp: "models/jvrc1" or
// "jvrc1"); empty: the bundled HRP-4.
[[nodiscard]] LoopStatus load_robot_model(RobotModel& robot, const std::string& dir = {});

// The scenario's scene placement for this robot (its config's <scene>: table height, right palm
// target, box side) into `settings`, over the scenario file's values (the robot file wins for
// the scene geometry; the rest of the file's settings are kept).
void apply_robot_scene(const RobotModel& robot, ScenarioSettings& settings);

}  // namespace firmware
