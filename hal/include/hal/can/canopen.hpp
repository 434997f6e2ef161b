#pragma once
// CiA 301 services over classic CAN frames, pure encode / decode (no socket, no heap): COB-IDs of
// the predefined connection set, NMT node control, SYNC with counter, heartbeat, EMCY and
// expedited SDO. Shared by the controller's CAN master (hal/) and the emulated nodes (sim/).
#include <array>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/protocol_status.hpp"

namespace hal::can {

// ---- COB-IDs (CiA 301 predefined connection set, 11-bit identifiers) ----------------------

inline constexpr uint8_t kMinNodeId = 1;
inline constexpr uint8_t kMaxNodeId = 127;

inline constexpr uint32_t kCobIdNmt = 0x000;
inline constexpr uint32_t kCobIdSync = 0x080;
inline constexpr uint32_t kCobIdEmcyBase = 0x080;
inline constexpr uint32_t kCobIdTpdo1Base = 0x180;
inline constexpr uint32_t kCobIdRpdo1Base = 0x200;
inline constexpr uint32_t kCobIdSdoTxBase = 0x580;  // server -> client (the node answers)
inline constexpr uint32_t kCobIdSdoRxBase = 0x600;  // client -> server (the master asks)
inline constexpr uint32_t kCobIdHeartbeatBase = 0x700;

[[nodiscard]] constexpr bool is_valid_node_id(int node_id) {
  return node_id >= kMinNodeId && node_id <= kMaxNodeId;
}
[[nodiscard]] constexpr uint32_t cob_id_emcy(uint8_t node_id) { return kCobIdEmcyBase + node_id; }
[[nodiscard]] constexpr uint32_t cob_id_tpdo1(uint8_t node_id) { return kCobIdTpdo1Base + node_id; }
[[nodiscard]] constexpr uint32_t cob_id_rpdo1(uint8_t node_id) { return kCobIdRpdo1Base + node_id; }
[[nodiscard]] constexpr uint32_t cob_id_sdo_tx(uint8_t node_id) {
  return kCobIdSdoTxBase + node_id;
}
[[nodiscard]] constexpr uint32_t cob_id_sdo_rx(uint8_t node_id) {
  return kCobIdSdoRxBase + node_id;
}
[[nodiscard]] constexpr uint32_t cob_id_heartbeat(uint8_t node_id) {
  return kCobIdHeartbeatBase + node_id;
}

// What an 11-bit COB-ID is in the predefined connection set (function code = id bits 10..7).
enum class CobIdKind : uint8_t {
  kNmt,
  kSync,
  kEmcy,
  kTime,
  kTpdo1,
  kRpdo1,
  kTpdo2,
  kRpdo2,
  kTpdo3,
  kRpdo3,
  kTpdo4,
  kRpdo4,
  kSdoTx,
  kSdoRx,
  kHeartbeat,
  kUnknown,  // not in the predefined set, or a node-specific function with node id 0
};

struct CobIdClass {
  CobIdKind kind = CobIdKind::kUnknown;
  uint8_t node_id = 0;  // 1..127 for node-specific functions, 0 for NMT / SYNC / TIME
};

[[nodiscard]] CobIdClass classify_cob_id(uint32_t cob_id);
[[nodiscard]] const char* to_string(CobIdKind kind);

// ---- NMT node control (COB-ID 0x000, 2 bytes: command specifier, node id; 0 = all nodes) ----

enum class NmtCommand : uint8_t {
  kStartRemoteNode = 0x01,
  kStopRemoteNode = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

inline constexpr uint8_t kNmtAllNodes = 0;

struct NmtMessage {
  NmtCommand command = NmtCommand::kEnterPreOperational;
  uint8_t node_id = kNmtAllNodes;  // 0 addresses every node
};

[[nodiscard]] ProtocolStatus encode_nmt(const NmtMessage& message, CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_nmt(const CanFrame& frame, NmtMessage& message);
// True when an NMT message addresses `node_id` (directly or through node id 0).
[[nodiscard]] constexpr bool nmt_addresses(const NmtMessage& message, uint8_t node_id) {
  return message.node_id == kNmtAllNodes || message.node_id == node_id;
}

// NMT states as carried by the heartbeat (CiA 301; 0x00 is the boot-up message).
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

[[nodiscard]] const char* to_string(NmtCommand command);
[[nodiscard]] const char* to_string(NmtState state);

// The NMT slave state machine: the state after `command` (Initialisation is not observable on
// the bus: a reset goes through it and comes out with a boot-up then pre-operational).
[[nodiscard]] NmtState nmt_state_after(NmtState state, NmtCommand command);

// ---- SYNC (COB-ID 0x080, 1 byte: counter 1..240) ---------------------------------------------

// Synchronous counter overflow value (object 0x1019), as fixed by hal/can/PROTOCOL.md.
inline constexpr uint8_t kSyncCounterOverflow = 240;

[[nodiscard]] constexpr bool is_valid_sync_counter(int counter) {
  return counter >= 1 && counter <= kSyncCounterOverflow;
}
// 1, 2, ..., 240, 1, ... (CiA 301: the counter restarts at 1 after the overflow value).
[[nodiscard]] constexpr uint8_t next_sync_counter(uint8_t counter) {
  return counter >= kSyncCounterOverflow ? uint8_t{1} : static_cast<uint8_t>(counter + 1);
}

[[nodiscard]] ProtocolStatus encode_sync(uint8_t counter, CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_sync(const CanFrame& frame, uint8_t& counter);

// ---- Heartbeat (COB-ID 0x700 + node id, 1 byte: NMT state) ----------------------------------

inline constexpr int64_t kHeartbeatProducerPeriod_ms = 100;
inline constexpr int64_t kHeartbeatConsumerTimeout_ms = 250;

struct Heartbeat {
  uint8_t node_id = 0;
  NmtState state = NmtState::kBootUp;
};

[[nodiscard]] ProtocolStatus encode_heartbeat(const Heartbeat& heartbeat, CanFrame& frame);
// Accepts a heartbeat of any node (the node id is taken from the COB-ID).
[[nodiscard]] ProtocolStatus decode_heartbeat(const CanFrame& frame, Heartbeat& heartbeat);

// ---- EMCY (COB-ID 0x080 + node id, 8 bytes) ---------------------------------------------------

// Error codes used by this project (CiA 301 table 21 / CiA 402 error codes).
inline constexpr uint16_t kEmcyErrorResetOrNoError = 0x0000;
inline constexpr uint16_t kEmcyGenericError = 0x1000;
inline constexpr uint16_t kEmcyContinuousOverCurrent = 0x2310;
inline constexpr uint16_t kEmcyDcLinkOverVoltage = 0x3210;
inline constexpr uint16_t kEmcyExcessTemperatureDevice = 0x4210;
inline constexpr uint16_t kEmcyCommunication = 0x8100;
inline constexpr uint16_t kEmcyHeartbeatError = 0x8130;
inline constexpr uint16_t kEmcyPdoLengthError = 0x8210;
inline constexpr uint16_t kEmcyFollowingError = 0x8611;

// Error register (object 0x1001) bits; bit 6 is reserved and must be 0.
enum ErrorRegisterBits : uint8_t {
  kErrorRegisterGeneric = 1u << 0,
  kErrorRegisterCurrent = 1u << 1,
  kErrorRegisterVoltage = 1u << 2,
  kErrorRegisterTemperature = 1u << 3,
  kErrorRegisterCommunication = 1u << 4,
  kErrorRegisterDeviceProfile = 1u << 5,
  kErrorRegisterReserved = 1u << 6,
  kErrorRegisterManufacturer = 1u << 7,
};

struct Emcy {
  uint8_t node_id = 0;
  uint16_t error_code = kEmcyErrorResetOrNoError;
  uint8_t error_register = 0;
  std::array<uint8_t, 5> manufacturer{};  // e.g. the faulting value, little endian
};

[[nodiscard]] ProtocolStatus encode_emcy(const Emcy& emcy, CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_emcy(const CanFrame& frame, Emcy& emcy);

// ---- Expedited SDO (client rx 0x600 + id, server tx 0x580 + id, always 8 bytes) ----------------

// Abort codes (CiA 301 table 22) the emulated nodes and the master use.
inline constexpr uint32_t kSdoAbortToggleBit = 0x05030000;
inline constexpr uint32_t kSdoAbortTimeout = 0x05040000;
inline constexpr uint32_t kSdoAbortBadCommandSpecifier = 0x05040001;
inline constexpr uint32_t kSdoAbortUnsupportedAccess = 0x06010000;
inline constexpr uint32_t kSdoAbortWriteOnly = 0x06010001;
inline constexpr uint32_t kSdoAbortReadOnly = 0x06010002;
inline constexpr uint32_t kSdoAbortNoObject = 0x06020000;
inline constexpr uint32_t kSdoAbortLengthMismatch = 0x06070010;
inline constexpr uint32_t kSdoAbortNoSubindex = 0x06090011;
inline constexpr uint32_t kSdoAbortInvalidValue = 0x06090030;
inline constexpr uint32_t kSdoAbortValueTooHigh = 0x06090031;
inline constexpr uint32_t kSdoAbortValueTooLow = 0x06090032;
inline constexpr uint32_t kSdoAbortGeneral = 0x08000000;
inline constexpr uint32_t kSdoAbortDeviceState = 0x08000022;

enum class SdoRequestKind : uint8_t {
  kDownload,  // write `size_bytes` (1..4) bytes of `value` to index:subindex
  kUpload,    // read index:subindex
  kAbort,     // the client aborts the transfer with `abort_code`
};

struct SdoRequest {
  uint8_t node_id = 0;  // the server addressed (from the COB-ID)
  SdoRequestKind kind = SdoRequestKind::kUpload;
  uint16_t index = 0;
  uint8_t subindex = 0;
  uint8_t size_bytes = 0;  // download: 1..4; otherwise 0
  uint32_t value = 0;      // download: the value, little endian in bytes 4..7
  uint32_t abort_code = 0;
};

enum class SdoResponseKind : uint8_t {
  kDownloadConfirmed,  // the server wrote the value
  kUploadData,         // the server sends `size_bytes` (1..4) bytes of `value`
  kAbort,              // the server refused with `abort_code`
};

struct SdoResponse {
  uint8_t node_id = 0;  // the server answering (from the COB-ID)
  SdoResponseKind kind = SdoResponseKind::kDownloadConfirmed;
  uint16_t index = 0;
  uint8_t subindex = 0;
  uint8_t size_bytes = 0;
  uint32_t value = 0;
  uint32_t abort_code = 0;
};

// Byte 0 (command specifier). Expedited transfers with the size indicated (e = 1, s = 1):
// download request 0x23 / 0x27 / 0x2B / 0x2F for 4 / 3 / 2 / 1 bytes (n = 4 - size in bits 3..2),
// download response 0x60, upload request 0x40, upload response 0x43 / 0x47 / 0x4B / 0x4F, abort
// 0x80. Bytes 1..2 index (little endian), byte 3 subindex, bytes 4..7 data / abort code. Bytes
// beyond the data are sent as 0 and checked to be 0.
[[nodiscard]] ProtocolStatus encode_sdo_request(const SdoRequest& request, CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_sdo_request(const CanFrame& frame, SdoRequest& request);
[[nodiscard]] ProtocolStatus encode_sdo_response(const SdoResponse& response, CanFrame& frame);
[[nodiscard]] ProtocolStatus decode_sdo_response(const CanFrame& frame, SdoResponse& response);

// Checks shared by all CiA 301 decoders: a classic 11-bit data frame.
[[nodiscard]] ProtocolStatus check_classic_data_frame(const CanFrame& frame);

}  // namespace hal::can
