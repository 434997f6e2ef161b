// The SocketCAN bus layer without a CAN kernel: conversions against hand-written kernel struct
// values and byte layouts (linux/can.h ABI, linux/can/error.h), the frame queue, and open()'s
// status on this host (CAN unsupported, or interface not found on a kernel that has CAN).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/can/frame_queue.hpp"
#include "hal/can/socketcan_bus.hpp"

namespace hal::can {
namespace {

CanFrame make(uint32_t id, uint8_t len, uint8_t flags, uint8_t first = 1) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = flags;
  for (int i = 0; i < len; ++i)
    f.data[static_cast<std::size_t>(i)] = static_cast<uint8_t>(first + i);
  return f;
}

TEST(SocketCanConvert, ClassicStandardFrameBytes) {
  can_frame out;
  ASSERT_EQ(to_can_frame(make(0x181, 3, 0), out), CanStatus::kOk);
  // struct can_frame: u32 can_id, u8 len, u8 pad, u8 res0, u8 len8_dlc, u8 data[8] (16 bytes).
  const uint8_t expected[16] = {0x81, 0x01, 0, 0, 3, 0, 0, 0, 1, 2, 3, 0, 0, 0, 0, 0};
  ASSERT_EQ(sizeof out, 16u);
  EXPECT_EQ(std::memcmp(&out, expected, 16), 0);
}

TEST(SocketCanConvert, ExtendedRemoteFrame) {
  can_frame out;
  ASSERT_EQ(to_can_frame(make(0x1ABCDE0, 4, CanFrame::kExtended | CanFrame::kRemote), out),
            CanStatus::kOk);
  EXPECT_EQ(out.can_id, 0xC1ABCDE0u);  // EFF 0x80000000 | RTR 0x40000000 | id
  EXPECT_EQ(out.len, 4);
  for (uint8_t b : out.data) EXPECT_EQ(b, 0);  // a remote frame carries no data

  CanFrame back;
  ASSERT_EQ(from_can_frame(out, back), CanStatus::kOk);
  EXPECT_EQ(back.id, 0x1ABCDE0u);
  EXPECT_EQ(back.flags, CanFrame::kExtended | CanFrame::kRemote);
  EXPECT_EQ(back.len, 4);
}

TEST(SocketCanConvert, FdFrameBytesWithBrs) {
  canfd_frame out;
  ASSERT_EQ(to_canfd_frame(make(0x201, 16, CanFrame::kFd | CanFrame::kBrs, 0x10), out),
            CanStatus::kOk);
  // struct canfd_frame: u32 can_id, u8 len, u8 flags (CANFD_BRS = 1), u8 res0, u8 res1,
  // u8 data[64] (72 bytes).
  uint8_t expected[72] = {0x01, 0x02, 0, 0, 16, 0x01, 0, 0};
  for (int i = 0; i < 16; ++i) expected[8 + i] = static_cast<uint8_t>(0x10 + i);
  ASSERT_EQ(sizeof out, 72u);
  EXPECT_EQ(std::memcmp(&out, expected, 72), 0);
}

TEST(SocketCanConvert, FromHandWrittenKernelStructs) {
  can_frame c{};
  c.can_id = 0x80000123u;  // extended id 0x123
  c.len = 2;
  c.data[0] = 0xAA;
  c.data[1] = 0x55;
  CanFrame f;
  ASSERT_EQ(from_can_frame(c, f), CanStatus::kOk);
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.flags, CanFrame::kExtended);
  EXPECT_EQ(f.len, 2);
  EXPECT_EQ(f.data[0], 0xAA);
  EXPECT_EQ(f.data[1], 0x55);
  EXPECT_EQ(f.data[2], 0);

