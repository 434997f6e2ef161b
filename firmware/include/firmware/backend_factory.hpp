#pragma once
// The HAL backends hrp4-controller runs on, built from the LoopConfig (firmware_backend: the
// only firmware library that names a concrete backend; the loop sees BackendPorts):
//  * SimBackend: the ODE simulation in this process: the scene of the scenario (robot in
//    half-sitting, table, box of the scenario's mass), sim::SimRobotHal over it, and the
//    simulator's ground truth (GroundTruthObserver);
//  * CanBackend: the SocketCAN CANopen / CiA 402 master of hal/can on four buses (a robot, or
//    hrp4-joint-emulator with the simulation behind it), lock-step with the emulator unless
//    --realtime; the drives get the model's joint limits at configuration (SDO). It tells a
//    fault's bus and node and why configure failed (BackendDiagnostics).
// Configure time only (allocates).
#include <array>
#include <memory>
#include <string>

#include "firmware/backend.hpp"
#include "firmware/loop_config.hpp"
#include "firmware/robot_model.hpp"
#include "hal/can/can_robot_hal.hpp"
#include "sim/physics_world.hpp"
#include "sim/sim_robot_hal.hpp"
#include "wbc/model.hpp"

namespace firmware {

class SimBackend final : public GroundTruthObserver {
 public:
  // The robot's URDF (the project's reader), its frames, half-sitting and scene from its config.
  [[nodiscard]] LoopStatus create(const LoopConfig& config, const RobotModel& robot);
  [[nodiscard]] sim::PhysicsWorld& world() { return *world_; }
  [[nodiscard]] const sim::PhysicsWorld& world() const { return *world_; }
  // Test hooks (sensor-fault injection) and direct reads.
  [[nodiscard]] sim::SimRobotHal& hal() { return *hal_; }
  [[nodiscard]] BackendPorts ports();

  [[nodiscard]] double box_x_m() const override;
  [[nodiscard]] wbc::Vector3 base_position_m() const override;
  [[nodiscard]] wbc::Vector3 sole_position_m(int side) const override;

 private:
  std::unique_ptr<sim::PhysicsWorld> world_;
  std::unique_ptr<sim::SimRobotHal> hal_;
  std::array<int, 2> sole_frames_{-1, -1};  // world frames of the soles, right first
};

class CanBackend final : public BackendDiagnostics {
 public:
  [[nodiscard]] LoopStatus create(const LoopConfig& config, const wbc::Model& model);
  [[nodiscard]] hal::can::CanRobotHal& hal() { return *hal_; }
  [[nodiscard]] BackendPorts ports();

  [[nodiscard]] FaultLocation fault_location() const override;
  void print_configure_error(std::FILE* out) const override;

 private:
  std::array<std::string, 4> interfaces_;  // the master keeps pointers to these
  std::unique_ptr<hal::can::CanRobotHal> hal_;
};

// The backend of config.backend (exactly one of sim / can is set).
struct BackendInstance {
  std::unique_ptr<SimBackend> sim;
  std::unique_ptr<CanBackend> can;
  [[nodiscard]] BackendPorts ports();
};

// The CAN backend's bus layout (hal/can/bus_layout.hpp) is HRP-4's: true when the model's
// joints are exactly its drives (the bundled HRP-4; not JVRC-1).
[[nodiscard]] bool can_backend_supports(const wbc::Model& model);

// kOk, kSimError (the scene could not be built; the reason on stderr), kModelError (the model
// does not fit the backend: can_backend_supports for CAN).
[[nodiscard]] LoopStatus make_backend(const LoopConfig& config, const RobotModel& robot,
                                      BackendInstance& out);

}  // namespace firmware
