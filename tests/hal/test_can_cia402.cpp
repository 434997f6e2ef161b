// The CiA 402 drive state machine (hal/can/cia402.hpp) against the standard's tables: the
// statusword state patterns, the device control commands, every transition 1..16 and the
// commands each state refuses.
#include <gtest/gtest.h>

#include <random>
#include <string_view>

#include "hal/can/cia402.hpp"

namespace {

using namespace hal::can;
using S = Cia402State;
using T = Cia402Transition;

// CiA 402 statusword patterns (bit 6 .. bit 0, "x" = don't care), copied from the standard.
struct StatePattern {
  S state;
  std::string_view bits6to0;
};
constexpr StatePattern kStatePatterns[] = {
    {S::kNotReadyToSwitchOn, "0xx0000"},  {S::kSwitchOnDisabled, "1xx0000"},
    {S::kReadyToSwitchOn, "01x0001"},     {S::kSwitchedOn, "01x0011"},
    {S::kOperationEnabled, "01x0111"},    {S::kQuickStopActive, "00x0111"},
    {S::kFaultReactionActive, "0xx1111"}, {S::kFault, "0xx1000"},
};

bool matches(std::string_view pattern, uint16_t statusword) {
  for (int i = 0; i < 7; ++i) {
    const char c = pattern[6 - i];
    const bool bit = ((statusword >> i) & 1u) != 0;
    if ((c == '1' && !bit) || (c == '0' && bit)) return false;
  }
  return true;
}

TEST(Cia402Statusword, DecodesExactlyTheStandardsPatterns) {
  // Every statusword: at most one pattern matches; decode agrees with it or refuses.
  for (uint32_t sw = 0; sw <= 0xFFFF; ++sw) {
    int matched = 0;
    S expected = S::kNotReadyToSwitchOn;
    for (const StatePattern& p : kStatePatterns) {
      if (matches(p.bits6to0, static_cast<uint16_t>(sw))) {
        ++matched;
        expected = p.state;
      }
    }
    ASSERT_LE(matched, 1);
    S decoded = S::kFault;
    const ProtocolStatus status = decode_statusword(static_cast<uint16_t>(sw), decoded);
    if (matched == 1) {
      ASSERT_EQ(status, ProtocolStatus::kOk) << std::hex << sw;
      ASSERT_EQ(decoded, expected) << std::hex << sw;
    } else {
      ASSERT_EQ(status, ProtocolStatus::kBadEnum) << std::hex << sw;
      ASSERT_EQ(decoded, S::kFault);  // untouched
    }
  }
}

TEST(Cia402Statusword, EncodesTheStateBitsAndFlags) {
  const StatuswordFlags none{false, false, false, false, false, false, false};
  EXPECT_EQ(statusword_for(S::kNotReadyToSwitchOn, none), 0x0000);
  EXPECT_EQ(statusword_for(S::kSwitchOnDisabled, none), 0x0040);
  EXPECT_EQ(statusword_for(S::kReadyToSwitchOn, none), 0x0021);
  EXPECT_EQ(statusword_for(S::kSwitchedOn, none), 0x0023);
  EXPECT_EQ(statusword_for(S::kOperationEnabled, none), 0x0027);
  EXPECT_EQ(statusword_for(S::kQuickStopActive, none), 0x0007);
  EXPECT_EQ(statusword_for(S::kFaultReactionActive, none), 0x000F);
  EXPECT_EQ(statusword_for(S::kFault, none), 0x0008);
  // Voltage enabled (4), warning (7), remote (9), target reached (10), internal limit (11),
  // CSP follows command (12), CSP following error (13).
  const StatuswordFlags all{true, true, true, true, true, true, true};
  EXPECT_EQ(statusword_for(S::kOperationEnabled, all),
            0x0027 | 0x0010 | 0x0080 | 0x0200 | 0x0400 | 0x0800 | 0x1000 | 0x2000);
  // Typical drive words.
  EXPECT_EQ(statusword_for(S::kOperationEnabled, StatuswordFlags{}), 0x0237);
  EXPECT_EQ(statusword_for(S::kSwitchOnDisabled, StatuswordFlags{}), 0x0250);
  // The flags never change the decoded state.
  std::mt19937 rng(402);
  for (const StatePattern& p : kStatePatterns) {
    for (int i = 0; i < 64; ++i) {
      const uint32_t r = static_cast<uint32_t>(rng());
      const StatuswordFlags f{(r & 1) != 0,  (r & 2) != 0,  (r & 4) != 0, (r & 8) != 0,
                              (r & 16) != 0, (r & 32) != 0, (r & 64) != 0};
      S decoded;
      ASSERT_EQ(decode_statusword(statusword_for(p.state, f), decoded), ProtocolStatus::kOk);
      ASSERT_EQ(decoded, p.state);
    }
  }
}

TEST(Cia402Controlword, DeviceControlCommands) {
  // Bits 7, 3, 2, 1, 0 per the standard; the other bits (4..6, 8 halt, 9..15) are ignored.
  for (const int x : {0x0000, 0x0070, 0x0100, 0xFF70}) {
    const auto cw = [x](uint16_t bits) { return static_cast<uint16_t>(bits | x); };
    EXPECT_EQ(decode_controlword(cw(0x06), 0), Cia402Command::kShutdown);
    EXPECT_EQ(decode_controlword(cw(0x0E), 0), Cia402Command::kShutdown);  // 0xxx x110
    EXPECT_EQ(decode_controlword(cw(0x07), 0), Cia402Command::kSwitchOn);
    EXPECT_EQ(decode_controlword(cw(0x0F), 0), Cia402Command::kEnableOperation);
    EXPECT_EQ(decode_controlword(cw(0x00), 0), Cia402Command::kDisableVoltage);
    EXPECT_EQ(decode_controlword(cw(0x0D), 0), Cia402Command::kDisableVoltage);  // xx0x
    EXPECT_EQ(decode_controlword(cw(0x02), 0), Cia402Command::kQuickStop);
    EXPECT_EQ(decode_controlword(cw(0x0B), 0), Cia402Command::kQuickStop);  // x01x
    EXPECT_EQ(decode_controlword(cw(0x80), 0), Cia402Command::kFaultReset);
    EXPECT_EQ(decode_controlword(cw(0x8F), 0x0F), Cia402Command::kFaultReset);
    EXPECT_EQ(decode_controlword(cw(0x80), 0x80), Cia402Command::kNone);  // no edge
  }
}

// The commands the master sends, and the standard's answer in every state.
enum Cmd { kDisableVoltage, kQuickStop, kShutdown, kSwitchOn, kEnableOperation, kFaultReset };
constexpr uint16_t kCommandWords[] = {0x0000, 0x0002, 0x0006, 0x0007, 0x000F, 0x0080};

struct Row {
  S from;
  Cmd command;
  S to;
  T transition;
};

// Allowed transitions (CiA 402 figure "state machine" with quick stop option code 5..8).
constexpr Row kAllowed[] = {
    {S::kSwitchOnDisabled, kShutdown, S::kReadyToSwitchOn, T::kTransition2},
    {S::kReadyToSwitchOn, kSwitchOn, S::kSwitchedOn, T::kTransition3},
    {S::kReadyToSwitchOn, kEnableOperation, S::kOperationEnabled, T::kTransition3And4},
    {S::kSwitchedOn, kEnableOperation, S::kOperationEnabled, T::kTransition4},
    {S::kOperationEnabled, kSwitchOn, S::kSwitchedOn, T::kTransition5},  // disable operation
    {S::kSwitchedOn, kShutdown, S::kReadyToSwitchOn, T::kTransition6},
    {S::kReadyToSwitchOn, kDisableVoltage, S::kSwitchOnDisabled, T::kTransition7},
    {S::kReadyToSwitchOn, kQuickStop, S::kSwitchOnDisabled, T::kTransition7},
    {S::kOperationEnabled, kShutdown, S::kReadyToSwitchOn, T::kTransition8},
    {S::kOperationEnabled, kDisableVoltage, S::kSwitchOnDisabled, T::kTransition9},
    {S::kSwitchedOn, kDisableVoltage, S::kSwitchOnDisabled, T::kTransition10},
    {S::kSwitchedOn, kQuickStop, S::kSwitchOnDisabled, T::kTransition10},
    {S::kOperationEnabled, kQuickStop, S::kQuickStopActive, T::kTransition11},
    {S::kQuickStopActive, kDisableVoltage, S::kSwitchOnDisabled, T::kTransition12},
    {S::kFault, kFaultReset, S::kSwitchOnDisabled, T::kTransition15},
    {S::kQuickStopActive, kEnableOperation, S::kOperationEnabled, T::kTransition16},
};

TEST(Cia402Drive, EveryStateAndCommand) {
  for (const StatePattern& p : kStatePatterns) {
    for (int c = 0; c < 6; ++c) {
      S expected_to = p.state;
      T expected_t = T::kNone;
      for (const Row& r : kAllowed) {
        if (r.from == p.state && r.command == c) {
          expected_to = r.to;
          expected_t = r.transition;
        }
      }
      Cia402Drive drive;
      drive.state = p.state;
      drive.previous_controlword = 0;
      EXPECT_EQ(apply_controlword(drive, kCommandWords[c]), expected_t)
          << to_string(p.state) << " + " << kCommandWords[c];
      EXPECT_EQ(drive.state, expected_to) << to_string(p.state) << " + " << kCommandWords[c];
    }
  }
}

TEST(Cia402Drive, QuickStopOptionOneToFourDisablesWhenStopped) {
  Cia402Drive drive;
  drive.quick_stop = QuickStopBehaviour::kDisableWhenStopped;
  drive.state = S::kQuickStopActive;
  EXPECT_EQ(apply_controlword(drive, kControlwordEnableOperation), T::kNone);  // no 16
  EXPECT_EQ(drive.state, S::kQuickStopActive);
  EXPECT_EQ(on_quick_stop_complete(drive), T::kTransition12);
  EXPECT_EQ(drive.state, S::kSwitchOnDisabled);
  // With option 5..8 the drive holds in Quick stop active.
  drive.quick_stop = QuickStopBehaviour::kStayInQuickStop;
  drive.state = S::kQuickStopActive;
  EXPECT_EQ(on_quick_stop_complete(drive), T::kNone);
  EXPECT_EQ(drive.state, S::kQuickStopActive);
}

TEST(Cia402Drive, InternalTransitions) {
  Cia402Drive drive;
  EXPECT_EQ(drive.state, S::kNotReadyToSwitchOn);
  EXPECT_EQ(apply_controlword(drive, kControlwordShutdown), T::kNone);
  EXPECT_EQ(on_initialisation_complete(drive), T::kTransition1);
  EXPECT_EQ(drive.state, S::kSwitchOnDisabled);
  EXPECT_EQ(on_initialisation_complete(drive), T::kNone);
  // 13 from every state but the fault states, then 14.
  for (const StatePattern& p : kStatePatterns) {
    Cia402Drive d;
    d.state = p.state;
    const bool fault_state = p.state == S::kFault || p.state == S::kFaultReactionActive;
    EXPECT_EQ(on_fault(d), fault_state ? T::kNone : T::kTransition13) << to_string(p.state);
    if (!fault_state) {
      EXPECT_EQ(d.state, S::kFaultReactionActive);
      // No command leaves Fault reaction active.
      for (const uint16_t cw : kCommandWords) EXPECT_EQ(apply_controlword(d, cw), T::kNone);
      EXPECT_EQ(on_fault_reaction_complete(d), T::kTransition14);
      EXPECT_EQ(d.state, S::kFault);
    }
  }
}

TEST(Cia402Drive, FaultResetActsOnTheRisingEdgeOnly) {
  Cia402Drive drive;
  drive.state = S::kFault;
  drive.previous_controlword = kControlwordFaultReset;  // bit 7 already high
  EXPECT_EQ(apply_controlword(drive, kControlwordFaultReset), T::kNone);
  EXPECT_EQ(drive.state, S::kFault);
  EXPECT_EQ(apply_controlword(drive, 0x0000), T::kNone);
  EXPECT_EQ(apply_controlword(drive, kControlwordFaultReset | 0x0F), T::kTransition15);
  EXPECT_EQ(drive.state, S::kSwitchOnDisabled);
  // Bit 7 held high: no command at all (not even the switch-on bits below it).
  EXPECT_EQ(apply_controlword(drive, kControlwordFaultReset | 0x06), T::kNone);
  EXPECT_EQ(drive.state, S::kSwitchOnDisabled);
}

// Master and drive together: from any state the master's controlwords reach Operation
// enabled, never through a refused command, within a bounded number of cycles.
TEST(Cia402Master, ReachesOperationEnabledFromEveryState) {
  for (const QuickStopBehaviour qs :
       {QuickStopBehaviour::kStayInQuickStop, QuickStopBehaviour::kDisableWhenStopped}) {
    for (const StatePattern& p : kStatePatterns) {
      Cia402Drive drive;
      drive.quick_stop = qs;
      drive.state = p.state;
      drive.previous_controlword = kControlwordFaultReset;  // worst case for the edge
      uint16_t previous = kControlwordFaultReset;
      int cycles = 0;
      for (; cycles < 10 && drive.state != S::kOperationEnabled; ++cycles) {
        // The drive's own progress (init and fault reaction take one cycle here).
        if (drive.state == S::kNotReadyToSwitchOn && cycles == 1) {
          (void)on_initialisation_complete(drive);
        }
        if (drive.state == S::kFaultReactionActive && cycles == 1) {
          (void)on_fault_reaction_complete(drive);
        }
        S decoded;
        ASSERT_EQ(decode_statusword(statusword_for(drive.state, {}), decoded), ProtocolStatus::kOk);
        const uint16_t cw = controlword_towards_operation_enabled(decoded, previous, qs);
        (void)apply_controlword(drive, cw);
        previous = cw;
      }
      EXPECT_EQ(drive.state, S::kOperationEnabled) << to_string(p.state);
      EXPECT_LE(cycles, 7) << to_string(p.state);
    }
  }
}

TEST(Cia402Master, OneStepPerCycleFromSwitchOnDisabled) {
  const auto qs = QuickStopBehaviour::kStayInQuickStop;
  EXPECT_EQ(controlword_towards_operation_enabled(S::kSwitchOnDisabled, 0, qs), 0x0006);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kReadyToSwitchOn, 0, qs), 0x0007);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kSwitchedOn, 0, qs), 0x000F);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kOperationEnabled, 0, qs), 0x000F);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kFault, 0x0000, qs), 0x0080);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kFault, 0x0080, qs), 0x0000);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kQuickStopActive, 0, qs), 0x000F);
  EXPECT_EQ(controlword_towards_operation_enabled(S::kQuickStopActive, 0,
                                                  QuickStopBehaviour::kDisableWhenStopped),
            0x0000);
}

TEST(Cia402Drive, RandomControlwordsKeepStatuswordConsistent) {
  std::mt19937 rng(7);
  Cia402Drive drive;
  (void)on_initialisation_complete(drive);
  for (int i = 0; i < 20000; ++i) {
    const uint32_t r = static_cast<uint32_t>(rng());
    if (r % 97 == 0) (void)on_fault(drive);
    if (r % 13 == 0) (void)on_fault_reaction_complete(drive);
    const S before = drive.state;
    const T t =
        apply_controlword(drive, static_cast<uint16_t>(kCommandWords[r % 6] | ((r >> 8) & 0xFF70)));
    if (t == T::kNone) {
      ASSERT_EQ(drive.state, before);
    }
    S decoded;
    ASSERT_EQ(decode_statusword(statusword_for(drive.state, {}), decoded), ProtocolStatus::kOk);
    ASSERT_EQ(decoded, drive.state);
  }
}

}  // namespace
