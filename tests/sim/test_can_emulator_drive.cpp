// Tests of one emulated CiA 402 drive and the sensor nodes, without physics or sockets: frames
// are built and read byte by byte here (CiA 301 / CiA 402 / hal/can/PROTOCOL.md layouts), so the
// oracle is the standard's frame format and transition table, not the library's encoders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "sim/can_emulator/emulated_drive.hpp"
#include "sim/can_emulator/emulated_sensor_nodes.hpp"

namespace {

using hal::can::CanFrame;
using hal::can::NmtCommand;
using sim::canemu::EmulatedDrive;
using sim::canemu::EmulatedSensorNode;

constexpr uint8_t kNode = 3;
constexpr double kCountsPerRad = 262144.0 / (2.0 * M_PI);

CanFrame classic(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(bytes.size());
  std::size_t i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}

std::vector<uint8_t> bytes(const CanFrame& f) {
  return std::vector<uint8_t>(f.data.begin(), f.data.begin() + f.len);
}

void put32(CanFrame& f, int at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i)
    f.data[static_cast<std::size_t>(at + i)] = static_cast<uint8_t>(u >> (8 * i));
}
int32_t get32(const CanFrame& f, int at) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i)
    u |= static_cast<uint32_t>(f.data[static_cast<std::size_t>(at + i)]) << (8 * i);
  return static_cast<int32_t>(u);
}
uint16_t get16(const CanFrame& f, int at) {
  return static_cast<uint16_t>(f.data[static_cast<std::size_t>(at)] |
                               (f.data[static_cast<std::size_t>(at + 1)] << 8));
}

// RPDO1 by hand: [0] counter, [1..2] controlword, [3] mode 8, [4..7] target, [8..11] velocity
// offset, [12..13] torque offset, [14..15] 0; CAN FD, 16 bytes, id 0x200 + node.
CanFrame rpdo(uint8_t counter, uint16_t cw, int32_t target, int32_t velocity = 0) {
  CanFrame f;
  f.id = 0x200 + kNode;
  f.len = 16;
  f.flags = CanFrame::kFd | CanFrame::kBrs;
  f.data[0] = counter;
  f.data[1] = static_cast<uint8_t>(cw & 0xFF);
  f.data[2] = static_cast<uint8_t>(cw >> 8);
  f.data[3] = 8;
  put32(f, 4, target);
  put32(f, 8, velocity);
  return f;
}

// An SDO download request (expedited, size indicated) by hand.
CanFrame sdo_write(uint16_t index, uint8_t sub, uint32_t value, int size) {
  static constexpr uint8_t kCs[5] = {0, 0x2F, 0x2B, 0x27, 0x23};
  CanFrame f = classic(0x600 + kNode, {kCs[size], static_cast<uint8_t>(index & 0xFF),
                                       static_cast<uint8_t>(index >> 8), sub, 0, 0, 0, 0});
  for (int i = 0; i < size; ++i)
    f.data[static_cast<std::size_t>(4 + i)] = static_cast<uint8_t>(value >> (8 * i));
  return f;
}
CanFrame sdo_read(uint16_t index, uint8_t sub) {
  return classic(0x600 + kNode, {0x40, static_cast<uint8_t>(index & 0xFF),
                                 static_cast<uint8_t>(index >> 8), sub, 0, 0, 0, 0});
}
std::vector<uint8_t> abort_bytes(uint16_t index, uint8_t sub, uint32_t code) {
  return {0x80,
          static_cast<uint8_t>(index & 0xFF),
          static_cast<uint8_t>(index >> 8),
          sub,
          static_cast<uint8_t>(code),
          static_cast<uint8_t>(code >> 8),
          static_cast<uint8_t>(code >> 16),
          static_cast<uint8_t>(code >> 24)};
}

