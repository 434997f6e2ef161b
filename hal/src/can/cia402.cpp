#include "hal/can/cia402.hpp"

namespace hal::can {

const char* to_string(Cia402State state) {
  switch (state) {
    case Cia402State::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case Cia402State::kSwitchOnDisabled:
      return "switch on disabled";
    case Cia402State::kReadyToSwitchOn:
      return "ready to switch on";
    case Cia402State::kSwitchedOn:
      return "switched on";
    case Cia402State::kOperationEnabled:
      return "operation enabled";
    case Cia402State::kQuickStopActive:
      return "quick stop active";
    case Cia402State::kFaultReactionActive:
      return "fault reaction active";
    case Cia402State::kFault:
      return "fault";
  }
  return "unknown";
}

const char* to_string(Cia402Command command) {
  switch (command) {
    case Cia402Command::kNone:
      return "none";
    case Cia402Command::kDisableVoltage:
      return "disable voltage";
    case Cia402Command::kQuickStop:
      return "quick stop";
    case Cia402Command::kShutdown:
      return "shutdown";
    case Cia402Command::kSwitchOn:
      return "switch on";
    case Cia402Command::kEnableOperation:
      return "enable operation";
    case Cia402Command::kFaultReset:
      return "fault reset";
  }
  return "unknown";
}

Cia402Command decode_controlword(uint16_t controlword, uint16_t previous_controlword) {
  if ((controlword & kCwFaultReset) != 0) {
    return (previous_controlword & kCwFaultReset) == 0 ? Cia402Command::kFaultReset
                                                       : Cia402Command::kNone;
  }
  if ((controlword & kCwEnableVoltage) == 0) return Cia402Command::kDisableVoltage;
  if ((controlword & kCwQuickStopInactive) == 0) return Cia402Command::kQuickStop;
  if ((controlword & kCwSwitchOn) == 0) return Cia402Command::kShutdown;
  if ((controlword & kCwEnableOperation) == 0) return Cia402Command::kSwitchOn;
  return Cia402Command::kEnableOperation;
}

uint16_t statusword_for(Cia402State state, const StatuswordFlags& flags) {
  uint16_t sw = 0;
  switch (state) {
    case Cia402State::kNotReadyToSwitchOn:
      sw = 0x0000;
      break;  // x0xx 0000
    case Cia402State::kSwitchOnDisabled:
      sw = 0x0040;
      break;  // x1xx 0000
    case Cia402State::kReadyToSwitchOn:
      sw = 0x0021;
      break;  // x01x 0001
    case Cia402State::kSwitchedOn:
      sw = 0x0023;
      break;  // x01x 0011
    case Cia402State::kOperationEnabled:
      sw = 0x0027;
      break;  // x01x 0111
    case Cia402State::kQuickStopActive:
      sw = 0x0007;
      break;  // x00x 0111
    case Cia402State::kFaultReactionActive:
      sw = 0x000F;
      break;  // x0xx 1111
    case Cia402State::kFault:
      sw = 0x0008;
      break;  // x0xx 1000
  }
  const auto set = [&sw](bool on, uint16_t bit) {
    if (on) sw = static_cast<uint16_t>(sw | bit);
  };
  set(flags.voltage_enabled, kSwVoltageEnabled);
  set(flags.warning, kSwWarning);
  set(flags.remote, kSwRemote);
  set(flags.target_reached, kSwTargetReached);
  set(flags.internal_limit_active, kSwInternalLimitActive);
  set(flags.follows_command, kSwFollowsCommand);
  set(flags.following_error, kSwFollowingError);
  return sw;
}

ProtocolStatus decode_statusword(uint16_t statusword, Cia402State& state) {
  // The standard's table: the states with quick stop "x" are matched on bits 6, 3..0, the
  // others also on bit 5.
  const uint16_t s4f = statusword & 0x004F;
  const uint16_t s6f = statusword & 0x006F;
  Cia402State decoded;
  if (s4f == 0x0000) {
    decoded = Cia402State::kNotReadyToSwitchOn;
  } else if (s4f == 0x0040) {
    decoded = Cia402State::kSwitchOnDisabled;
  } else if (s6f == 0x0021) {
    decoded = Cia402State::kReadyToSwitchOn;
  } else if (s6f == 0x0023) {
    decoded = Cia402State::kSwitchedOn;
  } else if (s6f == 0x0027) {
    decoded = Cia402State::kOperationEnabled;
  } else if (s6f == 0x0007) {
    decoded = Cia402State::kQuickStopActive;
  } else if (s4f == 0x000F) {
    decoded = Cia402State::kFaultReactionActive;
  } else if (s4f == 0x0008) {
    decoded = Cia402State::kFault;
  } else {
    return ProtocolStatus::kBadEnum;
  }
  state = decoded;
  return ProtocolStatus::kOk;
}

namespace {

Cia402Transition go(Cia402Drive& drive, Cia402State to, Cia402Transition t) {
  drive.state = to;
  return t;
}

}  // namespace

Cia402Transition apply_controlword(Cia402Drive& drive, uint16_t controlword) {
  using C = Cia402Command;
  using S = Cia402State;
  using T = Cia402Transition;
  const C command = decode_controlword(controlword, drive.previous_controlword);
  drive.previous_controlword = controlword;
  switch (drive.state) {
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
      return T::kNone;  // internal transitions only
    case S::kSwitchOnDisabled:
      if (command == C::kShutdown) return go(drive, S::kReadyToSwitchOn, T::kTransition2);
      return T::kNone;
    case S::kReadyToSwitchOn:
      switch (command) {
        case C::kSwitchOn:
          return go(drive, S::kSwitchedOn, T::kTransition3);
        case C::kEnableOperation:
          return go(drive, S::kOperationEnabled, T::kTransition3And4);
        case C::kDisableVoltage:
        case C::kQuickStop:
          return go(drive, S::kSwitchOnDisabled, T::kTransition7);
        default:
          return T::kNone;
      }
    case S::kSwitchedOn:
      switch (command) {
        case C::kEnableOperation:
          return go(drive, S::kOperationEnabled, T::kTransition4);
        case C::kShutdown:
          return go(drive, S::kReadyToSwitchOn, T::kTransition6);
        case C::kDisableVoltage:
        case C::kQuickStop:
          return go(drive, S::kSwitchOnDisabled, T::kTransition10);
        default:
          return T::kNone;
      }
    case S::kOperationEnabled:
      switch (command) {
        case C::kSwitchOn:
          return go(drive, S::kSwitchedOn, T::kTransition5);
        case C::kShutdown:
          return go(drive, S::kReadyToSwitchOn, T::kTransition8);
        case C::kDisableVoltage:
          return go(drive, S::kSwitchOnDisabled, T::kTransition9);
        case C::kQuickStop:
          return go(drive, S::kQuickStopActive, T::kTransition11);
        default:
          return T::kNone;
      }
    case S::kQuickStopActive:
      if (command == C::kDisableVoltage) {
        return go(drive, S::kSwitchOnDisabled, T::kTransition12);
      }
      if (command == C::kEnableOperation &&
          drive.quick_stop == QuickStopBehaviour::kStayInQuickStop) {
        return go(drive, S::kOperationEnabled, T::kTransition16);
      }
      return T::kNone;
    case S::kFault:
      if (command == C::kFaultReset) return go(drive, S::kSwitchOnDisabled, T::kTransition15);
      return T::kNone;
  }
  return T::kNone;
}

Cia402Transition on_initialisation_complete(Cia402Drive& drive) {
  if (drive.state != Cia402State::kNotReadyToSwitchOn) return Cia402Transition::kNone;
  return go(drive, Cia402State::kSwitchOnDisabled, Cia402Transition::kTransition1);
}

Cia402Transition on_fault(Cia402Drive& drive) {
  // Transition 13 is possible from every state except the fault states themselves.
  if (drive.state == Cia402State::kFaultReactionActive || drive.state == Cia402State::kFault) {
    return Cia402Transition::kNone;
  }
  return go(drive, Cia402State::kFaultReactionActive, Cia402Transition::kTransition13);
}

Cia402Transition on_fault_reaction_complete(Cia402Drive& drive) {
  if (drive.state != Cia402State::kFaultReactionActive) return Cia402Transition::kNone;
  return go(drive, Cia402State::kFault, Cia402Transition::kTransition14);
}

Cia402Transition on_quick_stop_complete(Cia402Drive& drive) {
  if (drive.state != Cia402State::kQuickStopActive ||
      drive.quick_stop != QuickStopBehaviour::kDisableWhenStopped) {
    return Cia402Transition::kNone;
  }
  return go(drive, Cia402State::kSwitchOnDisabled, Cia402Transition::kTransition12);
}

uint16_t controlword_towards_operation_enabled(Cia402State state, uint16_t previous_controlword,
                                               QuickStopBehaviour quick_stop) {
  switch (state) {
    case Cia402State::kNotReadyToSwitchOn:  // ignored until the drive is initialised
    case Cia402State::kSwitchOnDisabled:
      return kControlwordShutdown;
    case Cia402State::kReadyToSwitchOn:
      return kControlwordSwitchOn;
    case Cia402State::kSwitchedOn:
    case Cia402State::kOperationEnabled:
      return kControlwordEnableOperation;
    case Cia402State::kQuickStopActive:
      return quick_stop == QuickStopBehaviour::kStayInQuickStop ? kControlwordEnableOperation
                                                                : kControlwordDisableVoltage;
    case Cia402State::kFaultReactionActive:  // wait with bit 7 low, ready for the edge
      return kControlwordDisableVoltage;
    case Cia402State::kFault:
      return (previous_controlword & kCwFaultReset) != 0 ? kControlwordDisableVoltage
                                                         : kControlwordFaultReset;
  }
  return kControlwordDisableVoltage;
}

}  // namespace hal::can
