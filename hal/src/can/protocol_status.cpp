#include "hal/can/protocol_status.hpp"

namespace hal::can {

const char* to_string(ProtocolStatus status) {
  switch (status) {
    case ProtocolStatus::kOk:
      return "ok";
    case ProtocolStatus::kWrongId:
      return "wrong COB-ID";
    case ProtocolStatus::kWrongLength:
      return "wrong payload length";
    case ProtocolStatus::kNotFd:
      return "PDO not sent as CAN FD frame";
    case ProtocolStatus::kNotClassic:
      return "CiA 301 service not sent as classic frame";
    case ProtocolStatus::kBadFrameFormat:
      return "extended, remote or error frame";
    case ProtocolStatus::kReservedNonZero:
      return "reserved bits not zero";
    case ProtocolStatus::kOutOfRange:
      return "value out of range";
    case ProtocolStatus::kBadEnum:
      return "undefined code";
    case ProtocolStatus::kNonFinite:
      return "non-finite value";
    case ProtocolStatus::kSaturated:
      return "value saturated to the wire range";
    case ProtocolStatus::kBadNodeId:
      return "node id out of range";
    case ProtocolStatus::kUnsupported:
      return "unsupported protocol form";
    case ProtocolStatus::kUnknownName:
      return "unknown node name";
    case ProtocolStatus::kUnknownBus:
      return "unknown bus";
    case ProtocolStatus::kUnknownNode:
      return "unknown bus / node id";
    case ProtocolStatus::kBufferTooSmall:
      return "buffer too small";
  }
  return "unknown status";
}

}  // namespace hal::can