class Drive : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::canemu::DriveConfig c;
    c.node_id = kNode;
    c.lower_rad = -1.0;
    c.upper_rad = 1.0;
    c.effort_Nm = 50.0;
    c.initial_position_rad = 0.1;
    drive.configure(c, out);
    out.clear();
    actual = static_cast<int32_t>(std::llround(0.1 * kCountsPerRad));
  }
  // The SDO answer to one request.
  std::vector<uint8_t> ask(const CanFrame& request) {
    out.clear();
    drive.on_sdo_request(request, out);
    EXPECT_EQ(out.size(), 1);
    if (out.size() != 1) return {};
    EXPECT_EQ(out.front()->id, 0x580u + kNode);
    return bytes(*out.front());
  }
  // One cycle: an RPDO1 (unless cw < 0), SYNC, TPDO1 at `actual`; returns the statusword sent.
  uint16_t cycle(int cw, int32_t target) {
    counter = counter >= 240 ? 1 : static_cast<uint8_t>(counter + 1);
    if (cw >= 0) drive.on_rpdo(rpdo(counter, static_cast<uint16_t>(cw), target));
    drive.on_sync(counter, actual, out);
    tpdo_out.clear();
    drive.send_tpdo(counter, static_cast<double>(actual) / kCountsPerRad, 0.0, 5.0, tpdo_out);
    EXPECT_EQ(tpdo_out.size(), 1);
    if (tpdo_out.size() != 1) return 0xFFFF;
    const CanFrame& f = *tpdo_out.front();
    EXPECT_EQ(f.id, 0x180u + kNode);
    EXPECT_EQ(f.len, 16);
    EXPECT_TRUE(f.is_fd());
    EXPECT_EQ(f.data[0], counter);
    return get16(f, 1);
  }
  void start_and_enable() {
    drive.on_nmt(NmtCommand::kStartRemoteNode, out);
    ASSERT_EQ(cycle(0x06, actual), 0x0231);
    ASSERT_EQ(cycle(0x07, actual), 0x0233);
    ASSERT_EQ(cycle(0x0F, actual), 0x1237);
    out.clear();
  }

  EmulatedDrive drive;
  hal::can::StaticFrameQueue<16> out, tpdo_out;
  uint8_t counter = 0;
  int32_t actual = 0;
};

// Statusword bits (CiA 402): 0 ready to switch on, 1 switched on, 2 operation enabled, 3 fault,
// 4 voltage enabled, 5 quick stop (active low), 6 switch on disabled, 9 remote, 12 CSP drive
// follows the command, 13 CSP following error.
constexpr uint16_t kSod = (1 << 6) | (1 << 4) | (1 << 9);                              // 0x0250
constexpr uint16_t kReady = (1 << 0) | (1 << 5) | (1 << 4) | (1 << 9);                 // 0x0231
constexpr uint16_t kSwitchedOn = kReady | (1 << 1);                                    // 0x0233
constexpr uint16_t kEnabled = kSwitchedOn | (1 << 2) | (1 << 12);                      // 0x1237
constexpr uint16_t kQuickStop = (1 << 0) | (1 << 1) | (1 << 2) | (1 << 4) | (1 << 9);  // 0x0217
constexpr uint16_t kFault = (1 << 3) | (1 << 4) | (1 << 9);                            // 0x0218

TEST_F(Drive, ResetNodeSendsTheBootUpAndEntersPreOperational) {
  drive.on_nmt(NmtCommand::kResetNode, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.front()->id, 0x703u);
  EXPECT_FALSE(out.front()->is_fd());
  EXPECT_EQ(bytes(*out.front()), std::vector<uint8_t>{0x00});
  EXPECT_EQ(drive.comm().state, hal::can::NmtState::kPreOperational);
  // Pre-operational: no PDO, and a heartbeat says 0x7F when due (100 ms = 20 cycles, node 3:
  // cycles 3, 23, ...).
  out.clear();
  drive.send_heartbeat_if_due(2, out);
  EXPECT_TRUE(out.empty());
  drive.send_heartbeat_if_due(23, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.front()->id, 0x703u);
  EXPECT_EQ(bytes(*out.front()), std::vector<uint8_t>{0x7F});
  tpdo_out.clear();
  drive.on_sync(1, actual, out);
  drive.send_tpdo(1, 0.1, 0.0, 0.0, tpdo_out);
  EXPECT_TRUE(tpdo_out.empty());
}