  canfd_frame d{};
  d.can_id = 0x7FF;
  d.len = 12;
  d.flags = 0x03;  // BRS | ESI (ESI is not represented in CanFrame)
  for (int i = 0; i < 12; ++i) d.data[i] = static_cast<uint8_t>(100 + i);
  ASSERT_EQ(from_canfd_frame(d, f), CanStatus::kOk);
  EXPECT_EQ(f.id, 0x7FFu);
  EXPECT_EQ(f.flags, CanFrame::kFd | CanFrame::kBrs);
  EXPECT_EQ(f.len, 12);
  EXPECT_EQ(f.data[11], 111);
  EXPECT_EQ(f.data[12], 0);

  d.flags = 0;
  ASSERT_EQ(from_canfd_frame(d, f), CanStatus::kOk);
  EXPECT_EQ(f.flags, CanFrame::kFd);  // no BRS
}

TEST(SocketCanConvert, SocketByteCounts) {
  unsigned char buf[72] = {0x80, 0x01, 0, 0, 1, 0, 0, 0, 0x42};
  CanFrame f;
  ASSERT_EQ(from_socket_bytes(buf, 16, f), CanStatus::kOk);
  EXPECT_FALSE(f.is_fd());
  EXPECT_EQ(f.id, 0x180u);
  EXPECT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0x42);
  ASSERT_EQ(from_socket_bytes(buf, 72, f), CanStatus::kOk);
  EXPECT_TRUE(f.is_fd());
  EXPECT_EQ(from_socket_bytes(buf, 20, f), CanStatus::kInvalidFrame);
}

TEST(SocketCanConvert, AllFdLengthsRoundTrip) {
  const uint8_t lens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (uint8_t len : lens) {
    const CanFrame f = make(0x1234567, len, CanFrame::kFd | CanFrame::kExtended, len);
    canfd_frame k;
    ASSERT_EQ(to_canfd_frame(f, k), CanStatus::kOk) << int{len};
    EXPECT_EQ(k.can_id, 0x81234567u);
    EXPECT_EQ(k.len, len);
    CanFrame back;
    ASSERT_EQ(from_canfd_frame(k, back), CanStatus::kOk);
    EXPECT_EQ(back.id, f.id);
    EXPECT_EQ(back.flags, f.flags);
    EXPECT_EQ(back.len, f.len);
    EXPECT_EQ(back.data, f.data);
  }
}

TEST(SocketCanConvert, RejectsInvalidFrames) {
  can_frame c;
  canfd_frame d;
  EXPECT_EQ(to_can_frame(make(0x100, 9, 0), c), CanStatus::kFrameTooLong);
  EXPECT_EQ(to_can_frame(make(0x800, 1, 0), c), CanStatus::kInvalidFrame);  // > 11 bits
  EXPECT_EQ(to_can_frame(make(0x20000000, 1, CanFrame::kExtended), c), CanStatus::kInvalidFrame);
  EXPECT_EQ(to_can_frame(make(0x100, 1, CanFrame::kBrs), c), CanStatus::kInvalidFrame);
  EXPECT_EQ(to_can_frame(make(0x100, 8, CanFrame::kFd), c), CanStatus::kInvalidFrame);
  EXPECT_EQ(to_canfd_frame(make(0x100, 8, 0), d), CanStatus::kInvalidFrame);  // not FD
  EXPECT_EQ(to_canfd_frame(make(0x100, 13, CanFrame::kFd), d), CanStatus::kInvalidFrame);
  EXPECT_EQ(to_canfd_frame(make(0x100, 65, CanFrame::kFd), d), CanStatus::kFrameTooLong);
  EXPECT_EQ(to_canfd_frame(make(0x100, 0, CanFrame::kFd | CanFrame::kRemote), d),
            CanStatus::kInvalidFrame);

  can_frame kc{};
  kc.can_id = 0x100;
  kc.len = 9;
  CanFrame f;
  EXPECT_EQ(from_can_frame(kc, f), CanStatus::kFrameTooLong);
  canfd_frame kd{};
  kd.can_id = 0x100;
  kd.len = 13;
  EXPECT_EQ(from_canfd_frame(kd, f), CanStatus::kInvalidFrame);
  kd.len = 65;
  EXPECT_EQ(from_canfd_frame(kd, f), CanStatus::kFrameTooLong);
  kd.len = 8;
  kd.can_id = 0x40000100u;  // RTR in an FD frame
  EXPECT_EQ(from_canfd_frame(kd, f), CanStatus::kInvalidFrame);
}

