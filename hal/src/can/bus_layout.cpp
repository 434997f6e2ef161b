#include "hal/can/bus_layout.hpp"

#include <array>

#include "hal/can/canopen.hpp"
#include "hal/can/pdo.hpp"

namespace hal::can {

namespace {

constexpr NodeEntry drive(std::string_view name, uint8_t bus, uint8_t node_id) {
  return NodeEntry{name, NodeKind::kDrive, bus, node_id, -1};
}
constexpr NodeEntry ft(std::string_view name, uint8_t bus, int8_t index) {
  return NodeEntry{name, NodeKind::kForceTorqueSensor, bus, kFtSensorNodeId, index};
}

constexpr std::array<NodeEntry, kLayoutNodeCount> kLayout = {{
    // bus 0: right leg
    drive("R_HIP_Y", 0, 1),
    drive("R_HIP_R", 0, 2),
    drive("R_HIP_P", 0, 3),
    drive("R_KNEE_P", 0, 4),
    drive("R_ANKLE_P", 0, 5),
    drive("R_ANKLE_R", 0, 6),
    ft("R_ANKLE_FT", 0, 0),
    // bus 1: left leg
    drive("L_HIP_Y", 1, 1),
    drive("L_HIP_R", 1, 2),
    drive("L_HIP_P", 1, 3),
    drive("L_KNEE_P", 1, 4),
    drive("L_ANKLE_P", 1, 5),
    drive("L_ANKLE_R", 1, 6),
    ft("L_ANKLE_FT", 1, 1),
    // bus 2: chest and right arm
    drive("CHEST_P", 2, 1),
    drive("CHEST_Y", 2, 2),
    drive("R_SHOULDER_P", 2, 3),
    drive("R_SHOULDER_R", 2, 4),
    drive("R_SHOULDER_Y", 2, 5),
    drive("R_ELBOW_P", 2, 6),
    drive("R_WRIST_Y", 2, 7),
    drive("R_WRIST_P", 2, 8),
    drive("R_WRIST_R", 2, 9),
    drive("R_HAND_J0", 2, 10),
    drive("R_HAND_J1", 2, 11),
    ft("R_WRIST_FT", 2, 2),
    // bus 3: neck, left arm and the IMU
    drive("NECK_Y", 3, 1),
    drive("NECK_P", 3, 2),
    drive("L_SHOULDER_P", 3, 3),
    drive("L_SHOULDER_R", 3, 4),
    drive("L_SHOULDER_Y", 3, 5),
    drive("L_ELBOW_P", 3, 6),
    drive("L_WRIST_Y", 3, 7),
    drive("L_WRIST_P", 3, 8),
    drive("L_WRIST_R", 3, 9),
    drive("L_HAND_J0", 3, 10),
    drive("L_HAND_J1", 3, 11),
    ft("L_WRIST_FT", 3, 3),
    NodeEntry{"IMU", NodeKind::kImu, 3, kImuNodeId, -1},
}};

constexpr bool layout_is_sorted_and_unique() {
  for (std::size_t i = 1; i < kLayout.size(); ++i) {
    const NodeEntry& a = kLayout[i - 1];
    const NodeEntry& b = kLayout[i];
    if (a.bus > b.bus || (a.bus == b.bus && a.node_id >= b.node_id)) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (kLayout[j].name == b.name) return false;
    }
  }
  return true;
}
static_assert(layout_is_sorted_and_unique(), "bus layout must be sorted by (bus, node id)");

constexpr int count_kind(NodeKind kind) {
  int n = 0;
  for (const NodeEntry& e : kLayout) n += e.kind == kind ? 1 : 0;
  return n;
}
static_assert(count_kind(NodeKind::kDrive) == kLayoutJointCount);
static_assert(count_kind(NodeKind::kForceTorqueSensor) == kLayoutForceSensorCount);

}  // namespace

std::span<const NodeEntry> bus_layout() { return kLayout; }

std::span<const NodeEntry> bus_nodes(int bus) {
  std::size_t begin = 0;
  while (begin < kLayout.size() && kLayout[begin].bus < bus) ++begin;
  std::size_t end = begin;
  while (end < kLayout.size() && kLayout[end].bus == bus) ++end;
  return std::span<const NodeEntry>(kLayout).subspan(begin, end - begin);
}

ProtocolStatus find_node(std::string_view name, NodeEntry& entry) {
  for (const NodeEntry& e : kLayout) {
    if (e.name == name) {
      entry = e;
      return ProtocolStatus::kOk;
    }
  }
  return ProtocolStatus::kUnknownName;
}

ProtocolStatus find_node(int bus, uint8_t node_id, NodeEntry& entry) {
  for (const NodeEntry& e : bus_nodes(bus)) {
    if (e.node_id == node_id) {
      entry = e;
      return ProtocolStatus::kOk;
    }
  }
  return ProtocolStatus::kUnknownNode;
}

ProtocolStatus find_force_sensor(int force_sensor_index, NodeEntry& entry) {
  for (const NodeEntry& e : kLayout) {
    if (e.kind == NodeKind::kForceTorqueSensor && e.force_sensor_index == force_sensor_index) {
      entry = e;
      return ProtocolStatus::kOk;
    }
  }
  return ProtocolStatus::kUnknownNode;
}

int cycle_frames(int bus, std::span<CycleFrame> out) {
  if (bus < 0 || bus >= kBusCount) return -1;
  const std::span<const NodeEntry> nodes = bus_nodes(bus);
  std::size_t needed = 1;
  for (const NodeEntry& e : nodes) needed += e.kind == NodeKind::kDrive ? 2 : 1;
  if (needed > out.size()) return -1;
  std::size_t n = 0;
  for (const NodeEntry& e : nodes) {
    if (e.kind == NodeKind::kDrive) {
      out[n++] = CycleFrame{cob_id_rpdo1(e.node_id), CycleFrameKind::kRpdo1, kDrivePdoBytes, true};
    }
  }
  out[n++] = CycleFrame{kCobIdSync, CycleFrameKind::kSync, 1, false};
  for (const NodeEntry& e : nodes) {
    const int bytes = e.kind == NodeKind::kDrive               ? kDrivePdoBytes
                      : e.kind == NodeKind::kForceTorqueSensor ? kFtPdoBytes
                                                               : kImuPdoBytes;
    out[n++] = CycleFrame{cob_id_tpdo1(e.node_id), CycleFrameKind::kTpdo1,
                          static_cast<uint8_t>(bytes), true};
  }
  return static_cast<int>(n);
}

int heartbeat_producer_count(int bus) {
  if (bus < 0 || bus >= kBusCount) return 0;
  return static_cast<int>(bus_nodes(bus).size()) + 1;
}

}  // namespace hal::can
