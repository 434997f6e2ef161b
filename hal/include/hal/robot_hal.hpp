#pragma once
// The hardware abstraction the controller talks to (one interface, one backend per target, as
// ArduPilot's AP_HAL): the ODE simulation (sim/) and the SocketCAN CANopen master (hal/can) both
// implement it; the controller never knows which one runs it, and only firmware/ chooses
// (firmware/backend_factory.hpp).
//
// Lifecycle (ros2_control's): configure -> activate -> { read -> compute -> write ->
// wait_for_tick } -> deactivate / fault -> finalize. Every call returns a status; none throws
// or allocates after configure().
#include <cstdint>

#include "hal/types.hpp"

namespace hal {

class RobotHal {
 public:
  virtual ~RobotHal() = default;

  // Unconfigured -> Inactive. May allocate and parse: maps the joint and sensor names.
  [[nodiscard]] virtual HalStatus configure(const HalConfig& config) = 0;
  // Inactive -> Active: drives enabled; the command starts at the measured positions.
  [[nodiscard]] virtual HalStatus activate() = 0;
  // Active (or Inactive, for monitoring): the newest readings, never stale data as fresh.
  [[nodiscard]] virtual HalStatus read(Readings& readings) = 0;
  // Active: the next command (checked; a bad one is not applied and faults nothing).
  [[nodiscard]] virtual HalStatus write(const Commands& commands) = 0;
  // Until the absolute deadline in the backend's clock: the hardware sleeps
  // (clock_nanosleep, TIMER_ABSTIME), the simulation advances its physics to it (lock-step).
  [[nodiscard]] virtual HalStatus wait_for_tick(int64_t deadline_ns) = 0;
  // Active -> Inactive: hold the last command (the safe behaviour), stop accepting commands.
  [[nodiscard]] virtual HalStatus deactivate() = 0;
  // Fault -> Inactive once the cause is gone (re-activation is explicit).
  [[nodiscard]] virtual HalStatus clear_fault() = 0;
  // Any state -> Finalized.
  virtual void finalize() = 0;

  [[nodiscard]] virtual LifecycleState state() const = 0;
  [[nodiscard]] virtual Fault fault() const = 0;  // the first fault since the last clear
  [[nodiscard]] virtual int64_t now_ns() const = 0;
};

}  // namespace hal