TEST_F(Drive, SdoDownloadsOfTheConfigurationObjectsAreConfirmedAndReadBack) {
  struct Case {
    uint16_t index;
    uint8_t sub;
    uint32_t value;
    int size;
  };
  const Case cases[] = {
      {0x1017, 0, 100, 2},    {0x1016, 1, 0x007F00FA, 4}, {0x1019, 0, 240, 1},
      {0x6060, 0, 8, 1},      {0x60C2, 1, 5, 1},          {0x60C2, 2, 0xFD, 1},
      {0x6076, 0, 100000, 4}, {0x607D, 1, 0xFFFF0000, 4}, {0x607D, 2, 0x00010000, 4},
      {0x6065, 0, 5000, 4},   {0x605A, 0, 6, 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << std::hex << c.index << ":" << int{c.sub});
    const std::vector<uint8_t> confirm = {0x60,
                                          static_cast<uint8_t>(c.index & 0xFF),
                                          static_cast<uint8_t>(c.index >> 8),
                                          c.sub,
                                          0,
                                          0,
                                          0,
                                          0};
    EXPECT_EQ(ask(sdo_write(c.index, c.sub, c.value, c.size)), confirm);
    // Upload response: 0x4F / 0x4B / 0x43 for 1 / 2 / 4 bytes, the value, zeros.
    const uint8_t cs = c.size == 1 ? 0x4F : c.size == 2 ? 0x4B : 0x43;
    std::vector<uint8_t> upload = {cs,
                                   static_cast<uint8_t>(c.index & 0xFF),
                                   static_cast<uint8_t>(c.index >> 8),
                                   c.sub,
                                   0,
                                   0,
                                   0,
                                   0};
    for (int i = 0; i < c.size; ++i)
      upload[static_cast<std::size_t>(4 + i)] = static_cast<uint8_t>(c.value >> (8 * i));
    EXPECT_EQ(ask(sdo_read(c.index, c.sub)), upload);
  }
  EXPECT_EQ(drive.software_min_counts(), -65536);
  EXPECT_EQ(drive.software_max_counts(), 65536);
  EXPECT_DOUBLE_EQ(drive.rated_torque_Nm(), 100.0);
}

