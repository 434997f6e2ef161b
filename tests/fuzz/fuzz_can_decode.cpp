// libFuzzer target: every decoder of hal_can_protocol on arbitrary frames. Input bytes:
// [0..1] identifier (little endian, 11 bits used unless the extended flag is set, then 29),
// [2] flags (CanFrame::Flags), [3] length (mod 65), then the payload. A crash, a sanitizer
// report or a broken property (below) is a failure.
//
// Property: a frame a decoder accepts is re-encoded by the matching encoder to the very same
// id and payload (decoders accept nothing an encoder would not produce).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/can/bus_budget.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"

namespace {

using namespace hal::can;

void require(bool condition) {
  if (!condition) __builtin_trap();
}

void require_same_frame(const CanFrame& received, const CanFrame& encoded) {
  require(received.id == encoded.id);
  require(received.len == encoded.len);
  require(received.is_fd() == encoded.is_fd());
  require(std::memcmp(received.data.data(), encoded.data.data(), received.len) == 0);
}

void check_classic(const CanFrame& f) {
  CanFrame out;
  NmtMessage nmt;
  if (decode_nmt(f, nmt) == ProtocolStatus::kOk) {
    require(encode_nmt(nmt, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
  uint8_t counter = 0;
  if (decode_sync(f, counter) == ProtocolStatus::kOk) {
    require(is_valid_sync_counter(counter));
    require(encode_sync(counter, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
  Heartbeat hb;
  if (decode_heartbeat(f, hb) == ProtocolStatus::kOk) {
    require(encode_heartbeat(hb, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
  Emcy emcy;
  if (decode_emcy(f, emcy) == ProtocolStatus::kOk) {
    require(encode_emcy(emcy, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
  SdoRequest request;
  if (decode_sdo_request(f, request) == ProtocolStatus::kOk) {
    require(encode_sdo_request(request, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
  SdoResponse response;
  if (decode_sdo_response(f, response) == ProtocolStatus::kOk) {
    require(encode_sdo_response(response, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
  }
}

void check_pdos(const CanFrame& f) {
  CanFrame out;
  const CobIdClass c = classify_cob_id(f.id);
  // The node id the frame claims, and a tight and an open set of limits.
  const uint8_t node = c.node_id != 0 ? c.node_id : 1;
  DriveLimits tight;
  (void)make_drive_limits(-1.0, 1.0, 0.05, 10.0, 3000, tight);
  for (const DriveLimits& limits : {DriveLimits{}, tight}) {
    DriveRpdo1 r;
    if (decode_drive_rpdo1(f, node, limits, r) == ProtocolStatus::kOk) {
      require(r.target_position_counts >= limits.position_min_counts &&
              r.target_position_counts <= limits.position_max_counts);
      require(encode_drive_rpdo1(node, r, out) == ProtocolStatus::kOk);
      require_same_frame(f, out);
      double unused = counts_to_radians(r.target_position_counts) +
                      per_mille_to_torque_Nm(r.torque_offset_per_mille, 100.0);
      (void)unused;
    }
    DriveTpdo1 t;
    if (decode_drive_tpdo1(f, node, limits, t) == ProtocolStatus::kOk) {
      Cia402State state;
      require(decode_statusword(t.statusword, state) == ProtocolStatus::kOk);
      require(encode_drive_tpdo1(node, t, out) == ProtocolStatus::kOk);
      require_same_frame(f, out);
    }
  }
  for (const FtSensorRange& range : {FtSensorRange{}, FtSensorRange{1000, 1000}}) {
    FtTpdo1 ft;
    if (decode_ft_tpdo1(f, range, ft) == ProtocolStatus::kOk) {
      require(encode_ft_tpdo1(ft, out) == ProtocolStatus::kOk);
      require_same_frame(f, out);
      std::array<double, 3> force{}, torque{};
      get_ft_si(ft, force, torque);
    }
  }
  ImuTpdo1 imu;
  if (decode_imu_tpdo1(f, ImuRange{}, imu) == ProtocolStatus::kOk) {
    require(encode_imu_tpdo1(imu, out) == ProtocolStatus::kOk);
    require_same_frame(f, out);
    std::array<double, 4> q{};
    std::array<double, 3> w{}, a{};
    get_imu_si(imu, q, w, a);
  }
}

void check_state_machine(const CanFrame& f) {
  if (f.len < 4) return;
  const uint16_t word = static_cast<uint16_t>(f.data[0] | (f.data[1] << 8));
  const uint16_t previous = static_cast<uint16_t>(f.data[2] | (f.data[3] << 8));
  Cia402State state;
  if (decode_statusword(word, state) == ProtocolStatus::kOk) {
    Cia402Drive drive;
    drive.state = state;
    drive.previous_controlword = previous;
    (void)apply_controlword(drive, word);
    Cia402State back;
    require(decode_statusword(statusword_for(drive.state, {}), back) == ProtocolStatus::kOk);
    require(back == drive.state);
    (void)controlword_towards_operation_enabled(state, previous,
                                                QuickStopBehaviour::kStayInQuickStop);
  }
  NodeEntry entry;
  (void)find_node(f.data[0] & 7, f.data[1], entry);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  if (size < 4) return 0;
  CanFrame f;
  f.id = static_cast<uint32_t>(bytes[0] | (bytes[1] << 8));
  f.flags = static_cast<uint8_t>(bytes[2] & 0x1F);
  f.id &= (f.flags & CanFrame::kExtended) != 0 ? 0x1FFFFFFFu : 0x7FFu;
  f.len = static_cast<uint8_t>(bytes[3] % (kMaxFdPayload + 1));
  const size_t payload = size - 4 < f.len ? size - 4 : f.len;
  std::memcpy(f.data.data(), bytes + 4, payload);
  check_classic(f);
  check_pdos(f);
  check_state_machine(f);
  (void)fd_frame_worst_case_bits(f.len, (f.flags & CanFrame::kBrs) != 0);
  (void)classic_frame_worst_case_bits(f.len % 9);
  return 0;
}
