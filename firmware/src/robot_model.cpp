#include "firmware/robot_model.hpp"

#include <cstdio>

namespace firmware {

LoopStatus load_robot_model(RobotModel& robot, const std::string& dir) {
  const std::string folder = dir.empty() ? hrp4::default_robot_dir() : hrp4::find_robot_dir(dir);
  hrp4::RobotError error;
  if (hrp4::load_robot(folder.c_str(), robot.config, robot.model, robot.surfaces, &error) !=
      hrp4::RobotStatus::kOk) {
    std::fprintf(stderr, "robot %s: %s\n", folder.c_str(), error.message);
    return LoopStatus::kModelError;
  }
  return LoopStatus::kOk;
}

void apply_robot_scene(const RobotModel& robot, ScenarioSettings& settings) {
  const hrp4::SceneLayout& s = robot.config.scene;
  settings.table_height_m = s.table_height_m;
  settings.right_x_m = s.right_palm_x_m;
  settings.right_y_m = s.right_palm_y_m;
  settings.box_side_x_m = s.box_side_x_m;
  settings.box_y_m = s.box_y_m;
  settings.box_z_m = s.box_z_m;
  if (s.palm_approach_offset_m > 0.0) settings.approach_offset_m = s.palm_approach_offset_m;
}

}  // namespace firmware