TEST_F(Drive, SdoAbortsForUnknownObjectsWrongSizesAndBadValues) {
  // CiA 301 abort codes.
  EXPECT_EQ(ask(sdo_write(0x2000, 0, 1, 4)), abort_bytes(0x2000, 0, 0x06020000));  // no object
  EXPECT_EQ(ask(sdo_read(0x2000, 0)), abort_bytes(0x2000, 0, 0x06020000));
  EXPECT_EQ(ask(sdo_write(0x6065, 1, 1, 4)), abort_bytes(0x6065, 1, 0x06090011));  // no subindex
  EXPECT_EQ(ask(sdo_write(0x607D, 3, 1, 4)), abort_bytes(0x607D, 3, 0x06090011));
  EXPECT_EQ(ask(sdo_write(0x6065, 0, 1, 2)), abort_bytes(0x6065, 0, 0x06070010));  // length
  EXPECT_EQ(ask(sdo_write(0x1017, 0, 100, 4)), abort_bytes(0x1017, 0, 0x06070010));
  EXPECT_EQ(ask(sdo_write(0x6060, 0, 1, 1)), abort_bytes(0x6060, 0, 0x06090030));  // not CSP
  EXPECT_EQ(ask(sdo_write(0x605A, 0, 9, 2)), abort_bytes(0x605A, 0, 0x06090031));  // too high
  EXPECT_EQ(ask(sdo_write(0x605A, 0, 0, 2)), abort_bytes(0x605A, 0, 0x06090032));  // too low
  EXPECT_EQ(ask(sdo_write(0x6076, 0, 0, 4)), abort_bytes(0x6076, 0, 0x06090032));
  EXPECT_EQ(ask(sdo_write(0x1019, 0, 100, 1)), abort_bytes(0x1019, 0, 0x06090030));
  EXPECT_EQ(ask(sdo_write(0x1016, 1, 0x01000000, 4)), abort_bytes(0x1016, 1, 0x06090030));
  // min above max, max below min.
  EXPECT_EQ(ask(sdo_write(0x607D, 1, 0x7FFFFFFF, 4)), abort_bytes(0x607D, 1, 0x06090031));
  EXPECT_EQ(ask(sdo_write(0x607D, 2, 0x80000001, 4)), abort_bytes(0x607D, 2, 0x06090032));
  EXPECT_EQ(ask(sdo_write(0x6041, 0, 0, 2)), abort_bytes(0x6041, 0, 0x06010002));  // read-only
  EXPECT_EQ(ask(sdo_write(0x1000, 0, 0, 4)), abort_bytes(0x1000, 0, 0x06010002));
  // Bad command specifier (0xE0: ccs 7) is answered with 0x05040001; a client abort is not.
  EXPECT_EQ(ask(classic(0x600 + kNode, {0xE0, 0x41, 0x60, 0, 0, 0, 0, 0})),
            abort_bytes(0x6041, 0, 0x05040001));
  out.clear();
  drive.on_sdo_request(classic(0x600 + kNode, {0x80, 0x41, 0x60, 0, 0, 0, 4, 5}), out);
  EXPECT_TRUE(out.empty());
  // Nothing was changed by the refused writes.
  EXPECT_EQ(ask(sdo_read(0x6065, 0)),
            (std::vector<uint8_t>{0x43, 0x65, 0x60, 0, 0xFF, 0xFF, 0xFF, 0xFF}));
  // Stopped: no SDO at all (CiA 301).
  drive.on_nmt(NmtCommand::kStopRemoteNode, out);
  out.clear();
  drive.on_sdo_request(sdo_read(0x6041, 0), out);
  EXPECT_TRUE(out.empty());
}