// Error frames: can_id = CAN_ERR_FLAG (0x20000000) | class bits, 8 data bytes.
CanFrame error_frame(uint32_t can_id, std::array<uint8_t, 8> data) {
  can_frame k{};
  k.can_id = can_id;
  k.len = 8;
  std::memcpy(k.data, data.data(), 8);
  CanFrame f;
  EXPECT_EQ(from_can_frame(k, f), CanStatus::kOk);
  return f;
}

TEST(SocketCanErrors, BusOff) {
  const CanFrame f = error_frame(0x20000040u, {});
  EXPECT_TRUE(f.is_error());
  EXPECT_EQ(f.id, 0x40u);
  const CanErrorInfo e = decode_error(f);
  EXPECT_EQ(e.primary, CanErrorReason::kBusOff);
  EXPECT_TRUE(e.has(CanErrorReason::kBusOff));
  EXPECT_FALSE(e.has(CanErrorReason::kErrorPassive));
  EXPECT_FALSE(e.has_counters);
}

TEST(SocketCanErrors, ErrorPassiveWithCounters) {
  // CRTL (0x04) | CNT (0x200); data[1] = TX_PASSIVE (0x20); data[6] = TEC, data[7] = REC.
  const CanErrorInfo e = decode_error(error_frame(0x20000204u, {0, 0x20, 0, 0, 0, 0, 130, 5}));
  EXPECT_EQ(e.primary, CanErrorReason::kErrorPassive);
  EXPECT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_error_count, 130);
  EXPECT_EQ(e.rx_error_count, 5);
}

TEST(SocketCanErrors, ControllerDetailsAndSeverity) {
  EXPECT_EQ(decode_error(error_frame(0x20000004u, {0, 0x04})).primary,  // RX_WARNING
            CanErrorReason::kErrorWarning);
  EXPECT_EQ(decode_error(error_frame(0x20000004u, {0, 0x01})).primary,  // RX_OVERFLOW
            CanErrorReason::kOverflow);
  EXPECT_EQ(decode_error(error_frame(0x20000004u, {0, 0x40})).primary,  // back to active
            CanErrorReason::kBackToActive);
  EXPECT_EQ(decode_error(error_frame(0x20000004u, {})).primary, CanErrorReason::kControllerOther);
  EXPECT_EQ(decode_error(error_frame(0x20000020u, {})).primary, CanErrorReason::kNoAck);
  EXPECT_EQ(decode_error(error_frame(0x20000001u, {})).primary, CanErrorReason::kTxTimeout);
  EXPECT_EQ(decode_error(error_frame(0x20000008u, {0, 0, 0x04, 0x0A})).primary,
            CanErrorReason::kProtocolViolation);
  // Bus-off together with error-passive and a restart: bus-off is the most severe.
  const CanErrorInfo e = decode_error(error_frame(0x20000144u, {0, 0x10}));
  EXPECT_EQ(e.primary, CanErrorReason::kBusOff);
  EXPECT_TRUE(e.has(CanErrorReason::kErrorPassive));
  EXPECT_TRUE(e.has(CanErrorReason::kRestarted));
  // A data frame is no error.
  EXPECT_EQ(decode_error(make(0x40, 8, 0)).reasons, 0u);
}

TEST(FrameQueue, FullRejectsAndKeepsOldest) {
  StaticFrameQueue<3> q;
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.capacity(), 3);
  for (uint32_t i = 0; i < 3; ++i) EXPECT_TRUE(q.push(make(i, 0, 0)));
  EXPECT_TRUE(q.full());
  EXPECT_FALSE(q.push(make(99, 0, 0)));
  EXPECT_EQ(q.rejected(), 1u);
  EXPECT_EQ(q.size(), 3);
  CanFrame f;
  for (uint32_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(q.pop(f));
    EXPECT_EQ(f.id, i);
  }
  EXPECT_FALSE(q.pop(f));
  EXPECT_EQ(q.front(), nullptr);
}

