#pragma once
// The CiA 402 (IEC 61800-7-201) drive state machine, pure functions: the drive side applies a
// controlword (0x6040) to its state and reports a statusword (0x6041); the master side decodes
// a statusword and chooses the next controlword. Transition numbers are the standard's.
#include <cstdint>

#include "hal/can/protocol_status.hpp"

namespace hal::can {

enum class Cia402State : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

[[nodiscard]] const char* to_string(Cia402State state);

// ---- Controlword (0x6040) ----

enum ControlwordBits : uint16_t {
  kCwSwitchOn = 1u << 0,
  kCwEnableVoltage = 1u << 1,
  kCwQuickStopInactive = 1u << 2,  // active low: 0 requests a quick stop
  kCwEnableOperation = 1u << 3,
  kCwFaultReset = 1u << 7,  // acts on its 0 -> 1 edge
  kCwHalt = 1u << 8,
};

// The device control commands with every "x" bit 0 (what the master sends).
inline constexpr uint16_t kControlwordDisableVoltage = 0x0000;
inline constexpr uint16_t kControlwordQuickStop = 0x0002;
inline constexpr uint16_t kControlwordShutdown = 0x0006;
inline constexpr uint16_t kControlwordSwitchOn = 0x0007;
inline constexpr uint16_t kControlwordDisableOperation = 0x0007;
inline constexpr uint16_t kControlwordEnableOperation = 0x000F;  // also "switch on + enable"
inline constexpr uint16_t kControlwordFaultReset = 0x0080;

// The command a controlword encodes (CiA 402 device control commands, bits 7, 3, 2, 1, 0).
enum class Cia402Command : uint8_t {
  kNone,             // bit 7 set without its 0 -> 1 edge: no command
  kDisableVoltage,   // 0xxx xx0x
  kQuickStop,        // 0xxx x01x
  kShutdown,         // 0xxx x110
  kSwitchOn,         // 0xxx 0111 (= disable operation in Operation enabled)
  kEnableOperation,  // 0xxx 1111 (= switch on + enable operation in Ready to switch on)
  kFaultReset,       // bit 7: 0 -> 1
};

[[nodiscard]] Cia402Command decode_controlword(uint16_t controlword, uint16_t previous_controlword);
[[nodiscard]] const char* to_string(Cia402Command command);

// ---- Statusword (0x6041) ----

enum StatuswordBits : uint16_t {
  kSwReadyToSwitchOn = 1u << 0,
  kSwSwitchedOn = 1u << 1,
  kSwOperationEnabled = 1u << 2,
  kSwFault = 1u << 3,
  kSwVoltageEnabled = 1u << 4,
  kSwQuickStop = 1u << 5,  // active low: 0 while a quick stop is active
  kSwSwitchOnDisabled = 1u << 6,
  kSwWarning = 1u << 7,
  kSwRemote = 1u << 9,
  kSwTargetReached = 1u << 10,
  kSwInternalLimitActive = 1u << 11,
  kSwFollowsCommand = 1u << 12,  // CSP: the drive follows the target position
  kSwFollowingError = 1u << 13,  // CSP: following error
};

// The bits that do not encode the state, as the drive reports them.
struct StatuswordFlags {
  bool voltage_enabled = true;  // high voltage present at the power stage
  bool warning = false;
  bool remote = true;  // the controlword is obeyed (the drive is under bus control)
  bool target_reached = false;
  bool internal_limit_active = false;
  bool follows_command = false;  // CSP bit 12
  bool following_error = false;  // CSP bit 13
};

// The statusword a drive in `state` sends (state bits per the standard's table, "x" bits 0).
[[nodiscard]] uint16_t statusword_for(Cia402State state, const StatuswordFlags& flags);
// Master side: the state a statusword reports; kBadEnum for a bit pattern in no state.
[[nodiscard]] ProtocolStatus decode_statusword(uint16_t statusword, Cia402State& state);

// ---- Drive side ----

// Quick stop option code (0x605A): 1..4 leave Quick stop active for Switch on disabled when the
// stop completes (transition 12); 5..8 stay in Quick stop active, holding, until the master
// disables voltage (12) or enables operation again (16). This project's drives use 6.
enum class QuickStopBehaviour : uint8_t { kDisableWhenStopped, kStayInQuickStop };

struct Cia402Drive {
  Cia402State state = Cia402State::kNotReadyToSwitchOn;
  uint16_t previous_controlword = 0;  // for the fault reset edge
  QuickStopBehaviour quick_stop = QuickStopBehaviour::kStayInQuickStop;
};

// 0 = none; 1..16 as numbered in CiA 402; kTransition3And4 is "switch on + enable operation"
// from Ready to switch on (the standard allows both in one command).
enum class Cia402Transition : uint8_t {
  kNone = 0,
  kTransition1 = 1,
  kTransition2,
  kTransition3,
  kTransition4,
  kTransition5,
  kTransition6,
  kTransition7,
  kTransition8,
  kTransition9,
  kTransition10,
  kTransition11,
  kTransition12,
  kTransition13,
  kTransition14,
  kTransition15,
  kTransition16,
  kTransition3And4,
};

// Applies one received controlword. A command the current state does not accept changes
// nothing and returns kNone (CiA 402: commands not allowed in a state are ignored).
[[nodiscard]] Cia402Transition apply_controlword(Cia402Drive& drive, uint16_t controlword);
// Internal events of the drive.
[[nodiscard]] Cia402Transition on_initialisation_complete(Cia402Drive& drive);  // 1
[[nodiscard]] Cia402Transition on_fault(Cia402Drive& drive);                    // 13
[[nodiscard]] Cia402Transition on_fault_reaction_complete(Cia402Drive& drive);  // 14
[[nodiscard]] Cia402Transition on_quick_stop_complete(Cia402Drive& drive);      // 12 (codes 1..4)
// True when the power stage drives the motor (the drive follows or holds a position).
[[nodiscard]] constexpr bool is_power_enabled(Cia402State state) {
  return state == Cia402State::kOperationEnabled || state == Cia402State::kQuickStopActive ||
         state == Cia402State::kFaultReactionActive;
}

// ---- Master side ----

// The controlword that moves a drive one step towards Operation enabled from `state`
// (2, 3, 4; 15 from Fault with a fresh 0 -> 1 edge of bit 7: if the previous controlword had
// bit 7 set, this returns a controlword with bit 7 clear first). From Quick stop active:
// enable operation (16) for kStayInQuickStop drives, disable voltage (12) otherwise.
[[nodiscard]] uint16_t controlword_towards_operation_enabled(Cia402State state,
                                                             uint16_t previous_controlword,
                                                             QuickStopBehaviour quick_stop);

}  // namespace hal::can
