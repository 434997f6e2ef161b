#pragma once
// The HRP-4 bus layout (hal/can/PROTOCOL.md): which bus and node id carries each joint drive,
// force-torque sensor and the IMU, as a constexpr table, and the frames each bus carries in one
// control cycle. Names are the controller's (URDF) joint names and the HAL's sensor frames.
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/can/protocol_status.hpp"

namespace hal::can {

inline constexpr int kBusCount = 4;
inline constexpr uint8_t kMasterNodeId = 0x7F;  // heartbeat producer on every bus
inline constexpr int kLayoutJointCount = 34;
inline constexpr int kLayoutForceSensorCount = 4;
inline constexpr int kLayoutNodeCount = kLayoutJointCount + kLayoutForceSensorCount + 1;

enum class NodeKind : uint8_t { kDrive, kForceTorqueSensor, kImu };

struct NodeEntry {
  std::string_view name;  // joint name, "R_ANKLE_FT" .. "L_WRIST_FT", or "IMU"
  NodeKind kind = NodeKind::kDrive;
  uint8_t bus = 0;
  uint8_t node_id = 0;
  // Force-torque sensors: the HAL's order (right ankle, left ankle, right wrist, left wrist);
  // -1 otherwise.
  int8_t force_sensor_index = -1;
};

// Sorted by bus, then node id: each bus's nodes are contiguous.
[[nodiscard]] std::span<const NodeEntry> bus_layout();
[[nodiscard]] std::span<const NodeEntry> bus_nodes(int bus);  // empty for an unknown bus

[[nodiscard]] ProtocolStatus find_node(std::string_view name, NodeEntry& entry);     // kUnknownName
[[nodiscard]] ProtocolStatus find_node(int bus, uint8_t node_id, NodeEntry& entry);  // kUnknownNode
[[nodiscard]] ProtocolStatus find_force_sensor(int force_sensor_index, NodeEntry& entry);

// One frame a bus carries every control cycle.
enum class CycleFrameKind : uint8_t { kSync, kRpdo1, kTpdo1 };

struct CycleFrame {
  uint32_t cob_id = 0;
  CycleFrameKind kind = CycleFrameKind::kSync;
  uint8_t payload_bytes = 0;
  bool fd = false;  // CAN FD with bit-rate switch (PDOs); classic otherwise (SYNC)
};

// Upper bound of a bus's cycle frames: SYNC + 11 RPDO1 + 13 TPDO1 on bus 3.
inline constexpr int kMaxCycleFramesPerBus = 32;

// The frames of one cycle on `bus` in their order on the wire (RPDO1s, SYNC, then the TPDO1s
// in node id order); the count written, or -1 (unknown bus or `out` too small).
[[nodiscard]] int cycle_frames(int bus, std::span<CycleFrame> out);
// Heartbeat producers on a bus: its nodes and the master.
[[nodiscard]] int heartbeat_producer_count(int bus);

}  // namespace hal::can