TEST(FrameQueue, WrapsAroundInOrder) {
  StaticFrameQueue<4> q;
  uint32_t next_in = 0, next_out = 0;
  // Push 3 / pop 2 per round: the head wraps many times, the order must stay FIFO.
  for (int round = 0; round < 20; ++round) {
    for (int k = 0; k < 3 && !q.full(); ++k) ASSERT_TRUE(q.push(make(next_in++, 1, 0)));
    ASSERT_NE(q.at(q.size() - 1), nullptr);
    EXPECT_EQ(q.at(q.size() - 1)->id, next_in - 1);
    EXPECT_EQ(q.at(q.size()), nullptr);
    for (int k = 0; k < 2; ++k) {
      CanFrame f;
      ASSERT_TRUE(q.pop(f));
      EXPECT_EQ(f.id, next_out++);
    }
  }
  while (!q.empty()) {
    EXPECT_EQ(q.front()->id, next_out++);
    q.pop_front();
  }
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(q.rejected(), 0u);
}

TEST(FrameQueue, ExternalStorageAndZeroCapacity) {
  CanFrame storage[2];
  FrameQueue q(storage, 2);
  EXPECT_TRUE(q.push(make(7, 0, 0)));
  EXPECT_EQ(storage[0].id, 7u);  // really the caller's storage
  q.clear();
  EXPECT_TRUE(q.empty());
  FrameQueue none(nullptr, 5);
  EXPECT_EQ(none.capacity(), 0);
  EXPECT_TRUE(none.full());
  EXPECT_FALSE(none.push(make(1, 0, 0)));
}

TEST(BusConfig, FilterCapacity) {
  BusConfig c;
  for (int i = 0; i < kMaxFilters; ++i)
    EXPECT_TRUE(c.add_filter(0x180u + static_cast<uint32_t>(i), 0x7FF));
  EXPECT_FALSE(c.add_filter(0x100, 0x7FF));
  EXPECT_EQ(c.filter_count, kMaxFilters);
}

// Whether this kernel has CAN sockets, asked directly (independent of the code under test).
bool kernel_has_can() {
  const int s = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (s >= 0) {
    ::close(s);
    return true;
  }
  return !(errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT);
}

TEST(SocketCanBus, OpenReportsWhyItCannot) {
  SocketCanBus bus;
  const CanStatus s = bus.open("hrp4nosuch0");
  if (kernel_has_can()) {
    EXPECT_EQ(s, CanStatus::kInterfaceNotFound) << to_string(s);
  } else {
    EXPECT_EQ(s, CanStatus::kSocketUnsupported) << to_string(s);
    EXPECT_TRUE(bus.last_errno() == EAFNOSUPPORT || bus.last_errno() == EPROTONOSUPPORT)
        << bus.last_errno();
  }
  EXPECT_FALSE(bus.is_open());
  StaticFrameQueue<2> q;
  EXPECT_EQ(bus.send(make(0x100, 1, 0)), CanStatus::kNotOpen);
  EXPECT_EQ(bus.poll_receive(q), CanStatus::kNotOpen);
  EXPECT_EQ(bus.flush_send(q), CanStatus::kNotOpen);
  EXPECT_EQ(bus.wait_readable(0), CanStatus::kNotOpen);
}

TEST(SocketCanBus, OpenChecksArgumentsFirst) {
  SocketCanBus bus;
  EXPECT_EQ(bus.open(""), CanStatus::kBadName);
  EXPECT_EQ(bus.open(nullptr), CanStatus::kBadName);
  EXPECT_EQ(bus.open("a_name_of_16char"), CanStatus::kBadName);  // IFNAMSIZ is 16 with NUL
  BusConfig c;
  c.filter_count = kMaxFilters + 1;
  EXPECT_EQ(bus.open("vcan0", c), CanStatus::kTooManyFilters);
}

}  // namespace
}  // namespace hal::can
