#pragma once
// The one status type of the CAN protocol code (hal_can_protocol): every decoder, encoder and
// conversion says why it refused its input. Decoders never touch their output unless they
// return kOk; encoders never write a frame unless they return kOk. (The bus's own status,
// hal::can::CanStatus in socketcan_bus.hpp, is about sockets; this one is about content.)
#include <cstdint>

namespace hal::can {

enum class ProtocolStatus : uint8_t {
  kOk,
  kWrongId,          // the COB-ID is not the one this decoder expects (or the node id is wrong)
  kWrongLength,      // payload length differs from the protocol's exact length
  kNotFd,            // a PDO that arrived as a classic frame (PDOs are CAN FD frames)
  kNotClassic,       // a CiA 301 service (NMT, SYNC, heartbeat, EMCY, SDO) sent as CAN FD
  kBadFrameFormat,   // extended id, remote request or error frame where a data frame is due
  kReservedNonZero,  // a reserved byte or bit is not zero
  kOutOfRange,       // a value outside its range (counter, limits, quaternion norm, ...)
  kBadEnum,          // a code that is not one of the defined values (NMT state, mode, ...)
  kNonFinite,        // an encoder or conversion was given NaN or infinity
  kSaturated,        // a conversion clipped its value to the wire range (value written)
  kBadNodeId,        // node id outside 1..127 (or 0..127 where 0 means "all nodes")
  kUnsupported,      // a valid CiA 301 form this library does not implement (segmented SDO)
  kUnknownName,      // bus layout: no node with that name
  kUnknownNode,      // bus layout: no node with that (bus, node id)
  kUnknownBus,       // bus layout / budget: bus index outside 0..kBusCount - 1
  kBufferTooSmall,   // a caller-provided buffer cannot hold the result
};

[[nodiscard]] const char* to_string(ProtocolStatus status);

}  // namespace hal::can
