#include "hal/can/canopen.hpp"

#include "byte_order.hpp"

namespace hal::can {

using detail::all_zero;
using detail::get_u16;
using detail::get_u32;
using detail::put_u16;
using detail::put_u32;

namespace {

constexpr uint8_t kFrameFormatFlags = CanFrame::kExtended | CanFrame::kRemote | CanFrame::kError;

void start_classic_frame(CanFrame& frame, uint32_t cob_id, uint8_t len) {
  frame = CanFrame{};
  frame.id = cob_id;
  frame.len = len;
}

bool is_nmt_command(uint8_t code) {
  switch (static_cast<NmtCommand>(code)) {
    case NmtCommand::kStartRemoteNode:
    case NmtCommand::kStopRemoteNode:
    case NmtCommand::kEnterPreOperational:
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      return true;
  }
  return false;
}

bool is_nmt_state(uint8_t code) {
  switch (static_cast<NmtState>(code)) {
    case NmtState::kBootUp:
    case NmtState::kStopped:
    case NmtState::kOperational:
    case NmtState::kPreOperational:
      return true;
  }
  return false;
}

// SDO command specifier byte (CiA 301 7.2.4.3): bits 7..5 the command, bits 3..2 n (bytes
// without data), bit 1 e (expedited), bit 0 s (size indicated).
constexpr uint8_t kCcsDownloadInitiate = 1;
constexpr uint8_t kCcsUploadInitiate = 2;
constexpr uint8_t kScsUploadInitiate = 2;
constexpr uint8_t kScsDownloadInitiate = 3;
constexpr uint8_t kCsAbort = 4;
constexpr uint8_t kExpedited = 1u << 1;
constexpr uint8_t kSizeIndicated = 1u << 0;

uint8_t expedited_specifier(uint8_t command, uint8_t size_bytes) {
  return static_cast<uint8_t>((command << 5) | ((4 - size_bytes) << 2) | kExpedited |
                              kSizeIndicated);
}

uint32_t value_mask(uint8_t size_bytes) {
  return size_bytes >= 4 ? 0xFFFFFFFFu : (1u << (8 * size_bytes)) - 1u;
}

void put_multiplexer(CanFrame& frame, uint16_t index, uint8_t subindex) {
  put_u16(&frame.data[1], index);
  frame.data[3] = subindex;
}

// Common checks of an SDO frame: classic, 8 bytes, the expected COB-ID base.
ProtocolStatus check_sdo_frame(const CanFrame& frame, uint32_t base, uint8_t& node_id) {
  if (const ProtocolStatus s = check_classic_data_frame(frame); s != ProtocolStatus::kOk) return s;
  if (frame.id <= base || frame.id > base + kMaxNodeId) return ProtocolStatus::kWrongId;
  if (frame.len != 8) return ProtocolStatus::kWrongLength;
  node_id = static_cast<uint8_t>(frame.id - base);
  return ProtocolStatus::kOk;
}

// Decodes the data of an expedited transfer with size indicated; bytes beyond the size are 0.
ProtocolStatus decode_expedited_data(const CanFrame& frame, uint8_t& size_bytes, uint32_t& value) {
  const uint8_t cs = frame.data[0];
  if ((cs & 0x10) != 0) return ProtocolStatus::kReservedNonZero;  // bit 4 is reserved (x)
  if ((cs & kExpedited) == 0 || (cs & kSizeIndicated) == 0) return ProtocolStatus::kUnsupported;
  size_bytes = static_cast<uint8_t>(4 - ((cs >> 2) & 0x3));
  value = get_u32(&frame.data[4]);
  if ((value & ~value_mask(size_bytes)) != 0) return ProtocolStatus::kReservedNonZero;
  return ProtocolStatus::kOk;
}

}  // namespace

ProtocolStatus check_classic_data_frame(const CanFrame& frame) {
  if ((frame.flags & kFrameFormatFlags) != 0 || frame.id > 0x7FF) {
    return ProtocolStatus::kBadFrameFormat;
  }
  if (frame.is_fd()) return ProtocolStatus::kNotClassic;
  if (frame.len > kMaxClassicPayload) return ProtocolStatus::kWrongLength;
  return ProtocolStatus::kOk;
}

CobIdClass classify_cob_id(uint32_t cob_id) {
  CobIdClass c;
  if (cob_id > 0x7FF) return c;
  if (cob_id == kCobIdNmt) return {CobIdKind::kNmt, 0};
  if (cob_id == kCobIdSync) return {CobIdKind::kSync, 0};
  if (cob_id == 0x100) return {CobIdKind::kTime, 0};
  const uint8_t node_id = static_cast<uint8_t>(cob_id & 0x7F);
  if (node_id == 0) return c;
  static constexpr CobIdKind kByFunctionCode[16] = {
      CobIdKind::kUnknown, CobIdKind::kEmcy,    CobIdKind::kUnknown,   CobIdKind::kTpdo1,
      CobIdKind::kRpdo1,   CobIdKind::kTpdo2,   CobIdKind::kRpdo2,     CobIdKind::kTpdo3,
      CobIdKind::kRpdo3,   CobIdKind::kTpdo4,   CobIdKind::kRpdo4,     CobIdKind::kSdoTx,
      CobIdKind::kSdoRx,   CobIdKind::kUnknown, CobIdKind::kHeartbeat, CobIdKind::kUnknown,
  };
  c.kind = kByFunctionCode[(cob_id >> 7) & 0xF];
  if (c.kind != CobIdKind::kUnknown) c.node_id = node_id;
  return c;
}

const char* to_string(CobIdKind kind) {
  switch (kind) {
    case CobIdKind::kNmt:
      return "NMT";
    case CobIdKind::kSync:
      return "SYNC";
    case CobIdKind::kEmcy:
      return "EMCY";
    case CobIdKind::kTime:
      return "TIME";
    case CobIdKind::kTpdo1:
      return "TPDO1";
    case CobIdKind::kRpdo1:
      return "RPDO1";
    case CobIdKind::kTpdo2:
      return "TPDO2";
    case CobIdKind::kRpdo2:
      return "RPDO2";
    case CobIdKind::kTpdo3:
      return "TPDO3";
    case CobIdKind::kRpdo3:
      return "RPDO3";
    case CobIdKind::kTpdo4:
      return "TPDO4";
    case CobIdKind::kRpdo4:
      return "RPDO4";
    case CobIdKind::kSdoTx:
      return "SDO tx";
    case CobIdKind::kSdoRx:
      return "SDO rx";
    case CobIdKind::kHeartbeat:
      return "heartbeat";
    case CobIdKind::kUnknown:
      return "unknown";
  }
  return "unknown";
}

// ---- NMT ----

ProtocolStatus encode_nmt(const NmtMessage& message, CanFrame& frame) {
  if (!is_nmt_command(static_cast<uint8_t>(message.command))) return ProtocolStatus::kBadEnum;
  if (message.node_id > kMaxNodeId) return ProtocolStatus::kBadNodeId;
  start_classic_frame(frame, kCobIdNmt, 2);
  frame.data[0] = static_cast<uint8_t>(message.command);
  frame.data[1] = message.node_id;
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_nmt(const CanFrame& frame, NmtMessage& message) {
  if (const ProtocolStatus s = check_classic_data_frame(frame); s != ProtocolStatus::kOk) return s;
  if (frame.id != kCobIdNmt) return ProtocolStatus::kWrongId;
  if (frame.len != 2) return ProtocolStatus::kWrongLength;
  if (!is_nmt_command(frame.data[0])) return ProtocolStatus::kBadEnum;
  if (frame.data[1] > kMaxNodeId) return ProtocolStatus::kBadNodeId;
  message = NmtMessage{static_cast<NmtCommand>(frame.data[0]), frame.data[1]};
  return ProtocolStatus::kOk;
}

const char* to_string(NmtCommand command) {
  switch (command) {
    case NmtCommand::kStartRemoteNode:
      return "start remote node";
    case NmtCommand::kStopRemoteNode:
      return "stop remote node";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown NMT command";
}

const char* to_string(NmtState state) {
  switch (state) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown NMT state";
}

NmtState nmt_state_after(NmtState state, NmtCommand command) {
  switch (command) {
    case NmtCommand::kStartRemoteNode:
      return NmtState::kOperational;
    case NmtCommand::kStopRemoteNode:
      return NmtState::kStopped;
    case NmtCommand::kEnterPreOperational:
      return NmtState::kPreOperational;
    // Both resets pass through Initialisation: the node sends its boot-up and enters
    // pre-operational by itself.
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      return NmtState::kPreOperational;
  }
  return state;
}

// ---- SYNC ----

ProtocolStatus encode_sync(uint8_t counter, CanFrame& frame) {
  if (!is_valid_sync_counter(counter)) return ProtocolStatus::kOutOfRange;
  start_classic_frame(frame, kCobIdSync, 1);
  frame.data[0] = counter;
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_sync(const CanFrame& frame, uint8_t& counter) {
  if (const ProtocolStatus s = check_classic_data_frame(frame); s != ProtocolStatus::kOk) return s;
  if (frame.id != kCobIdSync) return ProtocolStatus::kWrongId;
  if (frame.len != 1) return ProtocolStatus::kWrongLength;
  if (!is_valid_sync_counter(frame.data[0])) return ProtocolStatus::kOutOfRange;
  counter = frame.data[0];
  return ProtocolStatus::kOk;
}

// ---- Heartbeat ----

ProtocolStatus encode_heartbeat(const Heartbeat& heartbeat, CanFrame& frame) {
  if (!is_valid_node_id(heartbeat.node_id)) return ProtocolStatus::kBadNodeId;
  if (!is_nmt_state(static_cast<uint8_t>(heartbeat.state))) return ProtocolStatus::kBadEnum;
  start_classic_frame(frame, cob_id_heartbeat(heartbeat.node_id), 1);
  frame.data[0] = static_cast<uint8_t>(heartbeat.state);
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_heartbeat(const CanFrame& frame, Heartbeat& heartbeat) {
  if (const ProtocolStatus s = check_classic_data_frame(frame); s != ProtocolStatus::kOk) return s;
  if (frame.id <= kCobIdHeartbeatBase || frame.id > kCobIdHeartbeatBase + kMaxNodeId) {
    return ProtocolStatus::kWrongId;
  }
  if (frame.len != 1) return ProtocolStatus::kWrongLength;
  // Bit 7 is the node guarding toggle bit, which a heartbeat always sends as 0.
  if (!is_nmt_state(frame.data[0])) return ProtocolStatus::kBadEnum;
  heartbeat = Heartbeat{static_cast<uint8_t>(frame.id - kCobIdHeartbeatBase),
                        static_cast<NmtState>(frame.data[0])};
  return ProtocolStatus::kOk;
}

// ---- EMCY ----

ProtocolStatus encode_emcy(const Emcy& emcy, CanFrame& frame) {
  if (!is_valid_node_id(emcy.node_id)) return ProtocolStatus::kBadNodeId;
  if ((emcy.error_register & kErrorRegisterReserved) != 0) return ProtocolStatus::kReservedNonZero;
  start_classic_frame(frame, cob_id_emcy(emcy.node_id), 8);
  put_u16(&frame.data[0], emcy.error_code);
  frame.data[2] = emcy.error_register;
  for (int i = 0; i < 5; ++i) frame.data[3 + i] = emcy.manufacturer[i];
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_emcy(const CanFrame& frame, Emcy& emcy) {
  if (const ProtocolStatus s = check_classic_data_frame(frame); s != ProtocolStatus::kOk) return s;
  if (frame.id <= kCobIdEmcyBase || frame.id > kCobIdEmcyBase + kMaxNodeId) {
    return ProtocolStatus::kWrongId;
  }
  if (frame.len != 8) return ProtocolStatus::kWrongLength;
  if ((frame.data[2] & kErrorRegisterReserved) != 0) return ProtocolStatus::kReservedNonZero;
  Emcy out;
  out.node_id = static_cast<uint8_t>(frame.id - kCobIdEmcyBase);
  out.error_code = get_u16(&frame.data[0]);
  out.error_register = frame.data[2];
  for (int i = 0; i < 5; ++i) out.manufacturer[i] = frame.data[3 + i];
  emcy = out;
  return ProtocolStatus::kOk;
}

// ---- SDO ----

ProtocolStatus encode_sdo_request(const SdoRequest& request, CanFrame& frame) {
  if (!is_valid_node_id(request.node_id)) return ProtocolStatus::kBadNodeId;
  uint8_t cs = 0;
  uint32_t data = 0;
  switch (request.kind) {
    case SdoRequestKind::kDownload:
      if (request.size_bytes < 1 || request.size_bytes > 4) return ProtocolStatus::kOutOfRange;
      if ((request.value & ~value_mask(request.size_bytes)) != 0)
        return ProtocolStatus::kOutOfRange;
      cs = expedited_specifier(kCcsDownloadInitiate, request.size_bytes);
      data = request.value;
      break;
    case SdoRequestKind::kUpload:
      cs = static_cast<uint8_t>(kCcsUploadInitiate << 5);
      break;
    case SdoRequestKind::kAbort:
      cs = static_cast<uint8_t>(kCsAbort << 5);
      data = request.abort_code;
      break;
    default:
      return ProtocolStatus::kBadEnum;
  }
  start_classic_frame(frame, cob_id_sdo_rx(request.node_id), 8);
  frame.data[0] = cs;
  put_multiplexer(frame, request.index, request.subindex);
  put_u32(&frame.data[4], data);
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_sdo_request(const CanFrame& frame, SdoRequest& request) {
  SdoRequest out;
  if (const ProtocolStatus s = check_sdo_frame(frame, kCobIdSdoRxBase, out.node_id);
      s != ProtocolStatus::kOk) {
    return s;
  }
  out.index = get_u16(&frame.data[1]);
  out.subindex = frame.data[3];
  const uint8_t cs = frame.data[0];
  switch (cs >> 5) {
    case kCcsDownloadInitiate: {
      out.kind = SdoRequestKind::kDownload;
      if (const ProtocolStatus s = decode_expedited_data(frame, out.size_bytes, out.value);
          s != ProtocolStatus::kOk) {
        return s;
      }
      break;
    }
    case kCcsUploadInitiate:
      if ((cs & 0x1F) != 0 || !all_zero(&frame.data[4], 4)) return ProtocolStatus::kReservedNonZero;
      out.kind = SdoRequestKind::kUpload;
      break;
    case kCsAbort:
      if ((cs & 0x1F) != 0) return ProtocolStatus::kReservedNonZero;
      out.kind = SdoRequestKind::kAbort;
      out.abort_code = get_u32(&frame.data[4]);
      break;
    case 0:  // download segment
    case 3:  // upload segment
    case 5:  // block upload
    case 6:  // block download
      return ProtocolStatus::kUnsupported;
    default:
      return ProtocolStatus::kBadEnum;
  }
  request = out;
  return ProtocolStatus::kOk;
}

ProtocolStatus encode_sdo_response(const SdoResponse& response, CanFrame& frame) {
  if (!is_valid_node_id(response.node_id)) return ProtocolStatus::kBadNodeId;
  uint8_t cs = 0;
  uint32_t data = 0;
  switch (response.kind) {
    case SdoResponseKind::kDownloadConfirmed:
      cs = static_cast<uint8_t>(kScsDownloadInitiate << 5);
      break;
    case SdoResponseKind::kUploadData:
      if (response.size_bytes < 1 || response.size_bytes > 4) return ProtocolStatus::kOutOfRange;
      if ((response.value & ~value_mask(response.size_bytes)) != 0) {
        return ProtocolStatus::kOutOfRange;
      }
      cs = expedited_specifier(kScsUploadInitiate, response.size_bytes);
      data = response.value;
      break;
    case SdoResponseKind::kAbort:
      cs = static_cast<uint8_t>(kCsAbort << 5);
      data = response.abort_code;
      break;
    default:
      return ProtocolStatus::kBadEnum;
  }
  start_classic_frame(frame, cob_id_sdo_tx(response.node_id), 8);
  frame.data[0] = cs;
  put_multiplexer(frame, response.index, response.subindex);
  put_u32(&frame.data[4], data);
  return ProtocolStatus::kOk;
}

ProtocolStatus decode_sdo_response(const CanFrame& frame, SdoResponse& response) {
  SdoResponse out;
  if (const ProtocolStatus s = check_sdo_frame(frame, kCobIdSdoTxBase, out.node_id);
      s != ProtocolStatus::kOk) {
    return s;
  }
  out.index = get_u16(&frame.data[1]);
  out.subindex = frame.data[3];
  const uint8_t cs = frame.data[0];
  switch (cs >> 5) {
    case kScsDownloadInitiate:
      if ((cs & 0x1F) != 0 || !all_zero(&frame.data[4], 4)) return ProtocolStatus::kReservedNonZero;
      out.kind = SdoResponseKind::kDownloadConfirmed;
      break;
    case kScsUploadInitiate: {
      out.kind = SdoResponseKind::kUploadData;
      if (const ProtocolStatus s = decode_expedited_data(frame, out.size_bytes, out.value);
          s != ProtocolStatus::kOk) {
        return s;
      }
      break;
    }
    case kCsAbort:
      if ((cs & 0x1F) != 0) return ProtocolStatus::kReservedNonZero;
      out.kind = SdoResponseKind::kAbort;
      out.abort_code = get_u32(&frame.data[4]);
      break;
    case 0:  // upload segment
    case 1:  // download segment
    case 5:  // block download
    case 6:  // block upload
      return ProtocolStatus::kUnsupported;
    default:
      return ProtocolStatus::kBadEnum;
  }
  response = out;
  return ProtocolStatus::kOk;
}

}  // namespace hal::can
