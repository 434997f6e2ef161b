#pragma once
// Shared by the CAN master's tests (host unit and vcan): a master configuration with the same
// test limits for every layout joint, and the controller's configuration in a chosen order.
#include <string_view>

#include "hal/can/bus_layout.hpp"
#include "hal/can/can_master_config.hpp"
#include "hal/types.hpp"

namespace can_master_test {

// Not HRP-4's limits: round test values, the same for every joint.
inline constexpr double kLower_rad = -1.0;
inline constexpr double kUpper_rad = 1.3;
inline constexpr double kVelocityMax_radps = 5.0;
inline constexpr double kEffort_Nm = 50.0;

inline hal::can::CanMasterConfig master_config() {
  hal::can::CanMasterConfig c;
  for (const hal::can::NodeEntry& e : hal::can::bus_layout()) {
    if (e.kind != hal::can::NodeKind::kDrive) continue;
    (void)c.add_joint({e.name, kLower_rad, kUpper_rad, kVelocityMax_radps, kEffort_Nm});
  }
  return c;
}

// Every layout joint, in reverse layout order (so the controller's order is not the bus's),
// the four FT sensors and the IMU fitted. `names` must outlive the config.
inline hal::HalConfig hal_config_all_joints_reversed() {
  hal::HalConfig c;
  int n = 0;
  const auto layout = hal::can::bus_layout();
  for (auto it = layout.rbegin(); it != layout.rend(); ++it) {
    if (it->kind != hal::can::NodeKind::kDrive) continue;
    // The layout's names are string literals: NUL-terminated.
    c.joint_names[static_cast<std::size_t>(n++)] = it->name.data();
  }
  c.joint_count = n;
  c.force_sensor_frames = {"r_ankle_ft", "l_ankle_ft", "r_wrist_ft", "l_wrist_ft"};
  c.imu_frame = "imu";
  c.period_ns = 5'000'000;
  return c;
}

}  // namespace can_master_test