TEST_F(Drive, ReadOnlyObjectsReportTheStateAndTheDeviceType) {
  EXPECT_EQ(ask(sdo_read(0x1000, 0)),
            (std::vector<uint8_t>{0x43, 0x00, 0x10, 0, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(ask(sdo_read(0x6041, 0)),
            (std::vector<uint8_t>{0x4B, 0x41, 0x60, 0, 0x50, 0x02, 0, 0}));
  EXPECT_EQ(ask(sdo_read(0x607D, 0)), (std::vector<uint8_t>{0x4F, 0x7D, 0x60, 0, 2, 0, 0, 0}));
  // Default software limits: the URDF range, +-1 rad = +-41722 counts (2^18 / 2 pi).
  const std::vector<uint8_t> min = ask(sdo_read(0x607D, 1));
  ASSERT_EQ(min.size(), 8u);
  EXPECT_EQ(static_cast<int32_t>(min[4] | min[5] << 8 | min[6] << 16 |
                                 static_cast<uint32_t>(min[7]) << 24),
            -41722);
}

TEST_F(Drive, EnableSequenceFollowsTheStatuswordTable) {
  drive.on_nmt(NmtCommand::kStartRemoteNode, out);
  EXPECT_EQ(cycle(0x00, actual), kSod);
  EXPECT_EQ(cycle(0x06, actual), kReady);       // 2
  EXPECT_EQ(cycle(0x07, actual), kSwitchedOn);  // 3
  EXPECT_EQ(cycle(0x0F, actual), kEnabled);     // 4
  EXPECT_EQ(kSod, 0x0250);
  EXPECT_EQ(kReady, 0x0231);
  EXPECT_EQ(kSwitchedOn, 0x0233);
  EXPECT_EQ(kEnabled, 0x1237);
  // Mode display is CSP (8) once commanded.
  EXPECT_EQ(tpdo_out.front()->data[3], 8);
  EXPECT_TRUE(out.empty());  // no EMCY on the way
}

// CiA 402 transitions from each reachable state for each device control command.
TEST_F(Drive, TransitionTableOfTheStandard) {
  struct Row {
    std::vector<uint16_t> path;  // controlwords from Switch on disabled
    uint16_t command;
    uint16_t expect;
  };
  const std::vector<Row> rows = {
      {{}, 0x06, kReady},                            // 2
      {{}, 0x07, kSod},                              // switch on from SOD: ignored
      {{}, 0x0F, kSod},                              // ignored
      {{0x06}, 0x07, kSwitchedOn},                   // 3
      {{0x06}, 0x0F, kEnabled},                      // 3 + 4
      {{0x06}, 0x00, kSod},                          // 7
      {{0x06}, 0x02, kSod},                          // 7
      {{0x06, 0x07}, 0x0F, kEnabled},                // 4
      {{0x06, 0x07}, 0x06, kReady},                  // 6
      {{0x06, 0x07}, 0x00, kSod},                    // 10
      {{0x06, 0x07}, 0x02, kSod},                    // 10
      {{0x06, 0x07, 0x0F}, 0x07, kSwitchedOn},       // 5
      {{0x06, 0x07, 0x0F}, 0x06, kReady},            // 8
      {{0x06, 0x07, 0x0F}, 0x00, kSod},              // 9
      {{0x06, 0x07, 0x0F}, 0x02, kQuickStop},        // 11
      {{0x06, 0x07, 0x0F, 0x02}, 0x0F, kEnabled},    // 16 (option code 6)
      {{0x06, 0x07, 0x0F, 0x02}, 0x00, kSod},        // 12
      {{0x06, 0x07, 0x0F, 0x02}, 0x06, kQuickStop},  // not listed: ignored
  };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    SetUp();
    counter = 0;
    drive.on_nmt(NmtCommand::kStartRemoteNode, out);
    (void)cycle(0x00, actual);
    for (uint16_t cw : rows[r].path) (void)cycle(cw, actual);
    EXPECT_EQ(cycle(rows[r].command, actual), rows[r].expect) << "row " << r;
  }
}

TEST_F(Drive, TargetOutsideTheSoftwareLimitsFaultsWithEmcy8612) {
  start_and_enable();
  const int32_t bad = 45000;  // 1.079 rad > 1 rad (41722 counts)
  const uint16_t sw = cycle(0x0F, bad);
  EXPECT_EQ(sw, kFault);
  ASSERT_EQ(out.size(), 1);
  const CanFrame& e = *out.front();
  EXPECT_EQ(e.id, 0x083u);
  // [0..1] 0x8612, [2] error register: generic | device profile, [3..6] the target, [7] 0.
  EXPECT_EQ(bytes(e), (std::vector<uint8_t>{0x12, 0x86, 0x21, 0xC8, 0xAF, 0x00, 0x00, 0x00}));
  EXPECT_EQ(get16(*tpdo_out.front(), 14), 0x8612);  // error code in the TPDO1
  // The brake: it holds the present position, never the bad target.
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), actual / kCountsPerRad);
  EXPECT_EQ(drive.stats().faults, 1);
}

TEST_F(Drive, FollowingErrorFaultsWithEmcy8611AndStatuswordBit13) {
  ASSERT_EQ(ask(sdo_write(0x6065, 0, 1000, 4))[0], 0x60);
  start_and_enable();
  EXPECT_EQ(cycle(0x0F, actual + 1000), kEnabled);  // at the window: fine
  const uint16_t sw = cycle(0x0F, actual + 1001);
  EXPECT_EQ(sw, kFault | (1 << 13));
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.front()->id, 0x083u);
  EXPECT_EQ(bytes(*out.front()), (std::vector<uint8_t>{0x11, 0x86, 0x21, 0xE9, 0x03, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), actual / kCountsPerRad);
}

