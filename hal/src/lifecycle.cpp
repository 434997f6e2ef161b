#include "hal/lifecycle.hpp"

namespace hal {

HalStatus Lifecycle::on_configured() {
  if (state_ != LifecycleState::kUnconfigured) return HalStatus::kWrongState;
  state_ = LifecycleState::kInactive;
  return HalStatus::kOk;
}

HalStatus Lifecycle::on_activated() {
  if (state_ == LifecycleState::kFault) return HalStatus::kFault;
  if (state_ != LifecycleState::kInactive) return HalStatus::kWrongState;
  state_ = LifecycleState::kActive;
  return HalStatus::kOk;
}

HalStatus Lifecycle::on_deactivated() {
  if (state_ != LifecycleState::kActive) return HalStatus::kWrongState;
  state_ = LifecycleState::kInactive;
  return HalStatus::kOk;
}

HalStatus Lifecycle::on_fault_cleared() {
  if (state_ != LifecycleState::kFault) return HalStatus::kWrongState;
  state_ = LifecycleState::kInactive;
  fault_ = Fault{};
  return HalStatus::kOk;
}

void Lifecycle::on_finalized() { state_ = LifecycleState::kFinalized; }

void Lifecycle::raise(const Fault& fault) {
  if (state_ == LifecycleState::kUnconfigured || state_ == LifecycleState::kFinalized) return;
  if (state_ != LifecycleState::kFault) fault_ = fault;  // keep the first cause
  state_ = LifecycleState::kFault;
}

HalStatus Lifecycle::require_active() const {
  if (state_ == LifecycleState::kFault) return HalStatus::kFault;
  return state_ == LifecycleState::kActive ? HalStatus::kOk : HalStatus::kWrongState;
}

HalStatus Lifecycle::require_readable() const {
  if (state_ == LifecycleState::kFault) return HalStatus::kFault;
  return state_ == LifecycleState::kActive || state_ == LifecycleState::kInactive
             ? HalStatus::kOk
             : HalStatus::kWrongState;
}

}  // namespace hal
