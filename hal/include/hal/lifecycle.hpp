#pragma once
// The lifecycle state machine every backend embeds: it enforces the allowed transitions and
// keeps the first fault (later ones do not overwrite the cause).
#include "hal/types.hpp"

namespace hal {

class Lifecycle {
 public:
  [[nodiscard]] LifecycleState state() const { return state_; }
  [[nodiscard]] const Fault& fault() const { return fault_; }

  // Each returns kOk and moves, or kWrongState and stays (on_activated: kFault from Fault).
  [[nodiscard]] HalStatus on_configured();     // Unconfigured -> Inactive
  [[nodiscard]] HalStatus on_activated();      // Inactive -> Active
  [[nodiscard]] HalStatus on_deactivated();    // Active -> Inactive
  [[nodiscard]] HalStatus on_fault_cleared();  // Fault -> Inactive
  void on_finalized();                         // any -> Finalized
  // Any state but Unconfigured / Finalized -> Fault; the first fault is kept.
  void raise(const Fault& fault);

  // Guards for the cyclic calls.
  [[nodiscard]] HalStatus require_active() const;
  [[nodiscard]] HalStatus require_readable() const;  // Inactive or Active

 private:
  LifecycleState state_ = LifecycleState::kUnconfigured;
  Fault fault_;
};

}  // namespace hal
