// The lifecycle every backend embeds, checked exhaustively against the transition table of
// robot_hal.hpp (written out here independently), and the command checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal/lifecycle.hpp"

namespace hal {
namespace {

enum class Event { kConfigure, kActivate, kDeactivate, kClearFault, kFault, kFinalize };
constexpr Event kEvents[] = {Event::kConfigure,  Event::kActivate, Event::kDeactivate,
                             Event::kClearFault, Event::kFault,    Event::kFinalize};
constexpr LifecycleState kStates[] = {LifecycleState::kUnconfigured, LifecycleState::kInactive,
                                      LifecycleState::kActive, LifecycleState::kFault,
                                      LifecycleState::kFinalized};

// The table: the state after `e` from `s` (unchanged when the event is refused).
LifecycleState expected(LifecycleState s, Event e) {
  using S = LifecycleState;
  switch (e) {
    case Event::kConfigure:
      return s == S::kUnconfigured ? S::kInactive : s;
    case Event::kActivate:
      return s == S::kInactive ? S::kActive : s;
    case Event::kDeactivate:
      return s == S::kActive ? S::kInactive : s;
    case Event::kClearFault:
      return s == S::kFault ? S::kInactive : s;
    case Event::kFault:
      return (s == S::kUnconfigured || s == S::kFinalized) ? s : S::kFault;
    case Event::kFinalize:
      return S::kFinalized;
  }
  return s;
}

// Drives a fresh lifecycle into `target` through allowed transitions.
Lifecycle reach(LifecycleState target) {
  Lifecycle l;
  if (target == LifecycleState::kUnconfigured) return l;
  if (target == LifecycleState::kFinalized) {
    l.on_finalized();
    return l;
  }
  EXPECT_EQ(l.on_configured(), HalStatus::kOk);
  if (target == LifecycleState::kActive) {
    EXPECT_EQ(l.on_activated(), HalStatus::kOk);
  }
  if (target == LifecycleState::kFault)
    l.raise(Fault{Device::kBackend, 0, FaultReason::kPhysicsError, 1, 0});
  EXPECT_EQ(l.state(), target);
  return l;
}

TEST(HalLifecycle, EveryEventFromEveryStateFollowsTheTable) {
  for (const LifecycleState s : kStates) {
    for (const Event e : kEvents) {
      Lifecycle l = reach(s);
      HalStatus st = HalStatus::kOk;
      switch (e) {
        case Event::kConfigure:
          st = l.on_configured();
          break;
        case Event::kActivate:
          st = l.on_activated();
          break;
        case Event::kDeactivate:
          st = l.on_deactivated();
          break;
        case Event::kClearFault:
          st = l.on_fault_cleared();
          break;
        case Event::kFault:
          l.raise(Fault{Device::kJoint, 3, FaultReason::kDriveFault, 7, 0});
          break;
        case Event::kFinalize:
          l.on_finalized();
          break;
      }
      EXPECT_EQ(l.state(), expected(s, e)) << to_string(s) << " event " << static_cast<int>(e);
      const bool moved = l.state() != s || e == Event::kFault || e == Event::kFinalize;
      if (e != Event::kFault && e != Event::kFinalize) {
        EXPECT_EQ(st == HalStatus::kOk, moved);
      }
    }
  }
}

TEST(HalLifecycle, TheFirstFaultIsKeptUntilCleared) {
  Lifecycle l = reach(LifecycleState::kActive);
  l.raise(Fault{Device::kJoint, 4, FaultReason::kHeartbeatLost, 100, 0});
  l.raise(Fault{Device::kBus, 0, FaultReason::kBusOff, 200, 0});
  EXPECT_EQ(l.fault().device, Device::kJoint);
  EXPECT_EQ(l.fault().index, 4);
  EXPECT_EQ(l.fault().reason, FaultReason::kHeartbeatLost);
  EXPECT_EQ(l.require_active(), HalStatus::kFault);
  EXPECT_EQ(l.require_readable(), HalStatus::kFault);
  EXPECT_EQ(l.on_activated(), HalStatus::kFault);
  EXPECT_EQ(l.on_fault_cleared(), HalStatus::kOk);
  EXPECT_EQ(l.fault().reason, FaultReason::kNone);
  EXPECT_EQ(l.require_readable(), HalStatus::kOk);
  EXPECT_EQ(l.require_active(), HalStatus::kWrongState);  // re-activation is explicit
  EXPECT_EQ(l.on_activated(), HalStatus::kOk);
}

TEST(HalCommands, SizeFiniteAndLimitsAreChecked) {
  Commands c;
  c.count = 3;
  const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
  EXPECT_EQ(check_commands(c, 3, lo, hi), HalStatus::kOk);
  EXPECT_EQ(check_commands(c, 4, lo, hi), HalStatus::kBadCommand);  // size
  c.position_rad[1] = 1.5;
  EXPECT_EQ(check_commands(c, 3, lo, hi), HalStatus::kBadCommand);  // above the limit
  EXPECT_EQ(check_commands(c, 3, nullptr, nullptr), HalStatus::kOk);
  c.position_rad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_commands(c, 3, nullptr, nullptr), HalStatus::kBadCommand);
  c.position_rad[1] = 0.0;
  c.velocity_radps[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_commands(c, 3, lo, hi), HalStatus::kOk);  // feed-forward unused
  c.use_velocity_feedforward = true;
  EXPECT_EQ(check_commands(c, 3, lo, hi), HalStatus::kBadCommand);
}

TEST(HalStrings, EveryEnumeratorHasAName) {
  for (int i = 0; i <= static_cast<int>(FaultReason::kPhysicsError); ++i)
    EXPECT_STRNE(to_string(static_cast<FaultReason>(i)), "unknown");
  for (int i = 0; i <= static_cast<int>(HalStatus::kDeadlineMiss); ++i)
    EXPECT_STRNE(to_string(static_cast<HalStatus>(i)), "unknown");
  for (int i = 0; i <= static_cast<int>(Device::kBackend); ++i)
    EXPECT_STRNE(to_string(static_cast<Device>(i)), "unknown");
  for (const LifecycleState s : kStates) EXPECT_STRNE(to_string(s), "unknown");
}

}  // namespace
}  // namespace hal