TEST_F(Drive, FaultResetNeedsARisingEdgeAndSendsEmcyNoError) {
  start_and_enable();
  (void)cycle(0x0F, 45000);
  out.clear();
  // Bit 7 must rise: 0x80 right after 0x0F is an edge (the previous word had bit 7 clear).
  EXPECT_EQ(cycle(0x80, actual), kSod);  // 15
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(bytes(*out.front()), (std::vector<uint8_t>(8, 0)));
  EXPECT_EQ(get16(*tpdo_out.front(), 14), 0);
  // Then the way up again.
  EXPECT_EQ(cycle(0x06, actual), kReady);
  // Without a fault reset nothing clears a fault: enable operation in Fault is ignored.
  start_and_enable();
  (void)cycle(0x0F, 45000);
  EXPECT_EQ(cycle(0x0F, actual), kFault);
  EXPECT_EQ(cycle(0x06, actual), kFault);
  EXPECT_EQ(cycle(0x80, actual), kSod);
}

TEST_F(Drive, QuickStopHoldsThePositionItHadAndIgnoresNewTargets) {
  start_and_enable();
  EXPECT_EQ(cycle(0x0F, actual + 500), kEnabled);
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), (actual + 500) / kCountsPerRad);
  actual += 300;  // the joint moved part of the way
  EXPECT_EQ(cycle(0x02, actual + 900), kQuickStop);
  const double held = actual / kCountsPerRad;
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), held);
  EXPECT_EQ(drive.servo_velocity_ff_radps(), 0.0);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(cycle(0x02, actual + 5000), kQuickStop);
    EXPECT_DOUBLE_EQ(drive.servo_target_rad(), held);
  }
  EXPECT_EQ(cycle(0x0F, actual), kEnabled);  // 16
}

TEST_F(Drive, MissingOrMislabelledCommandsAreNotLatched) {
  start_and_enable();
  EXPECT_EQ(cycle(0x0F, actual + 100), kEnabled);
  const double target = (actual + 100) / kCountsPerRad;
  const int64_t missed = drive.stats().missed_commands;
  EXPECT_EQ(cycle(-1, 0), kEnabled);  // nothing for this SYNC: the target stays
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), target);
  // A command carrying another counter is not latched.
  drive.on_rpdo(rpdo(static_cast<uint8_t>(counter + 5), 0x0F, actual + 200));
  EXPECT_EQ(cycle(-1, 0), kEnabled);
  EXPECT_DOUBLE_EQ(drive.servo_target_rad(), target);
  EXPECT_EQ(drive.stats().missed_commands, missed + 2);
  // A corrupt RPDO1 (reserved byte set) is ignored and counted.
  CanFrame bad = rpdo(static_cast<uint8_t>(counter + 1), 0x0F, actual);
  bad.data[15] = 1;
  drive.on_rpdo(bad);
  EXPECT_EQ(drive.stats().corrupt_rpdos, 1);
  // Velocity offset is the servo's feed-forward: 2^18 counts/s = 2 pi rad/s.
  drive.on_rpdo(rpdo(static_cast<uint8_t>(counter + 1), 0x0F, actual, 262144));
  (void)cycle(-1, 0);
  EXPECT_DOUBLE_EQ(drive.servo_velocity_ff_radps(), 2.0 * M_PI);
}

TEST_F(Drive, TpduCarriesTheSampleInWireUnits) {
  start_and_enable();
  tpdo_out.clear();
  // 0.25 rad, -0.5 rad/s, 12.5 N m of 50 N m rated = 250 per mille.
  drive.send_tpdo(counter, 0.25, -0.5, 12.5, tpdo_out);
  ASSERT_EQ(tpdo_out.size(), 1);
  const CanFrame& f = *tpdo_out.front();
  EXPECT_EQ(get32(f, 4), std::llround(0.25 * kCountsPerRad));
  EXPECT_EQ(get32(f, 8), std::llround(-0.5 * kCountsPerRad));
  EXPECT_EQ(static_cast<int16_t>(get16(f, 12)), 250);
  EXPECT_EQ(get16(f, 14), 0);
}

