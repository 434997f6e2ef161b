#pragma once
// The robot the controller runs: the HRP-4 model and its contact surfaces (hrp4::load_hrp4),
// loaded once at configure time and shared by the backend factory and the loop.
#include "firmware/loop_config.hpp"
#include "wbc/model.hpp"
#include "wbc/surfaces.hpp"

namespace firmware {

struct RobotModel {
  wbc::Model model;
  wbc::SurfaceSet surfaces;
};

// kOk, or kModelError when the description does not load.
[[nodiscard]] LoopStatus load_robot_model(RobotModel& robot);

}  // namespace firmware
