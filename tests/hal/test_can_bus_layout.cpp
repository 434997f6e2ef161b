// The HRP-4 bus layout (hal/can/bus_layout.hpp) against the protocol decisions
// (hal/can/PROTOCOL.md): every joint on its bus and node id, the sensors, lookups, and the
// frames of one cycle.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "hal/can/bus_layout.hpp"
#include "hal/can/canopen.hpp"

namespace {

using namespace hal::can;

struct Expected {
  const char* name;
  int bus;
  int node_id;
};

// Written from the decisions, not from the table.
constexpr Expected kExpected[] = {
    {"R_HIP_Y", 0, 1},      {"R_HIP_R", 0, 2},      {"R_HIP_P", 0, 3},      {"R_KNEE_P", 0, 4},
    {"R_ANKLE_P", 0, 5},    {"R_ANKLE_R", 0, 6},    {"L_HIP_Y", 1, 1},      {"L_HIP_R", 1, 2},
    {"L_HIP_P", 1, 3},      {"L_KNEE_P", 1, 4},     {"L_ANKLE_P", 1, 5},    {"L_ANKLE_R", 1, 6},
    {"CHEST_P", 2, 1},      {"CHEST_Y", 2, 2},      {"R_SHOULDER_P", 2, 3}, {"R_SHOULDER_R", 2, 4},
    {"R_SHOULDER_Y", 2, 5}, {"R_ELBOW_P", 2, 6},    {"R_WRIST_Y", 2, 7},    {"R_WRIST_P", 2, 8},
    {"R_WRIST_R", 2, 9},    {"R_HAND_J0", 2, 10},   {"R_HAND_J1", 2, 11},   {"NECK_Y", 3, 1},
    {"NECK_P", 3, 2},       {"L_SHOULDER_P", 3, 3}, {"L_SHOULDER_R", 3, 4}, {"L_SHOULDER_Y", 3, 5},
    {"L_ELBOW_P", 3, 6},    {"L_WRIST_Y", 3, 7},    {"L_WRIST_P", 3, 8},    {"L_WRIST_R", 3, 9},
    {"L_HAND_J0", 3, 10},   {"L_HAND_J1", 3, 11},
};

TEST(CanBusLayout, EveryJointOnItsBusAndNode) {
  static_assert(sizeof(kExpected) / sizeof(kExpected[0]) == 34);
  for (const Expected& e : kExpected) {
    NodeEntry entry;
    ASSERT_EQ(find_node(e.name, entry), ProtocolStatus::kOk) << e.name;
    EXPECT_EQ(entry.kind, NodeKind::kDrive) << e.name;
    EXPECT_EQ(entry.bus, e.bus) << e.name;
    EXPECT_EQ(entry.node_id, e.node_id) << e.name;
    NodeEntry back;
    ASSERT_EQ(find_node(e.bus, static_cast<uint8_t>(e.node_id), back), ProtocolStatus::kOk);
    EXPECT_EQ(back.name, e.name);
  }
  int drives = 0;
  for (const NodeEntry& n : bus_layout()) drives += n.kind == NodeKind::kDrive;
  EXPECT_EQ(drives, 34);
}

TEST(CanBusLayout, SensorsAndUnknowns) {
  const char* ft_names[] = {"R_ANKLE_FT", "L_ANKLE_FT", "R_WRIST_FT", "L_WRIST_FT"};
  for (int i = 0; i < 4; ++i) {
    NodeEntry e;
    ASSERT_EQ(find_force_sensor(i, e), ProtocolStatus::kOk);
    EXPECT_EQ(e.name, ft_names[i]);
    EXPECT_EQ(e.bus, i);  // one sensor per bus, in the HAL's order
    EXPECT_EQ(e.node_id, 0x30);
    EXPECT_EQ(e.kind, NodeKind::kForceTorqueSensor);
  }
  NodeEntry imu;
  ASSERT_EQ(find_node("IMU", imu), ProtocolStatus::kOk);
  EXPECT_EQ(imu.bus, 3);
  EXPECT_EQ(imu.node_id, 0x38);
  NodeEntry untouched;
  untouched.node_id = 99;
  EXPECT_EQ(find_node("R_KNEE", untouched), ProtocolStatus::kUnknownName);
  EXPECT_EQ(find_node("", untouched), ProtocolStatus::kUnknownName);
  EXPECT_EQ(find_node(0, 7, untouched), ProtocolStatus::kUnknownNode);
  EXPECT_EQ(find_node(4, 1, untouched), ProtocolStatus::kUnknownNode);
  EXPECT_EQ(find_node(0, kMasterNodeId, untouched), ProtocolStatus::kUnknownNode);
  EXPECT_EQ(find_force_sensor(4, untouched), ProtocolStatus::kUnknownNode);
  EXPECT_EQ(untouched.node_id, 99);
  EXPECT_TRUE(bus_nodes(4).empty());
  EXPECT_TRUE(bus_nodes(-1).empty());
}

TEST(CanBusLayout, CycleFramesPerBus) {
  // bus: drives, TPDO1 senders (drives + FT (+ IMU))
  const int drives[] = {6, 6, 11, 11};
  const int tpdos[] = {7, 7, 12, 13};
  for (int bus = 0; bus < kBusCount; ++bus) {
    CycleFrame frames[kMaxCycleFramesPerBus];
    const int n = cycle_frames(bus, frames);
    ASSERT_EQ(n, drives[bus] + 1 + tpdos[bus]) << bus;
    // RPDO1 0x201.., then SYNC, then TPDO1 0x181.., FT 0x1B0, IMU 0x1B8.
    for (int i = 0; i < drives[bus]; ++i) {
      EXPECT_EQ(frames[i].cob_id, 0x201u + i);
      EXPECT_EQ(frames[i].kind, CycleFrameKind::kRpdo1);
      EXPECT_EQ(frames[i].payload_bytes, 16);
      EXPECT_TRUE(frames[i].fd);
    }
    EXPECT_EQ(frames[drives[bus]].cob_id, 0x080u);
    EXPECT_EQ(frames[drives[bus]].payload_bytes, 1);
    EXPECT_FALSE(frames[drives[bus]].fd);
    for (int i = 0; i < drives[bus]; ++i) {
      EXPECT_EQ(frames[drives[bus] + 1 + i].cob_id, 0x181u + i);
    }
    const CycleFrame& ft = frames[2 * drives[bus] + 1];
    EXPECT_EQ(ft.cob_id, 0x1B0u);
    EXPECT_EQ(ft.payload_bytes, 32);
    if (bus == 3) {
      EXPECT_EQ(frames[n - 1].cob_id, 0x1B8u);
      EXPECT_EQ(frames[n - 1].payload_bytes, 48);
    }
    EXPECT_EQ(heartbeat_producer_count(bus), tpdos[bus] + 1);  // + the master
  }
  CycleFrame small[3];
  EXPECT_EQ(cycle_frames(0, small), -1);
  EXPECT_EQ(cycle_frames(5, small), -1);
}

TEST(CanBusLayout, NoCobIdCollisionOnAnyBus) {
  for (int bus = 0; bus < kBusCount; ++bus) {
    std::set<uint32_t> ids = {kCobIdNmt, kCobIdSync, cob_id_heartbeat(kMasterNodeId)};
    size_t expected = ids.size();
    for (const NodeEntry& n : bus_nodes(bus)) {
      for (const uint32_t id :
           {cob_id_emcy(n.node_id), cob_id_tpdo1(n.node_id), cob_id_rpdo1(n.node_id),
            cob_id_sdo_tx(n.node_id), cob_id_sdo_rx(n.node_id), cob_id_heartbeat(n.node_id)}) {
        ids.insert(id);
        ++expected;
      }
    }
    EXPECT_EQ(ids.size(), expected) << "bus " << bus;
  }
}

}  // namespace
