#pragma once
// What the control loop knows of its HAL backend: the hal::RobotHal it drives and two optional
// views that only some backends have. backend_factory.hpp (the hrp4-controller program's
// library, firmware_backend) builds the concrete ones; the loop never names them.
#include <cstdio>

#include "hal/robot_hal.hpp"
#include "wbc/model.hpp"

namespace firmware {

// The simulator's ground truth at this instant (the simulation backend only). It goes to the
// log and the summary, never into the control.
class GroundTruthObserver {
 public:
  [[nodiscard]] virtual double box_x_m() const = 0;
  [[nodiscard]] virtual wbc::Vector3 base_position_m() const = 0;  // base (BODY) origin, world
  // Sole frame origin of foot `side` (0 right, 1 left), world.
  [[nodiscard]] virtual wbc::Vector3 sole_position_m(int side) const = 0;

 protected:
  ~GroundTruthObserver() = default;
};

// Where on the robot's buses a HAL fault is (bus -1: not on a bus).
struct FaultLocation {
  int bus = -1;
  int node = 0;
};

// What a bus backend (the CAN master) tells beyond hal::Fault.
class BackendDiagnostics {
 public:
  [[nodiscard]] virtual FaultLocation fault_location() const = 0;
  // Why configure was refused (the step, bus, node, SDO abort code), appended to `out`.
  virtual void print_configure_error(std::FILE* out) const = 0;

 protected:
  ~BackendDiagnostics() = default;
};

struct BackendPorts {
  hal::RobotHal* hal = nullptr;
  const GroundTruthObserver* ground_truth = nullptr;  // nullptr: no ground truth (hardware, CAN)
  const BackendDiagnostics* diagnostics = nullptr;    // nullptr: hal::Fault says it all
  // The backend sleeps to each 5 ms deadline itself with --realtime (the CAN master's
  // real-time cycling); otherwise the loop paces itself to the wall clock.
  bool paces_itself = false;
};

}  // namespace firmware