TEST_F(Drive, NmtStopSilencesThePdosAndTheHeartbeatSaysStopped) {
  start_and_enable();
  drive.on_nmt(NmtCommand::kStopRemoteNode, out);
  drive.on_rpdo(rpdo(static_cast<uint8_t>(counter + 1), 0x0F, actual));
  drive.on_sync(static_cast<uint8_t>(counter + 1), actual, out);
  tpdo_out.clear();
  drive.send_tpdo(static_cast<uint8_t>(counter + 1), 0.0, 0.0, 0.0, tpdo_out);
  EXPECT_TRUE(tpdo_out.empty());
  out.clear();
  drive.send_heartbeat_if_due(3, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(bytes(*out.front()), std::vector<uint8_t>{0x04});
}

TEST_F(Drive, MasterHeartbeatTimeoutFaultsWithEmcy8130) {
  ASSERT_EQ(ask(sdo_write(0x1016, 1, 0x007F00FA, 4))[0], 0x60);
  start_and_enable();  // 3 cycles without the master's heartbeat
  drive.on_master_heartbeat();
  for (int i = 0; i < 50; ++i) EXPECT_EQ(cycle(0x0F, actual), kEnabled) << i;  // 250 ms
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(cycle(0x0F, actual), kFault);  // 255 ms > 250 ms
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(bytes(*out.front()), (std::vector<uint8_t>{0x30, 0x81, 0x11, 0, 0, 0, 0, 0}));
}

TEST(SensorNode, FtAndImuTpdosAndTheirSdoObjects) {
  EmulatedSensorNode ft;
  hal::can::StaticFrameQueue<8> out;
  ft.configure(sim::canemu::SensorKind::kForceTorque, 0x30, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.front()->id, 0x730u);
  out.clear();
  ft.send_ft(7, true, {1.0, -2.0, 300.0}, {0.5, 0.0, -0.25}, out);
  EXPECT_TRUE(out.empty());  // pre-operational
  ft.on_nmt(NmtCommand::kStartRemoteNode, out);
  ft.send_ft(7, true, {1.0, -2.0, 300.0}, {0.5, 0.0, -0.25}, out);
  ASSERT_EQ(out.size(), 1);
  const CanFrame& f = *out.front();
  EXPECT_EQ(f.id, 0x1B0u);
  EXPECT_EQ(f.len, 32);
  EXPECT_EQ(f.data[0], 7);
  EXPECT_EQ(f.data[1], 1);  // valid
  EXPECT_EQ(get32(f, 4), 1000);
  EXPECT_EQ(get32(f, 8), -2000);
  EXPECT_EQ(get32(f, 12), 300000);
  EXPECT_EQ(get32(f, 16), 5000);
  EXPECT_EQ(get32(f, 24), -2500);
  EXPECT_EQ(get32(f, 28), 0);

  EmulatedSensorNode imu;
  out.clear();
  imu.configure(sim::canemu::SensorKind::kImu, 0x38, out);
  imu.on_nmt(NmtCommand::kStartRemoteNode, out);
  out.clear();
  imu.send_imu(9, true, {1.0, 0.0, 0.0, 0.0}, {0.001, 0.0, 0.0}, {0.0, 0.0, 9.81}, out);
  ASSERT_EQ(out.size(), 1);
  const CanFrame& g = *out.front();
  EXPECT_EQ(g.id, 0x1B8u);
  EXPECT_EQ(g.len, 48);
  EXPECT_EQ(get32(g, 4), 1 << 30);
  EXPECT_EQ(get32(g, 20), 1000);
  EXPECT_EQ(get32(g, 40), 981000);
  // SDO: 0x1017 writable, application objects absent.
  out.clear();
  imu.on_sdo_request(classic(0x638, {0x2B, 0x17, 0x10, 0, 100, 0, 0, 0}), out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(bytes(*out.front()), (std::vector<uint8_t>{0x60, 0x17, 0x10, 0, 0, 0, 0, 0}));
  out.clear();
  imu.on_sdo_request(classic(0x638, {0x2F, 0x60, 0x60, 0, 8, 0, 0, 0}), out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(bytes(*out.front()), abort_bytes(0x6060, 0, 0x06020000));
}

}  // namespace
