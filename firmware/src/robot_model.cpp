#include "firmware/robot_model.hpp"

#include "hrp4/hrp4.hpp"

namespace firmware {

LoopStatus load_robot_model(RobotModel& robot) {
  return hrp4::load_hrp4(robot.model, robot.surfaces) == hrp4::LoadStatus::kOk
             ? LoopStatus::kOk
             : LoopStatus::kModelError;
}

}  // namespace firmware
