#pragma once
// Configuration of the CAN master (hal::can::CanRobotHal) beyond what the controller's
// HalConfig gives (joint names, sensor frames, period): the interfaces, lock-step or real-time
// cycling, bounded waits, heartbeat times and each drive's joint limits (the HAL depends on no
// robot model: the firmware copies them from the URDF). Plain data, no allocation.
#include <array>
#include <cstdint>
#include <string_view>

#include "hal/can/bus_layout.hpp"

namespace hal::can {

// One joint drive's limits in SI units, keyed by the layout's (controller / URDF) joint name.
struct CanJointSpec {
  std::string_view name;
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double velocity_max_radps = 0.0;
  double effort_max_Nm = 0.0;  // written to the drive as its rated torque (0x6076)
};

enum class CycleMode : uint8_t {
  // Simulation over the bus: each cycle waits (bounded) until every expected TPDO1 of the
  // cycle arrived; the master's clock is cycles x period (like the simulation's).
  kLockStep,
  // Hardware: each cycle sleeps to the absolute deadline (CLOCK_MONOTONIC), then drains.
  kRealTime,
};

struct CanMasterConfig {
  std::array<const char*, kBusCount> interfaces{"vcan0", "vcan1", "vcan2", "vcan3"};
  CycleMode mode = CycleMode::kLockStep;

  int64_t boot_timeout_ns = 2'000'000'000;      // all boot-up messages after the NMT reset
  int64_t sdo_timeout_ns = 200'000'000;         // one expedited SDO answer
  int64_t lockstep_timeout_ns = 2'000'000'000;  // lock-step: one cycle's feedback
  // Lock-step: after a wake-up that brought part of a cycle's feedback, sleep this long before
  // looking again, so that one receive call collects a node set's whole burst instead of
  // waking per frame (each system call costs ~80 us under User-Mode Linux). 0: no pause.
  int64_t lockstep_settle_ns = 300'000;
  // Real time: when wait_for_tick() is called after its deadline (the tick overran), the
  // feedback of the SYNC it sends cannot be there yet; it waits at most this long for it
  // (bounded like lock-step) instead of declaring every node lost, and returns kDeadlineMiss.
  int64_t realtime_overrun_wait_ns = 2'500'000;
  int64_t heartbeat_producer_ns = 100'000'000;  // the master's and the nodes' (0x1017)
  int64_t heartbeat_consumer_ns = 250'000'000;  // a node unheard for longer is lost
  int activation_max_cycles = 20;               // enable sequence bound

  // Feedback range checks (a value beyond is kOutOfRange): position within the joint's limits
  // +- the margin, |velocity| <= factor x the joint's velocity limit, |torque| <= this many per
  // mille of the rated torque.
  double position_margin_rad = 0.05;
  double velocity_feedback_factor = 2.0;
  int16_t torque_feedback_max_per_mille = 3000;
  // Written to every drive as its following error window (0x6065).
  double following_error_window_rad = 0.1;

  // Drives whose joint the controller does not name are still expected (and held at their
  // position from activation on), as the simulation keeps their servo targets. false: only the
  // named joints' drives are expected on the bus.
  bool expect_unnamed_drives = true;

  std::array<CanJointSpec, kLayoutJointCount> joints{};
  int joint_count = 0;

  // Appends a joint's limits; false when full.
  bool add_joint(const CanJointSpec& spec) {
    if (joint_count >= kLayoutJointCount) return false;
    joints[static_cast<std::size_t>(joint_count++)] = spec;
    return true;
  }
  // The spec for `name`, or nullptr.
  [[nodiscard]] const CanJointSpec* find_joint(std::string_view name) const {
    for (int i = 0; i < joint_count; ++i) {
      if (joints[static_cast<std::size_t>(i)].name == name) {
        return &joints[static_cast<std::size_t>(i)];
      }
    }
    return nullptr;
  }
};

}  // namespace hal::can
