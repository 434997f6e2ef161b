#pragma once
// The CiA 301 part every emulated node shares (hal/can/PROTOCOL.md): NMT state, boot-up,
// heartbeat producer (0x1017), the consumer entry for the master's heartbeat (0x1016), the error
// register (0x1001) and an expedited SDO server over an object dictionary callback. Pure: frames
// in, frames out through caller-owned queues; no allocation, no exceptions.
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/frame_queue.hpp"

namespace sim::canemu {

using hal::can::CanFrame;
using hal::can::FrameQueue;

// CiA 402 error code "reference limit" (target outside the software position limits): the
// emulator's own, not one of the hal::can::kEmcy* constants.
inline constexpr uint16_t kEmcyPositionLimit = 0x8612;

inline constexpr int64_t kCyclePeriod_ms = 5;  // one SYNC period (hal/can/PROTOCOL.md)

// One object value as the SDO server sees it.
enum class ObjectType : uint8_t { kU8, kI8, kU16, kI16, kU32, kI32 };
[[nodiscard]] constexpr uint8_t object_size(ObjectType t) {
  return t == ObjectType::kU8 || t == ObjectType::kI8     ? 1
         : t == ObjectType::kU16 || t == ObjectType::kI16 ? 2
                                                          : 4;
}
// The raw little-endian value of `size` bytes, sign-extended for signed types.
[[nodiscard]] int64_t object_value(ObjectType t, uint32_t raw);

struct NodeComm {
  uint8_t node_id = 0;
  hal::can::NmtState state = hal::can::NmtState::kPreOperational;
  uint16_t heartbeat_producer_ms = 0;  // 0x1017:00
  uint32_t heartbeat_consumer = 0;     // 0x1016:01 (node << 16 | ms); 0: not consumed
  uint8_t error_register = 0;          // 0x1001:00
  int64_t cycles_since_master_heartbeat = 0;
  bool killed = false;  // fault injection: the node sends nothing at all
};

// NMT reset communication: the communication objects to their defaults, pre-operational, and
// the boot-up message (heartbeat with state 0x00).
void comm_reset(NodeComm& comm, FrameQueue& out);
// Heartbeat producer in lock-step: every heartbeat_producer_ms / 5 ms cycles, staggered by node
// id (cycle % period == node_id % period). `cycle` counts SYNC cycles from 1.
[[nodiscard]] bool heartbeat_due(const NodeComm& comm, int64_t cycle);
void push_heartbeat(const NodeComm& comm, FrameQueue& out);
// Pushes a frame unless the node is killed.
void push(const NodeComm& comm, const CanFrame& frame, FrameQueue& out);

// The communication objects of every node: 0x1001 (ro), 0x1016:00 (ro) / :01, 0x1017:00.
// kSdoAbortNoObject when the index is not one of them (the node's own dictionary follows).
[[nodiscard]] uint32_t comm_upload(const NodeComm& comm, uint16_t index, uint8_t subindex,
                                   uint32_t& value, ObjectType& type);
[[nodiscard]] uint32_t comm_download(NodeComm& comm, uint16_t index, uint8_t subindex, uint32_t raw,
                                     uint8_t size);
// Checks a download's size against the object's; 0 or the abort code.
[[nodiscard]] uint32_t check_size(ObjectType type, uint8_t size);

// Expedited SDO server. `Node` has
//   uint32_t sdo_upload(uint16_t index, uint8_t sub, uint32_t& value, ObjectType& type);
//   uint32_t sdo_download(uint16_t index, uint8_t sub, uint32_t raw, uint8_t size);
// returning 0 or a CiA 301 abort code. Not served in Stopped (CiA 301: only NMT there). A
// request the server cannot parse (bad command specifier, segmented transfer) is answered with
// abort 0x05040001 when its index can be read; a client abort gets no answer.
template <class Node>
void serve_sdo(Node& node, NodeComm& comm, const CanFrame& frame, FrameQueue& out) {
  if (comm.state == hal::can::NmtState::kStopped) return;
  hal::can::SdoRequest req;
  hal::can::SdoResponse resp;
  resp.node_id = comm.node_id;
  if (hal::can::decode_sdo_request(frame, req) != hal::can::ProtocolStatus::kOk) {
    if (frame.len != 8 || frame.is_fd()) return;
    resp.kind = hal::can::SdoResponseKind::kAbort;
    resp.index = static_cast<uint16_t>(frame.data[1] | (frame.data[2] << 8));
    resp.subindex = frame.data[3];
    resp.abort_code = hal::can::kSdoAbortBadCommandSpecifier;
  } else {
    resp.index = req.index;
    resp.subindex = req.subindex;
    uint32_t abort = 0;
    switch (req.kind) {
      case hal::can::SdoRequestKind::kAbort:
        return;
      case hal::can::SdoRequestKind::kUpload: {
        ObjectType type = ObjectType::kU32;
        uint32_t value = 0;
        abort = node.sdo_upload(req.index, req.subindex, value, type);
        resp.kind = hal::can::SdoResponseKind::kUploadData;
        resp.size_bytes = object_size(type);
        resp.value = resp.size_bytes == 4 ? value : value & ((1u << (8 * resp.size_bytes)) - 1u);
        break;
      }
      case hal::can::SdoRequestKind::kDownload:
        abort = node.sdo_download(req.index, req.subindex, req.value, req.size_bytes);
        resp.kind = hal::can::SdoResponseKind::kDownloadConfirmed;
        break;
    }
    if (abort != 0) {
      resp.kind = hal::can::SdoResponseKind::kAbort;
      resp.size_bytes = 0;
      resp.value = 0;
      resp.abort_code = abort;
    }
  }
  CanFrame f;
  if (hal::can::encode_sdo_response(resp, f) == hal::can::ProtocolStatus::kOk) push(comm, f, out);
}

}  // namespace sim::canemu
