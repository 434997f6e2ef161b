#pragma once
// The closed-loop tests' setup, as hrp4-controller's main does it: the robot model, the backend
// of the config (backend_factory.hpp), the loop over it. `loop->` reaches the ControlLoop;
// world() and sim_hal() the simulation backend (test hooks and ground truth).
#include <memory>

#include "firmware/backend_factory.hpp"
#include "firmware/control_loop.hpp"

namespace firmware::test {

struct LoopUnderTest {
  std::unique_ptr<RobotModel> robot = std::make_unique<RobotModel>();
  BackendInstance backend;
  std::unique_ptr<ControlLoop> loop = std::make_unique<ControlLoop>();

  [[nodiscard]] LoopStatus configure(const LoopConfig& config) {
    LoopStatus st = load_robot_model(*robot);
    if (st == LoopStatus::kOk) st = make_backend(config, *robot, backend);
    if (st == LoopStatus::kOk) st = loop->configure(config, *robot, backend.ports());
    return st;
  }
  [[nodiscard]] LoopStatus run(const LoopConfig& config) {
    LoopStatus st = load_robot_model(*robot);
    if (st == LoopStatus::kOk) st = make_backend(config, *robot, backend);
    if (st == LoopStatus::kOk) st = loop->run(config, *robot, backend.ports());
    return st;
  }
  [[nodiscard]] const sim::PhysicsWorld& world() const { return backend.sim->world(); }
  [[nodiscard]] sim::SimRobotHal& sim_hal() { return backend.sim->hal(); }
  ControlLoop* operator->() { return loop.get(); }
  const ControlLoop* operator->() const { return loop.get(); }
};

}  // namespace firmware::test
