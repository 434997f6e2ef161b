#pragma once
// The master's expedited SDO client (one transfer at a time per node) and the configuration
// plan each node gets before NMT start (hal/can/PROTOCOL.md, SDO). Pure: the caller sends the
// request frame, feeds what arrives and enforces the timeout.
#include <cstdint>
#include <span>

#include "hal/can/can_frame.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/protocol_status.hpp"

namespace hal::can {

enum class SdoOutcome : uint8_t {
  kIdle,           // no transfer
  kPending,        // request sent, no answer yet
  kConfirmed,      // the server confirmed the download / sent the upload data
  kAborted,        // the server aborted (abort_code())
  kProtocolError,  // an answer that is not one for this request (other object, bad frame)
  kTimeout,        // on_timeout() while pending
};
[[nodiscard]] const char* to_string(SdoOutcome outcome);

class SdoClient {
 public:
  // Encodes `request` into `frame` (COB 0x600 + node) and waits for its answer. Refused
  // (status returned, nothing pending) while a transfer is pending or for a bad request.
  [[nodiscard]] ProtocolStatus start(const SdoRequest& request, CanFrame& frame);
  // Any received frame: frames other than this server's SDO answers (COB 0x580 + node) are
  // ignored and the outcome stays kPending; an answer ends the transfer.
  SdoOutcome on_frame(const CanFrame& frame);
  // The caller's deadline passed while pending.
  void on_timeout();

  [[nodiscard]] SdoOutcome outcome() const { return outcome_; }
  [[nodiscard]] bool pending() const { return outcome_ == SdoOutcome::kPending; }
  [[nodiscard]] const SdoRequest& request() const { return request_; }
  [[nodiscard]] uint32_t abort_code() const { return abort_code_; }  // kAborted
  [[nodiscard]] uint32_t upload_value() const { return upload_value_; }

 private:
  SdoRequest request_{};
  SdoOutcome outcome_ = SdoOutcome::kIdle;
  uint32_t abort_code_ = 0;
  uint32_t upload_value_ = 0;
};

// Objects written at configuration (CiA 402 / CiA 301).
inline constexpr uint16_t kObjRatedTorque = 0x6076;            // :00 u32 mN m
inline constexpr uint16_t kObjSoftwarePositionLimit = 0x607D;  // :01 min, :02 max, i32 counts
inline constexpr uint16_t kObjFollowingErrorWindow = 0x6065;   // :00 u32 counts
inline constexpr uint16_t kObjProducerHeartbeat = 0x1017;      // :00 u16 ms
inline constexpr uint16_t kObjConsumerHeartbeat = 0x1016;      // :01 u32 node << 16 | ms
inline constexpr uint16_t kObjModesOfOperation = 0x6060;       // :00 i8
inline constexpr uint16_t kObjQuickStopOption = 0x605A;        // :00 i16
inline constexpr uint16_t kObjInterpolationPeriod = 0x60C2;    // :01 u8 value, :02 i8 exponent
inline constexpr uint16_t kObjSyncCounterOverflow = 0x1019;    // :00 u8

struct DriveSdoParams {
  uint8_t node_id = 0;
  uint32_t rated_torque_mNm = 0;
  int32_t position_min_counts = 0;
  int32_t position_max_counts = 0;
  uint32_t following_error_window_counts = 0;
  uint16_t producer_heartbeat_ms = 100;
  uint8_t consumer_node_id = 0x7F;  // the master
  uint16_t consumer_heartbeat_ms = 250;
  // CSP interpolation period = the master's cycle, in ms (0x60C2:01, with :02 = -3).
  uint8_t interpolation_period_ms = 5;
  // 6: the quick stop ramps down and the drive stays in Quick stop active, holding, which the
  // master's fault stop relies on (cia402.hpp, QuickStopBehaviour).
  int16_t quick_stop_option = 6;
};

inline constexpr int kDriveSdoPlanLength = 11;
inline constexpr int kSensorSdoPlanLength = 1;

// The drive's downloads in this order (rated torque, software limits min / max,
// following error window, quick stop option, interpolation period value / exponent, SYNC
// counter overflow, producer heartbeat, consumer heartbeat, modes of operation = CSP last).
// None of these may be left to the drive's defaults: a drive whose 0x1019 is 0 expects SYNC
// without the counter this master sends.
// Returns the count written, or -1 when `out` is too small or the node id is invalid.
[[nodiscard]] int drive_sdo_plan(const DriveSdoParams& params, std::span<SdoRequest> out);
// A sensor node's downloads: the producer heartbeat time only.
[[nodiscard]] int sensor_sdo_plan(uint8_t node_id, uint16_t producer_heartbeat_ms,
                                  std::span<SdoRequest> out);

}  // namespace hal::can
