#include "sim/can_emulator/node_comm.hpp"

namespace sim::canemu {

namespace hc = hal::can;

int64_t object_value(ObjectType t, uint32_t raw) {
  switch (t) {
    case ObjectType::kU8:
      return raw & 0xFFu;
    case ObjectType::kI8:
      return static_cast<int8_t>(raw & 0xFFu);
    case ObjectType::kU16:
      return raw & 0xFFFFu;
    case ObjectType::kI16:
      return static_cast<int16_t>(raw & 0xFFFFu);
    case ObjectType::kU32:
      return raw;
    case ObjectType::kI32:
      return static_cast<int32_t>(raw);
  }
  return 0;
}

void push(const NodeComm& comm, const CanFrame& frame, FrameQueue& out) {
  if (!comm.killed) (void)out.push(frame);
}

void comm_reset(NodeComm& comm, FrameQueue& out) {
  comm.state = hc::NmtState::kPreOperational;
  comm.heartbeat_producer_ms = static_cast<uint16_t>(hc::kHeartbeatProducerPeriod_ms);
  comm.heartbeat_consumer = 0;
  comm.error_register = 0;
  comm.cycles_since_master_heartbeat = 0;
  CanFrame f;
  if (hc::encode_heartbeat(hc::Heartbeat{comm.node_id, hc::NmtState::kBootUp}, f) ==
      hc::ProtocolStatus::kOk)
    push(comm, f, out);
}

bool heartbeat_due(const NodeComm& comm, int64_t cycle) {
  const int64_t period = comm.heartbeat_producer_ms / kCyclePeriod_ms;
  if (period <= 0) return false;
  return cycle % period == comm.node_id % period;
}

void push_heartbeat(const NodeComm& comm, FrameQueue& out) {
  CanFrame f;
  if (hc::encode_heartbeat(hc::Heartbeat{comm.node_id, comm.state}, f) == hc::ProtocolStatus::kOk)
    push(comm, f, out);
}

uint32_t check_size(ObjectType type, uint8_t size) {
  return size == object_size(type) ? 0u : hc::kSdoAbortLengthMismatch;
}

uint32_t comm_upload(const NodeComm& comm, uint16_t index, uint8_t subindex, uint32_t& value,
                     ObjectType& type) {
  switch (index) {
    case 0x1001:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      type = ObjectType::kU8;
      value = comm.error_register;
      return 0;
    case 0x1016:
      if (subindex == 0) {
        type = ObjectType::kU8;
        value = 1;
        return 0;
      }
      if (subindex != 1) return hc::kSdoAbortNoSubindex;
      type = ObjectType::kU32;
      value = comm.heartbeat_consumer;
      return 0;
    case 0x1017:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      type = ObjectType::kU16;
      value = comm.heartbeat_producer_ms;
      return 0;
    default:
      return hc::kSdoAbortNoObject;
  }
}

uint32_t comm_download(NodeComm& comm, uint16_t index, uint8_t subindex, uint32_t raw,
                       uint8_t size) {
  switch (index) {
    case 0x1001:
      return subindex != 0 ? hc::kSdoAbortNoSubindex : hc::kSdoAbortReadOnly;
    case 0x1016: {
      if (subindex == 0) return hc::kSdoAbortReadOnly;
      if (subindex != 1) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = check_size(ObjectType::kU32, size); a != 0) return a;
      // Bits 31..24 reserved (0); node id 1..127 or 0 (entry unused).
      if ((raw >> 24) != 0) return hc::kSdoAbortInvalidValue;
      const uint32_t node = (raw >> 16) & 0xFFu;
      if (node > hc::kMaxNodeId) return hc::kSdoAbortInvalidValue;
      comm.heartbeat_consumer = raw;
      comm.cycles_since_master_heartbeat = 0;
      return 0;
    }
    case 0x1017:
      if (subindex != 0) return hc::kSdoAbortNoSubindex;
      if (const uint32_t a = check_size(ObjectType::kU16, size); a != 0) return a;
      // Lock-step heartbeats come in whole cycles.
      if (raw % kCyclePeriod_ms != 0) return hc::kSdoAbortInvalidValue;
      comm.heartbeat_producer_ms = static_cast<uint16_t>(raw);
      return 0;
    default:
      return hc::kSdoAbortNoObject;
  }
}

}  // namespace sim::canemu
