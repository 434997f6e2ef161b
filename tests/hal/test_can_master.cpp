// The CAN master's pure parts (no socket): per-cycle freshness bookkeeping, the heartbeat
// consumer, the SDO client and the configuration plan, the SI <-> wire conversions of commands
// and feedback, and configure()'s name checks. Oracles: frames and values written by hand from
// the protocol decisions (/tmp/proto_decisions.md, hal/can/PROTOCOL.md), CiA 301 / CiA 402.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "hal/can/can_master_codec.hpp"
#include "hal/can/can_robot_hal.hpp"
#include "hal/can/feedback_tracker.hpp"
#include "hal/can/heartbeat_monitor.hpp"
#include "hal/can/sdo_client.hpp"
#include "test_can_master_util.hpp"
#include "test_can_util.hpp"

namespace hal::can {
namespace {

using can_test::expect_payload;
using can_test::frame_of;

constexpr double kCountsPerRad = 262144.0 / 6.283185307179586476925;

// ---- FeedbackTracker -----------------------------------------------------------------------

TEST(FeedbackTracker, OneTpdoPerNodeWithTheCycleCounterIsFresh) {
  FeedbackTracker t;
  t.reset(5);
  t.begin_cycle(7);
  EXPECT_FALSE(t.complete());
  EXPECT_TRUE(t.on_decoded(0, 7));   // fresh
  EXPECT_TRUE(t.on_decoded(1, 7));   // fresh, then ...
  EXPECT_FALSE(t.on_decoded(1, 7));  // ... a second one: duplicate
  EXPECT_FALSE(t.on_decoded(2, 6));  // the previous cycle's: late
  t.on_decode_failure(3, ProtocolStatus::kWrongLength);
  EXPECT_FALSE(t.complete());  // slot 4 has not answered
  EXPECT_EQ(t.result(0), SlotResult::kFresh);
  EXPECT_EQ(t.result(1), SlotResult::kDuplicate);
  EXPECT_EQ(t.result(2), SlotResult::kLate);
  EXPECT_EQ(t.result(3), SlotResult::kCorrupt);
  EXPECT_EQ(t.result(4), SlotResult::kMissing);
  EXPECT_EQ(t.first_problem(), 1);
  t.end_cycle();
  const FeedbackCounters& c = t.counters();
  EXPECT_EQ(c.cycles, 1u);
  EXPECT_EQ(c.fresh, 1u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.late, 1u);
  EXPECT_EQ(c.corrupt, 1u);
  EXPECT_EQ(c.lost, 1u);
  // The next cycle starts clean.
  t.begin_cycle(8);
  for (int s = 0; s < 5; ++s) EXPECT_TRUE(t.on_decoded(s, 8));
  EXPECT_TRUE(t.complete());
  EXPECT_TRUE(t.all_fresh());
  EXPECT_EQ(t.first_problem(), -1);
}

TEST(FeedbackTracker, TheWorstEventOfASlotWinsAndIsNeverUsed) {
  FeedbackTracker t;
  t.reset(4);
  t.begin_cycle(240);
  // Late first, then the right one: still late, and the right one is not reported fresh.
  EXPECT_FALSE(t.on_decoded(0, 239));
  EXPECT_FALSE(t.on_decoded(0, 240));
  EXPECT_EQ(t.result(0), SlotResult::kLate);
  // Fresh, then a corrupt frame: corrupt.
  EXPECT_TRUE(t.on_decoded(1, 240));
  t.on_decode_failure(1, ProtocolStatus::kBadEnum);
  EXPECT_EQ(t.result(1), SlotResult::kCorrupt);
  // Out of range stays out of range; a later fresh one does not clear it.
  t.on_decode_failure(2, ProtocolStatus::kOutOfRange);
  EXPECT_FALSE(t.on_decoded(2, 240));
  EXPECT_EQ(t.result(2), SlotResult::kOutOfRange);
  // A counter after the wrap (1 after 240) is not this cycle's either.
  EXPECT_FALSE(t.on_decoded(3, 1));
  EXPECT_EQ(t.result(3), SlotResult::kLate);
  EXPECT_TRUE(t.complete());
  EXPECT_FALSE(t.all_fresh());
  // Out-of-range slots are ignored.
  EXPECT_FALSE(t.on_decoded(4, 240));
  EXPECT_FALSE(t.on_decoded(-1, 240));
}

TEST(FeedbackTracker, DecodeFailuresMapToCorruptOrOutOfRange) {
  EXPECT_EQ(slot_result_for_decode_failure(ProtocolStatus::kOutOfRange), SlotResult::kOutOfRange);
  for (ProtocolStatus s :
       {ProtocolStatus::kWrongLength, ProtocolStatus::kNotFd, ProtocolStatus::kReservedNonZero,
        ProtocolStatus::kBadEnum, ProtocolStatus::kBadFrameFormat}) {
    EXPECT_EQ(slot_result_for_decode_failure(s), SlotResult::kCorrupt) << to_string(s);
  }
}

// ---- HeartbeatMonitor ------------------------------------------------------------------------

TEST(HeartbeatMonitor, LostStrictlyAfterTheConsumerTime) {
  constexpr int64_t kCycle = 5'000'000;
  HeartbeatMonitor m;
  m.reset(3, 250'000'000);
  EXPECT_EQ(m.first_lost(1'000'000'000), -1);  // not started: nothing is lost
  m.start(0);
  m.on_heartbeat(1, NmtState::kOperational, 20 * kCycle);
  m.on_heartbeat(2, NmtState::kOperational, 20 * kCycle);
  // Slot 0 last heard at start (cycle 0): in time at cycle 50 (250 ms), lost at 51.
  EXPECT_EQ(m.first_lost(50 * kCycle), -1);
  EXPECT_EQ(m.first_lost(51 * kCycle), 0);
  EXPECT_TRUE(m.lost(0, 51 * kCycle));
  EXPECT_FALSE(m.lost(1, 51 * kCycle));
  m.on_heartbeat(0, NmtState::kOperational, 60 * kCycle);
  EXPECT_EQ(m.first_lost(70 * kCycle), -1);  // 1 and 2 last heard at cycle 20: 250 ms
  EXPECT_EQ(m.first_lost(71 * kCycle), 1);
  EXPECT_EQ(m.last_heard_ns(0), 60 * kCycle);
  EXPECT_EQ(m.last_state(0), NmtState::kOperational);
  EXPECT_EQ(m.heartbeats(0), 1u);
  m.stop();
  EXPECT_EQ(m.first_lost(1000 * kCycle), -1);
}

// ---- SDO client -------------------------------------------------------------------------------

SdoRequest download(uint8_t node, uint16_t index, uint8_t sub, uint8_t size, uint32_t value) {
  SdoRequest r;
  r.node_id = node;
  r.kind = SdoRequestKind::kDownload;
  r.index = index;
  r.subindex = sub;
  r.size_bytes = size;
  r.value = value;
  return r;
}

TEST(SdoClient, ConfirmedDownload) {
  SdoClient c;
  CanFrame f;
  ASSERT_EQ(c.start(download(5, 0x6076, 0, 4, 50000), f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x605u);
  EXPECT_FALSE(f.is_fd());
  expect_payload(f, {0x23, 0x76, 0x60, 0x00, 0x50, 0xC3, 0x00, 0x00});  // 50000 = 0xC350
  EXPECT_TRUE(c.pending());
  CanFrame again;
  EXPECT_NE(c.start(download(5, 0x6065, 0, 4, 1), again), ProtocolStatus::kOk);  // one at a time
  // Other nodes' answers and other services are not this transfer's.
  EXPECT_EQ(c.on_frame(frame_of(0x586, 0, {0x60, 0x76, 0x60, 0, 0, 0, 0, 0})),
            SdoOutcome::kPending);
  EXPECT_EQ(c.on_frame(frame_of(0x705, 0, {0x7F})), SdoOutcome::kPending);
  EXPECT_EQ(c.on_frame(frame_of(0x585, 0, {0x60, 0x76, 0x60, 0, 0, 0, 0, 0})),
            SdoOutcome::kConfirmed);
  EXPECT_FALSE(c.pending());
}

TEST(SdoClient, AbortCarriesTheCode) {
  SdoClient c;
  CanFrame f;
  ASSERT_EQ(c.start(download(0x30, 0x1017, 0, 2, 100), f), ProtocolStatus::kOk);
  expect_payload(f, {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00});
  // Abort 0x06090030 (invalid value), little endian.
  EXPECT_EQ(c.on_frame(frame_of(0x5B0, 0, {0x80, 0x17, 0x10, 0x00, 0x30, 0x00, 0x09, 0x06})),
            SdoOutcome::kAborted);
  EXPECT_EQ(c.abort_code(), 0x06090030u);
}

TEST(SdoClient, AnswerForAnotherObjectOrOfTheWrongKindIsAProtocolError) {
  SdoClient c;
  CanFrame f;
  ASSERT_EQ(c.start(download(2, 0x607D, 1, 4, 7), f), ProtocolStatus::kOk);
  EXPECT_EQ(c.on_frame(frame_of(0x582, 0, {0x60, 0x7D, 0x60, 0x02, 0, 0, 0, 0})),
            SdoOutcome::kProtocolError);  // subindex 2, not 1
  ASSERT_EQ(c.start(download(2, 0x607D, 1, 4, 7), f), ProtocolStatus::kOk);
  // An upload response (0x43) to a download.
  EXPECT_EQ(c.on_frame(frame_of(0x582, 0, {0x43, 0x7D, 0x60, 0x01, 7, 0, 0, 0})),
            SdoOutcome::kProtocolError);
  ASSERT_EQ(c.start(download(2, 0x607D, 1, 4, 7), f), ProtocolStatus::kOk);
  EXPECT_EQ(c.on_frame(frame_of(0x582, 0, {0x60, 0x7D, 0x60})), SdoOutcome::kProtocolError);
}

TEST(SdoClient, TimeoutEndsAPendingTransferOnly) {
  SdoClient c;
  c.on_timeout();
  EXPECT_EQ(c.outcome(), SdoOutcome::kIdle);
  CanFrame f;
  ASSERT_EQ(c.start(download(1, 0x6060, 0, 1, 8), f), ProtocolStatus::kOk);
  c.on_timeout();
  EXPECT_EQ(c.outcome(), SdoOutcome::kTimeout);
  EXPECT_EQ(c.start(download(1, 0x6060, 0, 1, 8), f), ProtocolStatus::kOk);  // free again
}

TEST(SdoPlan, DriveConfigurationInTheSpecsOrderWithHandComputedValues) {
  CanMasterConfig cfg = can_master_test::master_config();
  const CanJointSpec spec{"R_KNEE_P", -1.0, 1.3, 5.0, 50.0};
  DriveChannel ch;
  ASSERT_EQ(make_drive_channel(4, spec, cfg, ch), ProtocolStatus::kOk);
  EXPECT_DOUBLE_EQ(ch.rated_torque_Nm, 50.0);
  std::array<SdoRequest, kDriveSdoPlanLength> plan{};
  ASSERT_EQ(drive_sdo_plan(ch.sdo, plan), 11);
  struct Want {
    uint16_t index;
    uint8_t sub;
    uint8_t size;
    uint32_t value;
  };
  // -1 rad = -41721.5 counts -> -41722; 1.3 rad -> 54238; 0.1 rad window -> 4172.
  // Quick stop option 6, interpolation period 5 x 10^-3 s (-3 = 0xFD), SYNC counter 1..240.
  const Want want[11] = {{0x6076, 0, 4, 50000}, {0x607D, 1, 4, static_cast<uint32_t>(-41722)},
                         {0x607D, 2, 4, 54238}, {0x6065, 0, 4, 4172},
                         {0x605A, 0, 2, 6},     {0x60C2, 1, 1, 5},
                         {0x60C2, 2, 1, 0xFD},  {0x1019, 0, 1, 240},
                         {0x1017, 0, 2, 100},   {0x1016, 1, 4, 0x007F00FA},
                         {0x6060, 0, 1, 8}};
  for (int i = 0; i < 11; ++i) {
    EXPECT_EQ(plan[i].node_id, 4);
    EXPECT_EQ(plan[i].kind, SdoRequestKind::kDownload);
    EXPECT_EQ(plan[i].index, want[i].index) << i;
    EXPECT_EQ(plan[i].subindex, want[i].sub) << i;
    EXPECT_EQ(plan[i].size_bytes, want[i].size) << i;
    EXPECT_EQ(plan[i].value, want[i].value) << i;
  }
  CanFrame f;
  SdoClient c;
  ASSERT_EQ(c.start(plan[1], f), ProtocolStatus::kOk);
  expect_payload(f, {0x23, 0x7D, 0x60, 0x01, 0x06, 0x5D, 0xFF, 0xFF});  // 0xFFFF5D06
  c = SdoClient{};
  ASSERT_EQ(c.start(plan[9], f), ProtocolStatus::kOk);
  expect_payload(f, {0x23, 0x16, 0x10, 0x01, 0xFA, 0x00, 0x7F, 0x00});
  c = SdoClient{};
  ASSERT_EQ(c.start(plan[6], f), ProtocolStatus::kOk);  // expedited, 1 byte
  expect_payload(f, {0x2F, 0xC2, 0x60, 0x02, 0xFD, 0x00, 0x00, 0x00});
  c = SdoClient{};
  ASSERT_EQ(c.start(plan[10], f), ProtocolStatus::kOk);
  expect_payload(f, {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00});

  std::array<SdoRequest, 1> one{};
  ASSERT_EQ(sensor_sdo_plan(0x38, 100, one), 1);
  EXPECT_EQ(one[0].index, 0x1017);
  EXPECT_EQ(one[0].value, 100u);
  std::array<SdoRequest, 3> small{};
  EXPECT_EQ(drive_sdo_plan(ch.sdo, small), -1);
}

TEST(DriveChannel, FeedbackRangesAndBadSpecs) {
  const CanMasterConfig cfg = can_master_test::master_config();  // margin 0.05 rad, factor 2
  DriveChannel ch;
  ASSERT_EQ(make_drive_channel(1, {"X", -1.0, 1.3, 5.0, 50.0}, cfg, ch), ProtocolStatus::kOk);
  // -1.05 rad -> -43807.59 -> -43808; 1.35 rad -> 56324.04 -> 56324; 10 rad/s -> 417215.13.
  EXPECT_EQ(ch.feedback_limits.position_min_counts, -43808);
  EXPECT_EQ(ch.feedback_limits.position_max_counts, 56324);
  EXPECT_EQ(ch.feedback_limits.velocity_max_counts_per_s, 417215);
  EXPECT_EQ(ch.feedback_limits.torque_max_per_mille, 3000);
  EXPECT_NE(make_drive_channel(1, {"X", 1.0, -1.0, 5.0, 50.0}, cfg, ch), ProtocolStatus::kOk);
  EXPECT_NE(make_drive_channel(1, {"X", -1.0, 1.0, 5.0, 0.0}, cfg, ch), ProtocolStatus::kOk);
  EXPECT_NE(make_drive_channel(1, {"X", -1.0, 1.0, 5.0, NAN}, cfg, ch), ProtocolStatus::kOk);
  EXPECT_NE(make_drive_channel(0, {"X", -1.0, 1.0, 5.0, 50.0}, cfg, ch), ProtocolStatus::kOk);
}

// ---- Commands and feedback ----------------------------------------------------------------------

TEST(DriveCommand, EncodesTheRpdo1ByteForByte) {
  DriveRpdo1 t;
  ASSERT_EQ(command_to_wire(0.5, 2.0, 12.5, true, true, 50.0, t), ProtocolStatus::kOk);
  // 0.5 rad = 20860.76 -> 20861 = 0x517D; 2 rad/s = 83443.03 -> 83443 = 0x000145F3;
  // 12.5 N m of 50 N m rated = 250 per mille = 0x00FA.
  EXPECT_EQ(t.target_position_counts, 20861);
  EXPECT_EQ(t.velocity_offset_counts_per_s, 83443);
  EXPECT_EQ(t.torque_offset_per_mille, 250);
  CanFrame f;
  ASSERT_EQ(encode_drive_command(3, 7, 0x000F, t, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x203u);
  EXPECT_TRUE(f.is_fd());
  expect_payload(f, {0x07, 0x0F, 0x00, 0x08, 0x7D, 0x51, 0x00, 0x00, 0xF3, 0x45, 0x01, 0x00, 0xFA,
                     0x00, 0x00, 0x00});
  // Quick stop of cycle 240 at -1 rad (-41722 = 0xFFFF5D06), no offsets when the flags are off.
  DriveRpdo1 q;
  ASSERT_EQ(command_to_wire(-1.0, 2.0, 12.5, false, false, 50.0, q), ProtocolStatus::kOk);
  ASSERT_EQ(encode_drive_command(11, 240, 0x0002, q, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x20Bu);
  expect_payload(f, {0xF0, 0x02, 0x00, 0x08, 0x06, 0x5D, 0xFF, 0xFF, 0, 0, 0, 0, 0, 0, 0, 0});
}

TEST(DriveCommand, RefusesWhatTheWireCannotCarryAndLeavesTheTargetAlone) {
  DriveRpdo1 t;
  t.target_position_counts = 123;
  // 2000 N m of 50 N m = 40000 per mille > int16: never sent clipped.
  EXPECT_NE(command_to_wire(0.5, 0.0, 2000.0, false, true, 50.0, t), ProtocolStatus::kOk);
  EXPECT_NE(command_to_wire(NAN, 0.0, 0.0, false, false, 50.0, t), ProtocolStatus::kOk);
  EXPECT_NE(command_to_wire(1e9, 0.0, 0.0, false, false, 50.0, t), ProtocolStatus::kOk);
  EXPECT_EQ(t.target_position_counts, 123);
  // The same torque with the flag off is not looked at.
  EXPECT_EQ(command_to_wire(0.5, 0.0, 2000.0, false, false, 50.0, t), ProtocolStatus::kOk);
}

TEST(DriveFeedback, WireToSi) {
  DriveTpdo1 p;
  p.position_actual_counts = 20861;
  p.velocity_actual_counts_per_s = -83443;
  p.torque_actual_per_mille = -500;
  const DriveFeedbackSi si = drive_feedback_si(p, 50.0);
  EXPECT_NEAR(si.position_rad, 20861 / kCountsPerRad, 1e-15);
  EXPECT_NEAR(si.position_rad, 0.5, 0.5 / kCountsPerRad);  // within half a count
  EXPECT_NEAR(si.velocity_radps, -83443 / kCountsPerRad, 1e-12);
  EXPECT_DOUBLE_EQ(si.torque_Nm, -25.0);
  // Round trip of a position in counts is exact (the simulator's encoder quantisation).
  for (int32_t counts : {0, 1, -1, 20861, -41722, 54238}) {
    DriveRpdo1 t;
    ASSERT_EQ(command_to_wire(counts / kCountsPerRad, 0, 0, false, false, 50.0, t),
              ProtocolStatus::kOk);
    EXPECT_EQ(t.target_position_counts, counts);
  }
}

TEST(DriveFeedback, StatuswordFollowsOnlyWhenOperationEnabledWithoutErrors) {
  // CiA 402 state bits (0x6F mask): operation enabled 0x27, switched on 0x23, ready 0x21,
  // switch on disabled 0x40, quick stop active 0x07, fault 0x08; +0x10 voltage, +0x200 remote.
  EXPECT_TRUE(statusword_follows(0x0237));
  EXPECT_TRUE(statusword_follows(0x1637));   // + target reached, follows command
  EXPECT_FALSE(statusword_follows(0x2237));  // following error bit
  EXPECT_FALSE(statusword_follows(0x0233));  // switched on
  EXPECT_FALSE(statusword_follows(0x0217));  // quick stop active
  EXPECT_FALSE(statusword_follows(0x0218));  // fault
  EXPECT_FALSE(statusword_follows(0x0250));  // switch on disabled
  EXPECT_EQ(statusword_state(0x0233), Cia402State::kSwitchedOn);
  EXPECT_EQ(statusword_state(0x0231), Cia402State::kReadyToSwitchOn);
}

// ---- configure(): names (before any bus is touched) -----------------------------------------

TEST(CanRobotHalConfigure, UnknownRepeatedOrNonDriveJointNamesAreBadConfig) {
  const CanMasterConfig master = can_master_test::master_config();
  struct Case {
    std::array<const char*, 3> names;
    int bad_index;
  };
  const Case cases[] = {{{"R_HIP_Y", "NOT_A_JOINT", "L_HIP_Y"}, 1},
                        {{"R_HIP_Y", "L_HIP_Y", "R_HIP_Y"}, 2},
                        {{"R_ANKLE_FT", "L_HIP_Y", "R_HIP_Y"}, 0},
                        {{"R_HIP_Y", nullptr, "L_HIP_Y"}, 1},
                        {{"r_hip_y", "L_HIP_Y", "NECK_P"}, 0}};
  for (const Case& c : cases) {
    CanRobotHal hal(master);
    HalConfig cfg;
    cfg.joint_count = 3;
    for (int i = 0; i < 3; ++i) cfg.joint_names[i] = c.names[i];
    EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
    EXPECT_EQ(hal.state(), LifecycleState::kUnconfigured);
    EXPECT_EQ(hal.configure_error().step, ConfigureStep::kNames);
    EXPECT_EQ(hal.configure_error().joint_index, c.bad_index);
  }
}

TEST(CanRobotHalConfigure, JointWithoutLimitsOrBadSizesAreBadConfig) {
  CanMasterConfig master = can_master_test::master_config();
  master.joint_count = 0;
  (void)master.add_joint({"R_HIP_Y", -1.0, 1.0, 5.0, 50.0});
  HalConfig cfg;
  cfg.joint_count = 2;
  cfg.joint_names[0] = "R_HIP_Y";
  cfg.joint_names[1] = "R_HIP_R";  // in the layout, but the master has no limits for it
  CanRobotHal hal(master);
  EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
  EXPECT_EQ(hal.configure_error().joint_index, 1);
  HalConfig none;
  EXPECT_EQ(hal.configure(none), HalStatus::kBadConfig);  // zero joints
  cfg.joint_count = 1;
  cfg.period_ns = 0;
  EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
  // The drives' interpolation period (0x60C2) is whole milliseconds, at most 255.
  cfg.period_ns = 2'500'000;
  EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
  cfg.period_ns = 256'000'000;
  EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
}

TEST(CanRobotHalConfigure, AnInterfaceThatDoesNotOpenIsBadConfigNamingTheBus) {
  CanMasterConfig master = can_master_test::master_config();
  master.interfaces = {"nocan-h6-0", "nocan-h6-1", "nocan-h6-2", "nocan-h6-3"};
  CanRobotHal hal(master);
  HalConfig cfg = can_master_test::hal_config_all_joints_reversed();
  EXPECT_EQ(hal.configure(cfg), HalStatus::kBadConfig);
  EXPECT_EQ(hal.configure_error().step, ConfigureStep::kOpenBus);
  EXPECT_EQ(hal.configure_error().bus, 0);
  EXPECT_NE(hal.configure_error().bus_status, CanStatus::kOk);
  EXPECT_EQ(hal.state(), LifecycleState::kUnconfigured);
  // The cyclic calls are refused before configure().
  Readings r;
  EXPECT_EQ(hal.read(r), HalStatus::kWrongState);
  EXPECT_EQ(hal.wait_for_tick(5'000'000), HalStatus::kWrongState);
  EXPECT_EQ(hal.activate(), HalStatus::kWrongState);
}

}  // namespace
}  // namespace hal::can
