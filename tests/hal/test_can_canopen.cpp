// CiA 301 services (hal/can/canopen.hpp): COB-IDs, NMT, SYNC, heartbeat, EMCY and expedited
// SDO against byte layouts written by hand from CiA 301 and hal/can/PROTOCOL.md.
#include <gtest/gtest.h>

#include "hal/can/canopen.hpp"
#include "test_can_util.hpp"

namespace {

using namespace hal::can;
using can_test::expect_payload;
using can_test::for_each_single_corruption;
using can_test::frame_of;

TEST(CanOpenCobId, PredefinedConnectionSetFunctions) {
  EXPECT_EQ(cob_id_emcy(5), 0x085u);
  EXPECT_EQ(cob_id_tpdo1(0x30), 0x1B0u);
  EXPECT_EQ(cob_id_rpdo1(11), 0x20Bu);
  EXPECT_EQ(cob_id_sdo_tx(2), 0x582u);
  EXPECT_EQ(cob_id_sdo_rx(2), 0x602u);
  EXPECT_EQ(cob_id_heartbeat(0x7F), 0x77Fu);
}

TEST(CanOpenCobId, ClassifiesEveryElevenBitId) {
  // Function code (id bits 10..7) -> kind, from CiA 301's predefined connection set.
  struct Expected {
    uint32_t function_code;
    CobIdKind kind;
  };
  const Expected table[] = {
      {0x1, CobIdKind::kEmcy},  {0x3, CobIdKind::kTpdo1}, {0x4, CobIdKind::kRpdo1},
      {0x5, CobIdKind::kTpdo2}, {0x6, CobIdKind::kRpdo2}, {0x7, CobIdKind::kTpdo3},
      {0x8, CobIdKind::kRpdo3}, {0x9, CobIdKind::kTpdo4}, {0xA, CobIdKind::kRpdo4},
      {0xB, CobIdKind::kSdoTx}, {0xC, CobIdKind::kSdoRx}, {0xE, CobIdKind::kHeartbeat},
  };
  for (uint32_t id = 0; id <= 0x7FF; ++id) {
    const CobIdClass c = classify_cob_id(id);
    CobIdKind expected = CobIdKind::kUnknown;
    uint8_t expected_node = 0;
    if (id == 0x000) {
      expected = CobIdKind::kNmt;
    } else if (id == 0x080) {
      expected = CobIdKind::kSync;
    } else if (id == 0x100) {
      expected = CobIdKind::kTime;
    } else if ((id & 0x7F) != 0) {
      for (const Expected& e : table) {
        if (e.function_code == id >> 7) {
          expected = e.kind;
          expected_node = static_cast<uint8_t>(id & 0x7F);
        }
      }
    }
    ASSERT_EQ(c.kind, expected) << std::hex << id;
    ASSERT_EQ(c.node_id, expected_node) << std::hex << id;
  }
  EXPECT_EQ(classify_cob_id(0x800).kind, CobIdKind::kUnknown);  // not an 11-bit id
}

TEST(CanOpenNmt, EncodesCommandAndNode) {
  CanFrame f;
  ASSERT_EQ(encode_nmt({NmtCommand::kStartRemoteNode, 5}, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x000u);
  EXPECT_EQ(f.flags, 0);
  expect_payload(f, {0x01, 0x05});
  ASSERT_EQ(encode_nmt({NmtCommand::kStopRemoteNode, 0x7F}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x02, 0x7F});
  ASSERT_EQ(encode_nmt({NmtCommand::kEnterPreOperational, 0}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x80, 0x00});
  ASSERT_EQ(encode_nmt({NmtCommand::kResetNode, 0}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x81, 0x00});
  ASSERT_EQ(encode_nmt({NmtCommand::kResetCommunication, 3}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x82, 0x03});
  EXPECT_EQ(encode_nmt({NmtCommand::kResetNode, 0x80}, f), ProtocolStatus::kBadNodeId);
  EXPECT_EQ(encode_nmt({static_cast<NmtCommand>(0x03), 1}, f), ProtocolStatus::kBadEnum);
}

TEST(CanOpenNmt, DecodesAndRejects) {
  NmtMessage m{NmtCommand::kStopRemoteNode, 9};
  ASSERT_EQ(decode_nmt(frame_of(0x000, 0, {0x81, 0x00}), m), ProtocolStatus::kOk);
  EXPECT_EQ(m.command, NmtCommand::kResetNode);
  EXPECT_EQ(m.node_id, 0);
  EXPECT_TRUE(nmt_addresses(m, 17));
  ASSERT_EQ(decode_nmt(frame_of(0x000, 0, {0x01, 0x04}), m), ProtocolStatus::kOk);
  EXPECT_TRUE(nmt_addresses(m, 4));
  EXPECT_FALSE(nmt_addresses(m, 5));

  const NmtMessage before = m;
  EXPECT_EQ(decode_nmt(frame_of(0x000, 0, {0x03, 0x04}), m), ProtocolStatus::kBadEnum);
  EXPECT_EQ(decode_nmt(frame_of(0x000, 0, {0x01, 0x80}), m), ProtocolStatus::kBadNodeId);
  EXPECT_EQ(decode_nmt(frame_of(0x000, 0, {0x01}), m), ProtocolStatus::kWrongLength);
  EXPECT_EQ(decode_nmt(frame_of(0x001, 0, {0x01, 0x04}), m), ProtocolStatus::kWrongId);
  EXPECT_EQ(decode_nmt(frame_of(0x000, CanFrame::kFd, {0x01, 0x04}), m),
            ProtocolStatus::kNotClassic);
  EXPECT_EQ(decode_nmt(frame_of(0x000, CanFrame::kRemote, {0x01, 0x04}), m),
            ProtocolStatus::kBadFrameFormat);
  EXPECT_EQ(decode_nmt(frame_of(0x000, CanFrame::kExtended, {0x01, 0x04}), m),
            ProtocolStatus::kBadFrameFormat);
  EXPECT_EQ(m.command, before.command);
  EXPECT_EQ(m.node_id, before.node_id);
}

TEST(CanOpenNmt, SlaveStateMachine) {
  EXPECT_EQ(nmt_state_after(NmtState::kPreOperational, NmtCommand::kStartRemoteNode),
            NmtState::kOperational);
  EXPECT_EQ(nmt_state_after(NmtState::kOperational, NmtCommand::kStopRemoteNode),
            NmtState::kStopped);
  EXPECT_EQ(nmt_state_after(NmtState::kStopped, NmtCommand::kEnterPreOperational),
            NmtState::kPreOperational);
  EXPECT_EQ(nmt_state_after(NmtState::kOperational, NmtCommand::kResetNode),
            NmtState::kPreOperational);
  EXPECT_EQ(nmt_state_after(NmtState::kStopped, NmtCommand::kResetCommunication),
            NmtState::kPreOperational);
}

TEST(CanOpenSync, CounterWrapsAtOverflowValue) {
  EXPECT_EQ(next_sync_counter(1), 2);
  EXPECT_EQ(next_sync_counter(239), 240);
  EXPECT_EQ(next_sync_counter(240), 1);
  // One period visits 1..240 once each.
  bool seen[256] = {};
  uint8_t c = 1;
  for (int i = 0; i < 240; ++i) {
    ASSERT_FALSE(seen[c]);
    seen[c] = true;
    c = next_sync_counter(c);
  }
  EXPECT_EQ(c, 1);
  EXPECT_FALSE(seen[0]);
}

TEST(CanOpenSync, EncodeDecode) {
  CanFrame f;
  ASSERT_EQ(encode_sync(240, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x080u);
  expect_payload(f, {0xF0});
  EXPECT_EQ(encode_sync(0, f), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(encode_sync(241, f), ProtocolStatus::kOutOfRange);
  uint8_t counter = 77;
  ASSERT_EQ(decode_sync(frame_of(0x080, 0, {0x01}), counter), ProtocolStatus::kOk);
  EXPECT_EQ(counter, 1);
  counter = 77;
  EXPECT_EQ(decode_sync(frame_of(0x080, 0, {0x00}), counter), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(decode_sync(frame_of(0x080, 0, {0xF1}), counter), ProtocolStatus::kOutOfRange);
  EXPECT_EQ(decode_sync(frame_of(0x080, 0, {}), counter), ProtocolStatus::kWrongLength);
  EXPECT_EQ(decode_sync(frame_of(0x081, 0, {0x05}), counter), ProtocolStatus::kWrongId);
  EXPECT_EQ(counter, 77);
}

TEST(CanOpenHeartbeat, EncodeDecode) {
  CanFrame f;
  ASSERT_EQ(encode_heartbeat({0x7F, NmtState::kOperational}, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x77Fu);
  expect_payload(f, {0x05});
  ASSERT_EQ(encode_heartbeat({3, NmtState::kBootUp}, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x703u);
  expect_payload(f, {0x00});
  ASSERT_EQ(encode_heartbeat({3, NmtState::kPreOperational}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x7F});
  ASSERT_EQ(encode_heartbeat({3, NmtState::kStopped}, f), ProtocolStatus::kOk);
  expect_payload(f, {0x04});
  EXPECT_EQ(encode_heartbeat({0, NmtState::kStopped}, f), ProtocolStatus::kBadNodeId);

  Heartbeat h;
  ASSERT_EQ(decode_heartbeat(frame_of(0x730, 0, {0x7F}), h), ProtocolStatus::kOk);
  EXPECT_EQ(h.node_id, 0x30);
  EXPECT_EQ(h.state, NmtState::kPreOperational);
  EXPECT_EQ(decode_heartbeat(frame_of(0x730, 0, {0x06}), h), ProtocolStatus::kBadEnum);
  EXPECT_EQ(decode_heartbeat(frame_of(0x730, 0, {0x85}), h), ProtocolStatus::kBadEnum);  // toggle
  EXPECT_EQ(decode_heartbeat(frame_of(0x700, 0, {0x05}), h), ProtocolStatus::kWrongId);
  EXPECT_EQ(decode_heartbeat(frame_of(0x730, 0, {0x05, 0x00}), h), ProtocolStatus::kWrongLength);
  EXPECT_EQ(h.node_id, 0x30);
}

TEST(CanOpenEmcy, EncodeDecode) {
  CanFrame f;
  Emcy e;
  e.node_id = 3;
  e.error_code = kEmcyFollowingError;
  e.error_register = kErrorRegisterGeneric | kErrorRegisterDeviceProfile;
  e.manufacturer = {1, 2, 3, 4, 5};
  ASSERT_EQ(encode_emcy(e, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x083u);
  expect_payload(f, {0x11, 0x86, 0x21, 1, 2, 3, 4, 5});
  e.error_register = 0x40;
  EXPECT_EQ(encode_emcy(e, f), ProtocolStatus::kReservedNonZero);

  Emcy d;
  ASSERT_EQ(decode_emcy(frame_of(0x0B0, 0, {0x10, 0x23, 0x03, 0, 0, 0, 0, 9}), d),
            ProtocolStatus::kOk);
  EXPECT_EQ(d.node_id, 0x30);
  EXPECT_EQ(d.error_code, 0x2310);
  EXPECT_EQ(d.error_register, 0x03);
  EXPECT_EQ(d.manufacturer[4], 9);
  EXPECT_EQ(decode_emcy(frame_of(0x0B0, 0, {0x10, 0x23, 0x43, 0, 0, 0, 0, 9}), d),
            ProtocolStatus::kReservedNonZero);
  EXPECT_EQ(decode_emcy(frame_of(0x0B0, 0, {0x10, 0x23, 0x03}), d), ProtocolStatus::kWrongLength);
  EXPECT_EQ(decode_emcy(frame_of(0x080, 0, {0, 0, 0, 0, 0, 0, 0, 0}), d), ProtocolStatus::kWrongId);
  EXPECT_EQ(d.error_code, 0x2310);
}

TEST(CanOpenSdo, ExpeditedDownloadRequestLayouts) {
  CanFrame f;
  SdoRequest r;
  r.node_id = 2;
  r.kind = SdoRequestKind::kDownload;
  r.index = 0x6076;  // rated torque, u32 mN m: 100 N m = 100000 = 0x000186A0
  r.subindex = 0;
  r.size_bytes = 4;
  r.value = 100000;
  ASSERT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x602u);
  expect_payload(f, {0x23, 0x76, 0x60, 0x00, 0xA0, 0x86, 0x01, 0x00});
  r.index = 0x1017;  // producer heartbeat time 100 ms, u16
  r.size_bytes = 2;
  r.value = 100;
  ASSERT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOk);
  expect_payload(f, {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00});
  r.index = 0x6060;  // modes of operation = 8 (CSP), i8
  r.size_bytes = 1;
  r.value = 8;
  ASSERT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOk);
  expect_payload(f, {0x2F, 0x60, 0x60, 0x00, 0x08, 0x00, 0x00, 0x00});
  r.index = 0x607D;  // software position limit, max (sub 2), 3-byte form for the layout
  r.subindex = 2;
  r.size_bytes = 3;
  r.value = 0x00ABCDEF;
  ASSERT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOk);
  expect_payload(f, {0x27, 0x7D, 0x60, 0x02, 0xEF, 0xCD, 0xAB, 0x00});
  r.value = 0x01ABCDEF;  // does not fit 3 bytes
  EXPECT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOutOfRange);
  r.size_bytes = 5;
  EXPECT_EQ(encode_sdo_request(r, f), ProtocolStatus::kOutOfRange);
}

TEST(CanOpenSdo, UploadAbortAndResponses) {
  CanFrame f;
  SdoRequest up;
  up.node_id = 0x30;
  up.kind = SdoRequestKind::kUpload;
  up.index = 0x1018;
  up.subindex = 1;
  ASSERT_EQ(encode_sdo_request(up, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x630u);
  expect_payload(f, {0x40, 0x18, 0x10, 0x01, 0, 0, 0, 0});

  SdoResponse ack;
  ack.node_id = 2;
  ack.kind = SdoResponseKind::kDownloadConfirmed;
  ack.index = 0x6076;
  ASSERT_EQ(encode_sdo_response(ack, f), ProtocolStatus::kOk);
  EXPECT_EQ(f.id, 0x582u);
  expect_payload(f, {0x60, 0x76, 0x60, 0x00, 0, 0, 0, 0});

  SdoResponse data;
  data.node_id = 2;
  data.kind = SdoResponseKind::kUploadData;
  data.index = 0x6041;
  data.size_bytes = 2;
  data.value = 0x0237;
  ASSERT_EQ(encode_sdo_response(data, f), ProtocolStatus::kOk);
  expect_payload(f, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0});

  SdoResponse abort;
  abort.node_id = 2;
  abort.kind = SdoResponseKind::kAbort;
  abort.index = 0x2000;
  abort.abort_code = kSdoAbortNoObject;
  ASSERT_EQ(encode_sdo_response(abort, f), ProtocolStatus::kOk);
  expect_payload(f, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06});

  SdoResponse d;
  ASSERT_EQ(decode_sdo_response(frame_of(0x585, 0, {0x4F, 0x61, 0x60, 0x00, 0x08, 0, 0, 0}), d),
            ProtocolStatus::kOk);
  EXPECT_EQ(d.node_id, 5);
  EXPECT_EQ(d.kind, SdoResponseKind::kUploadData);
  EXPECT_EQ(d.index, 0x6061);
  EXPECT_EQ(d.size_bytes, 1);
  EXPECT_EQ(d.value, 8u);
  ASSERT_EQ(
      decode_sdo_response(frame_of(0x585, 0, {0x80, 0x7A, 0x60, 0x00, 0x31, 0x00, 0x09, 0x06}), d),
      ProtocolStatus::kOk);
  EXPECT_EQ(d.kind, SdoResponseKind::kAbort);
  EXPECT_EQ(d.abort_code, kSdoAbortValueTooHigh);
  // 1-byte upload with a non-zero byte beyond the data.
  EXPECT_EQ(decode_sdo_response(frame_of(0x585, 0, {0x4F, 0x61, 0x60, 0x00, 0x08, 1, 0, 0}), d),
            ProtocolStatus::kReservedNonZero);
  // Segmented upload initiate (e = 0) and expedited without size: valid CiA 301, unsupported.
  EXPECT_EQ(decode_sdo_response(frame_of(0x585, 0, {0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0}), d),
            ProtocolStatus::kUnsupported);
  EXPECT_EQ(decode_sdo_response(frame_of(0x585, 0, {0x42, 0x08, 0x10, 0x00, 20, 0, 0, 0}), d),
            ProtocolStatus::kUnsupported);
  EXPECT_EQ(decode_sdo_response(frame_of(0x585, 0, {0xE0, 0, 0, 0, 0, 0, 0, 0}), d),
            ProtocolStatus::kBadEnum);
  EXPECT_EQ(decode_sdo_response(frame_of(0x585, 0, {0x60, 0, 0, 0, 0, 0, 0}), d),
            ProtocolStatus::kWrongLength);
  EXPECT_EQ(decode_sdo_response(frame_of(0x605, 0, {0x60, 0, 0, 0, 0, 0, 0, 0}), d),
            ProtocolStatus::kWrongId);
  EXPECT_EQ(d.abort_code, kSdoAbortValueTooHigh);  // untouched by the failures

  SdoRequest q;
  ASSERT_EQ(decode_sdo_request(frame_of(0x601, 0, {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0, 0}), q),
            ProtocolStatus::kOk);
  EXPECT_EQ(q.node_id, 1);
  EXPECT_EQ(q.kind, SdoRequestKind::kDownload);
  EXPECT_EQ(q.index, 0x1017);
  EXPECT_EQ(q.size_bytes, 2);
  EXPECT_EQ(q.value, 100u);
  EXPECT_EQ(decode_sdo_request(frame_of(0x601, 0, {0x21, 0x17, 0x10, 0x00, 4, 0, 0, 0}), q),
            ProtocolStatus::kUnsupported);
  EXPECT_EQ(decode_sdo_request(frame_of(0x601, 0, {0x40, 0x17, 0x10, 0x00, 1, 0, 0, 0}), q),
            ProtocolStatus::kReservedNonZero);
}

// Every single-bit corruption of a valid classic frame decodes to a different value or is
// rejected (the protocol has no redundant bits a flip could hide in).
template <typename Message, typename Decode, typename Equal>
void expect_corruptions_detected(const CanFrame& valid, Decode decode, Equal equal) {
  Message original{};
  ASSERT_EQ(decode(valid, original), ProtocolStatus::kOk);
  int accepted = 0;
  for_each_single_corruption(valid, [&](const CanFrame& corrupted) {
    Message m{};
    if (decode(corrupted, m) == ProtocolStatus::kOk) {
      ++accepted;
      EXPECT_FALSE(equal(m, original)) << "a corruption decoded to the same message";
    }
  });
  SUCCEED() << accepted << " corruptions decoded to other valid messages";
}

TEST(CanOpenCorruption, SingleBitFlipsNeverGoUnnoticed) {
  CanFrame f;
  ASSERT_EQ(encode_heartbeat({6, NmtState::kOperational}, f), ProtocolStatus::kOk);
  expect_corruptions_detected<Heartbeat>(f, decode_heartbeat, [](auto& a, auto& b) {
    return a.node_id == b.node_id && a.state == b.state;
  });
  ASSERT_EQ(encode_sync(77, f), ProtocolStatus::kOk);
  expect_corruptions_detected<uint8_t>(f, decode_sync, [](auto a, auto b) { return a == b; });
  ASSERT_EQ(encode_nmt({NmtCommand::kStartRemoteNode, 0}, f), ProtocolStatus::kOk);
  expect_corruptions_detected<NmtMessage>(f, decode_nmt, [](auto& a, auto& b) {
    return a.command == b.command && a.node_id == b.node_id;
  });
  Emcy e;
  e.node_id = 9;
  e.error_code = 0x8611;
  e.error_register = 0x21;
  e.manufacturer = {0x10, 0x20, 0x30, 0x40, 0x50};
  ASSERT_EQ(encode_emcy(e, f), ProtocolStatus::kOk);
  expect_corruptions_detected<Emcy>(f, decode_emcy, [](auto& a, auto& b) {
    return a.node_id == b.node_id && a.error_code == b.error_code &&
           a.error_register == b.error_register && a.manufacturer == b.manufacturer;
  });
  const auto same_response = [](const SdoResponse& a, const SdoResponse& b) {
    return a.node_id == b.node_id && a.kind == b.kind && a.index == b.index &&
           a.subindex == b.subindex && a.size_bytes == b.size_bytes && a.value == b.value &&
           a.abort_code == b.abort_code;
  };
  SdoResponse r;
  r.node_id = 4;
  r.kind = SdoResponseKind::kUploadData;
  r.index = 0x6064;
  r.size_bytes = 4;
  r.value = 0x89ABCDEF;
  ASSERT_EQ(encode_sdo_response(r, f), ProtocolStatus::kOk);
  expect_corruptions_detected<SdoResponse>(f, decode_sdo_response, same_response);
  r.kind = SdoResponseKind::kDownloadConfirmed;
  r.size_bytes = 0;
  r.value = 0;
  ASSERT_EQ(encode_sdo_response(r, f), ProtocolStatus::kOk);
  expect_corruptions_detected<SdoResponse>(f, decode_sdo_response, same_response);
  SdoRequest q;
  q.node_id = 4;
  q.kind = SdoRequestKind::kDownload;
  q.index = 0x6065;
  q.size_bytes = 2;
  q.value = 0x1234;
  ASSERT_EQ(encode_sdo_request(q, f), ProtocolStatus::kOk);
  expect_corruptions_detected<SdoRequest>(f, decode_sdo_request, [](auto& a, auto& b) {
    return a.node_id == b.node_id && a.kind == b.kind && a.index == b.index &&
           a.subindex == b.subindex && a.size_bytes == b.size_bytes && a.value == b.value;
  });
}

}  // namespace
