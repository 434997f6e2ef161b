#include "hal/can/sdo_client.hpp"

#include "hal/can/pdo.hpp"

namespace hal::can {

const char* to_string(SdoOutcome outcome) {
  switch (outcome) {
    case SdoOutcome::kIdle:
      return "idle";
    case SdoOutcome::kPending:
      return "pending";
    case SdoOutcome::kConfirmed:
      return "confirmed";
    case SdoOutcome::kAborted:
      return "aborted";
    case SdoOutcome::kProtocolError:
      return "protocol error";
    case SdoOutcome::kTimeout:
      return "timeout";
  }
  return "?";
}

ProtocolStatus SdoClient::start(const SdoRequest& request, CanFrame& frame) {
  if (pending()) return ProtocolStatus::kUnsupported;
  CanFrame f;
  if (const ProtocolStatus s = encode_sdo_request(request, f); s != ProtocolStatus::kOk) return s;
  frame = f;
  request_ = request;
  outcome_ = SdoOutcome::kPending;
  abort_code_ = 0;
  upload_value_ = 0;
  return ProtocolStatus::kOk;
}

SdoOutcome SdoClient::on_frame(const CanFrame& frame) {
  if (!pending()) return outcome_;
  if (frame.is_error() || (frame.flags & CanFrame::kExtended) != 0 ||
      frame.id != cob_id_sdo_tx(request_.node_id)) {
    return outcome_;  // not this server's answer
  }
  SdoResponse r;
  if (decode_sdo_response(frame, r) != ProtocolStatus::kOk) {
    outcome_ = SdoOutcome::kProtocolError;
    return outcome_;
  }
  const bool same_object = r.index == request_.index && r.subindex == request_.subindex;
  if (r.kind == SdoResponseKind::kAbort) {
    // An abort for another object is still the server refusing this transfer (CiA 301: one
    // transfer per server at a time); keep the code either way.
    abort_code_ = r.abort_code;
    outcome_ = same_object ? SdoOutcome::kAborted : SdoOutcome::kProtocolError;
    return outcome_;
  }
  const bool kind_ok =
      (request_.kind == SdoRequestKind::kDownload &&
       r.kind == SdoResponseKind::kDownloadConfirmed) ||
      (request_.kind == SdoRequestKind::kUpload && r.kind == SdoResponseKind::kUploadData);
  if (!same_object || !kind_ok) {
    outcome_ = SdoOutcome::kProtocolError;
    return outcome_;
  }
  upload_value_ = r.value;
  outcome_ = SdoOutcome::kConfirmed;
  return outcome_;
}

void SdoClient::on_timeout() {
  if (pending()) outcome_ = SdoOutcome::kTimeout;
}

namespace {

SdoRequest download(uint8_t node, uint16_t index, uint8_t sub, uint8_t size, uint32_t value) {
  SdoRequest r;
  r.node_id = node;
  r.kind = SdoRequestKind::kDownload;
  r.index = index;
  r.subindex = sub;
  r.size_bytes = size;
  r.value = value;
  return r;
}

}  // namespace

int drive_sdo_plan(const DriveSdoParams& p, std::span<SdoRequest> out) {
  if (!is_valid_node_id(p.node_id) || out.size() < kDriveSdoPlanLength) return -1;
  const uint8_t n = p.node_id;
  out[0] = download(n, kObjRatedTorque, 0, 4, p.rated_torque_mNm);
  out[1] =
      download(n, kObjSoftwarePositionLimit, 1, 4, static_cast<uint32_t>(p.position_min_counts));
  out[2] =
      download(n, kObjSoftwarePositionLimit, 2, 4, static_cast<uint32_t>(p.position_max_counts));
  out[3] = download(n, kObjFollowingErrorWindow, 0, 4, p.following_error_window_counts);
  out[4] = download(n, kObjQuickStopOption, 0, 2,
                    static_cast<uint16_t>(p.quick_stop_option));  // i16, two's complement
  out[5] = download(n, kObjInterpolationPeriod, 1, 1, p.interpolation_period_ms);
  out[6] = download(n, kObjInterpolationPeriod, 2, 1, static_cast<uint8_t>(int8_t{-3}));
  out[7] = download(n, kObjSyncCounterOverflow, 0, 1, kSyncCounterOverflow);
  out[8] = download(n, kObjProducerHeartbeat, 0, 2, p.producer_heartbeat_ms);
  out[9] = download(n, kObjConsumerHeartbeat, 1, 4,
                    (static_cast<uint32_t>(p.consumer_node_id) << 16) | p.consumer_heartbeat_ms);
  out[10] = download(n, kObjModesOfOperation, 0, 1, kModeCyclicSynchronousPosition);
  return kDriveSdoPlanLength;
}

int sensor_sdo_plan(uint8_t node_id, uint16_t producer_heartbeat_ms, std::span<SdoRequest> out) {
  if (!is_valid_node_id(node_id) || out.size() < kSensorSdoPlanLength) return -1;
  out[0] = download(node_id, kObjProducerHeartbeat, 0, 2, producer_heartbeat_ms);
  return kSensorSdoPlanLength;
}

}  // namespace hal::can
