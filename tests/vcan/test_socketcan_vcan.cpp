// The SocketCAN bus layer on real Linux vcan interfaces (run by toolchain/vcan-vm.sh: in a VM
// when the host kernel lacks CAN). Buses: $VCAN_IFACES (default "vcan0 vcan1 vcan2 vcan3"),
// created with the CAN FD MTU (72). Oracles: the frames the test itself sent, the kernel's own
// drop counter, and ordering / isolation properties of the bus.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "hal/can/frame_queue.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "vcan_interfaces.hpp"

namespace hal::can {
namespace {

constexpr int64_t kWaitNs = 1'000'000'000;  // generous: frames arrive in microseconds

const std::string& bus_name(int i) {
  static const auto names = vcan_test::interface_names();
  return names[static_cast<std::size_t>(i)];
}

CanFrame make(uint32_t id, uint8_t len, uint8_t flags, uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.flags = flags;
  if ((flags & CanFrame::kRemote) == 0) {
    for (int i = 0; i < len; ++i) {
      f.data[static_cast<std::size_t>(i)] = static_cast<uint8_t>(seed * 31 + i * 7);
    }
  }
  return f;
}

CanFrame counter_frame(uint32_t id, uint32_t n) {
  CanFrame f;
  f.id = id;
  f.len = 4;
  std::memcpy(f.data.data(), &n, 4);
  return f;
}
uint32_t counter_of(const CanFrame& f) {
  uint32_t n = 0;
  std::memcpy(&n, f.data.data(), 4);
  return n;
}

// Receives until `queue` holds `count` frames (or a wait times out).
void receive_n(SocketCanBus& bus, FrameQueue& queue, int count) {
  while (queue.size() < count) {
    if (bus.wait_readable(kWaitNs) != CanStatus::kOk) return;
    ASSERT_EQ(bus.poll_receive(queue), CanStatus::kOk);
  }
}

void expect_same(const CanFrame& got, const CanFrame& sent) {
  EXPECT_EQ(got.id, sent.id);
  EXPECT_EQ(got.flags, sent.flags);
  EXPECT_EQ(got.len, sent.len);
  EXPECT_EQ(got.data, sent.data);
}

TEST(Vcan, OpensFourFdBuses) {
  std::array<SocketCanBus, 4> buses;
  for (int i = 0; i < 4; ++i) {
    const CanStatus s = buses[static_cast<std::size_t>(i)].open(bus_name(i).c_str());
    ASSERT_EQ(s, CanStatus::kOk) << bus_name(i) << ": " << to_string(s);
    EXPECT_EQ(buses[static_cast<std::size_t>(i)].mtu(), 72) << "CAN FD MTU";
    const int fl = ::fcntl(buses[static_cast<std::size_t>(i)].fd(), F_GETFL);
    EXPECT_NE(fl & O_NONBLOCK, 0) << "socket must be non-blocking";
  }
  SocketCanBus missing;
  EXPECT_EQ(missing.open("vcan99"), CanStatus::kInterfaceNotFound);
}

TEST(Vcan, ClassicAndFdFramesKeepPayloadAndFlags) {
  SocketCanBus a, b;
  ASSERT_EQ(a.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(b.open(bus_name(0).c_str()), CanStatus::kOk);
  const std::array<CanFrame, 6> sent = {
      make(0x181, 8, 0, 1),                                // classic
      make(0x1234567, 3, CanFrame::kExtended, 2),          // classic 29-bit
      make(0x701, 1, CanFrame::kRemote, 3),                // remote request
      make(0x201, 64, CanFrame::kFd | CanFrame::kBrs, 4),  // FD + BRS
      make(0x202, 12, CanFrame::kFd, 5),                   // FD, no BRS
      make(0x1ABCDEF, 48, CanFrame::kFd | CanFrame::kBrs | CanFrame::kExtended, 6),
  };
  for (const CanFrame& f : sent) ASSERT_EQ(a.send(f), CanStatus::kOk);
  StaticFrameQueue<16> q;
  receive_n(b, q, 6);
  ASSERT_EQ(q.size(), 6);
  for (const CanFrame& f : sent) {
    CanFrame got;
    ASSERT_TRUE(q.pop(got));
    expect_same(got, f);
  }
  // receive_own is off: the sender does not get its own frames back.
  StaticFrameQueue<16> own;
  EXPECT_EQ(a.poll_receive(own), CanStatus::kOk);
  EXPECT_EQ(own.size(), 0);
  EXPECT_EQ(a.stats().frames_sent, 6u);
  EXPECT_EQ(b.stats().frames_received, 6u);

  // With receive_own on, a socket sees its own frames too.
  SocketCanBus c;
  BusConfig own_cfg;
  own_cfg.receive_own = true;
  ASSERT_EQ(c.open(bus_name(0).c_str(), own_cfg), CanStatus::kOk);
  ASSERT_EQ(c.send(sent[3]), CanStatus::kOk);
  receive_n(c, own, 1);
  ASSERT_EQ(own.size(), 1);
  expect_same(*own.front(), sent[3]);
}

TEST(Vcan, InvalidFramesAreRefusedBeforeTheKernel) {
  SocketCanBus a;
  ASSERT_EQ(a.open(bus_name(0).c_str()), CanStatus::kOk);
  EXPECT_EQ(a.send(make(0x100, 9, 0, 0)), CanStatus::kFrameTooLong);
  EXPECT_EQ(a.send(make(0x100, 13, CanFrame::kFd, 0)), CanStatus::kInvalidFrame);
  StaticFrameQueue<4> q;
  ASSERT_TRUE(q.push(make(0x100, 9, 0, 0)));
  ASSERT_TRUE(q.push(make(0x101, 1, 0, 0)));
  EXPECT_EQ(a.flush_send(q), CanStatus::kFrameTooLong);  // dropped, reported
  EXPECT_EQ(q.size(), 1);
  EXPECT_EQ(a.flush_send(q), CanStatus::kOk);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(a.stats().invalid_dropped, 1u);
}

TEST(Vcan, AcceptanceFiltersPassOnlyRequestedIds) {
  SocketCanBus tx, all, filtered;
  BusConfig cfg;
  ASSERT_TRUE(cfg.add_filter(0x181, 0x7FF));              // exactly 0x181
  ASSERT_TRUE(cfg.add_filter(0x200, 0x780));              // 0x200..0x27F
  ASSERT_TRUE(cfg.add_filter(0x1000, 0x1FFFFFFF, true));  // 29-bit 0x1000
  ASSERT_EQ(tx.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(all.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(filtered.open(bus_name(0).c_str(), cfg), CanStatus::kOk);
  const std::array<CanFrame, 10> frames = {
      make(0x180, 1, 0, 0),
      make(0x181, 1, 0, 1),  // pass
      make(0x182, 1, 0, 2),
      make(0x201, 16, CanFrame::kFd, 3),  // pass
      make(0x27F, 2, 0, 4),               // pass
      make(0x280, 2, 0, 5),
      make(0x181, 1, CanFrame::kExtended, 6),   // 29-bit 0x181: other format
      make(0x181, 0, CanFrame::kRemote, 7),     // remote 0x181: never passes
      make(0x1000, 8, CanFrame::kExtended, 8),  // pass
      make(0x1001, 8, CanFrame::kExtended, 9),
  };
  for (const CanFrame& f : frames) ASSERT_EQ(tx.send(f), CanStatus::kOk);
  // The unfiltered socket is the oracle that every frame was delivered.
  StaticFrameQueue<16> got_all, got;
  receive_n(all, got_all, 10);
  ASSERT_EQ(got_all.size(), 10);
  ASSERT_EQ(filtered.poll_receive(got), CanStatus::kOk);
  const std::array<int, 4> expected = {1, 3, 4, 8};
  ASSERT_EQ(got.size(), 4);
  for (int k : expected) {
    CanFrame f;
    ASSERT_TRUE(got.pop(f));
    expect_same(f, frames[static_cast<std::size_t>(k)]);
  }
}

TEST(Vcan, QueueDrainsInOrderAndStopsWhenFull) {
  SocketCanBus a, b;
  ASSERT_EQ(a.open(bus_name(1).c_str()), CanStatus::kOk);
  ASSERT_EQ(b.open(bus_name(1).c_str()), CanStatus::kOk);
  constexpr uint32_t kN = 100;
  for (uint32_t i = 0; i < kN; ++i) ASSERT_EQ(a.send(counter_frame(0x300, i)), CanStatus::kOk);
  ASSERT_EQ(b.wait_readable(kWaitNs), CanStatus::kOk);
  StaticFrameQueue<10> q;  // smaller than the burst: kQueueFull, the rest waits in the socket
  uint32_t next = 0;
  int full_returns = 0;
  while (next < kN) {
    const CanStatus s = b.poll_receive(q);
    ASSERT_TRUE(s == CanStatus::kOk || s == CanStatus::kQueueFull) << to_string(s);
    if (s == CanStatus::kQueueFull) ++full_returns;
    if (q.empty()) {
      ASSERT_EQ(b.wait_readable(kWaitNs), CanStatus::kOk) << "lost at " << next;
    }
    CanFrame f;
    while (q.pop(f)) EXPECT_EQ(counter_of(f), next++);
  }
  EXPECT_GE(full_returns, 9);  // 100 frames through a 10-frame queue
  EXPECT_EQ(b.poll_receive(q), CanStatus::kOk);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(b.stats().kernel_rx_dropped, 0u);
}

TEST(Vcan, BusesAreIsolated) {
  SocketCanBus tx0, rx0, rx1, tx1;
  ASSERT_EQ(tx0.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(rx0.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(rx1.open(bus_name(1).c_str()), CanStatus::kOk);
  ASSERT_EQ(tx1.open(bus_name(1).c_str()), CanStatus::kOk);
  for (uint32_t i = 0; i < 20; ++i) ASSERT_EQ(tx0.send(counter_frame(0x400, i)), CanStatus::kOk);
  ASSERT_EQ(tx1.send(counter_frame(0x401, 7)), CanStatus::kOk);
  StaticFrameQueue<32> q0, q1;
  receive_n(rx0, q0, 20);
  receive_n(rx1, q1, 1);
  EXPECT_EQ(q0.size(), 20);
  ASSERT_EQ(q1.size(), 1);
  EXPECT_EQ(q1.front()->id, 0x401u);  // nothing of vcan0 on vcan1
  ASSERT_EQ(rx1.poll_receive(q1), CanStatus::kOk);
  EXPECT_EQ(q1.size(), 1);
  for (int i = 0; i < q0.size(); ++i) EXPECT_EQ(q0.at(i)->id, 0x400u);  // nor the reverse
}

// A receiver whose socket buffer is far smaller than a burst: the sender is never blocked,
// the kernel drops the excess for that receiver and says how many (SO_RXQ_OVFL).
TEST(Vcan, BurstLargerThanReceiveBufferIsCountedNotBlocking) {
  SocketCanBus tx, rx;
  BusConfig small;
  small.receive_buffer_bytes = 4096;
  ASSERT_EQ(tx.open(bus_name(2).c_str()), CanStatus::kOk);
  ASSERT_EQ(rx.open(bus_name(2).c_str(), small), CanStatus::kOk);
  static StaticFrameQueue<512> out;
  static StaticFrameQueue<512> in;
  constexpr uint32_t kN = 2000;
  uint32_t pushed = 0;
  int other = 0;
  while (pushed < kN || !out.empty()) {
    while (pushed < kN && out.push(counter_frame(0x500, pushed))) ++pushed;
    const CanStatus s = tx.flush_send(out);
    if (s != CanStatus::kOk && s != CanStatus::kWouldBlock && s != CanStatus::kNoBufferSpace) {
      ++other;
      break;
    }
  }
  EXPECT_EQ(other, 0);
  EXPECT_EQ(tx.stats().frames_sent, kN);
  uint32_t received = 0, last = 0;
  bool ordered = true;
  while (rx.wait_readable(50'000'000) == CanStatus::kOk) {
    ASSERT_EQ(rx.poll_receive(in), CanStatus::kOk);
    CanFrame f;
    while (in.pop(f)) {
      if (received > 0 && counter_of(f) <= last) ordered = false;
      last = counter_of(f);
      ++received;
    }
  }
  // SO_RXQ_OVFL travels with the frames queued after a drop: one more frame brings the total.
  ASSERT_EQ(tx.send(counter_frame(0x501, kN)), CanStatus::kOk);
  ASSERT_EQ(rx.wait_readable(kWaitNs), CanStatus::kOk);
  ASSERT_EQ(rx.poll_receive(in), CanStatus::kOk);
  ASSERT_EQ(in.size(), 1);
  EXPECT_EQ(in.front()->id, 0x501u);
  const uint32_t dropped = rx.stats().kernel_rx_dropped;
  std::printf(
      "burst of %u frames into a 4 KiB receive buffer: %u received, %u dropped by the "
      "kernel; sender EAGAIN %llu, ENOBUFS %llu\n",
      kN, received, dropped, static_cast<unsigned long long>(tx.stats().would_block),
      static_cast<unsigned long long>(tx.stats().no_buffer_space));
  EXPECT_TRUE(ordered) << "frames that arrive keep their order";
  EXPECT_GT(dropped, 0u) << "the receive buffer should have overflowed";
  EXPECT_EQ(received + dropped, kN) << "every frame is either received or counted as dropped";
}

// The interface's transmit queue: a token-bucket qdisc (tc, sch_tbf) makes frames wait in the
// kernel as on a real, slow bus. A small send buffer then fills (EAGAIN); a short qdisc fills
// (ENOBUFS). Both must come back as statuses, the unsent frames still queued.
TEST(Vcan, FullTransmitPathReportsWouldBlockAndNoBufferSpace) {
  const std::string dev = bus_name(2);
  if (std::system(
          ("tc qdisc add dev " + dev + " root tbf rate 50kbit burst 1600 limit 100000").c_str()) !=
      0) {
    GTEST_SKIP() << "tc / sch_tbf not available";
  }
  {
    SocketCanBus tx;
    BusConfig cfg;
    cfg.send_buffer_bytes = 4096;
    ASSERT_EQ(tx.open(dev.c_str(), cfg), CanStatus::kOk);
    StaticFrameQueue<256> q;
    for (uint32_t i = 0; i < 256; ++i) ASSERT_TRUE(q.push(counter_frame(0x600, i)));
    const CanStatus s = tx.flush_send(q);
    EXPECT_EQ(s, CanStatus::kWouldBlock) << to_string(s);
    EXPECT_GT(q.size(), 0);
    EXPECT_EQ(static_cast<uint64_t>(q.size()) + tx.stats().frames_sent, 256u) << "kept in order";
    EXPECT_EQ(counter_of(*q.front()), tx.stats().frames_sent);
    std::printf("small send buffer: %llu frames accepted, then EAGAIN\n",
                static_cast<unsigned long long>(tx.stats().frames_sent));
  }
  ASSERT_EQ(
      std::system(
          ("tc qdisc replace dev " + dev + " root tbf rate 50kbit burst 1600 limit 200").c_str()),
      0);
  {
    SocketCanBus tx;
    ASSERT_EQ(tx.open(dev.c_str()), CanStatus::kOk);
    StaticFrameQueue<256> q;
    for (uint32_t i = 0; i < 256; ++i) ASSERT_TRUE(q.push(counter_frame(0x601, i)));
    const CanStatus s = tx.flush_send(q);
    EXPECT_EQ(s, CanStatus::kNoBufferSpace) << to_string(s);
    EXPECT_GT(q.size(), 0);
    EXPECT_EQ(tx.stats().no_buffer_space, 1u);
    std::printf("short qdisc: %llu frames accepted, then ENOBUFS\n",
                static_cast<unsigned long long>(tx.stats().frames_sent));
  }
  EXPECT_EQ(std::system(("tc qdisc del dev " + dev + " root").c_str()), 0);
}

TEST(Vcan, DownInterfaceGivesNetworkDown) {
  const std::string dev = bus_name(3);
  SocketCanBus tx;
  ASSERT_EQ(tx.open(dev.c_str()), CanStatus::kOk);
  ASSERT_EQ(tx.send(counter_frame(0x700, 0)), CanStatus::kOk);
  ASSERT_EQ(std::system(("ip link set dev " + dev + " down").c_str()), 0);
  const CanStatus down = tx.send(counter_frame(0x700, 1));
  StaticFrameQueue<4> q;
  for (uint32_t i = 2; i < 5; ++i) ASSERT_TRUE(q.push(counter_frame(0x700, i)));
  const CanStatus flushed = tx.flush_send(q);
  const int restored = std::system(("ip link set dev " + dev + " up").c_str());
  EXPECT_EQ(down, CanStatus::kNetworkDown) << to_string(down);
  EXPECT_EQ(flushed, CanStatus::kNetworkDown) << to_string(flushed);
  EXPECT_EQ(q.size(), 3) << "frames are kept while the interface is down";
  ASSERT_EQ(restored, 0);
  // Up again: the kept frames go out.
  CanStatus s = tx.flush_send(q);
  if (s == CanStatus::kNetworkDown) s = tx.flush_send(q);  // a pending socket error, once
  EXPECT_EQ(s, CanStatus::kOk) << to_string(s);
  EXPECT_TRUE(q.empty());
}

TEST(Vcan, ErrorFramesAreDecodedAndFiltered) {
  SocketCanBus tx, rx, no_errors;
  BusConfig quiet;
  quiet.error_mask = 0;
  ASSERT_EQ(tx.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(rx.open(bus_name(0).c_str()), CanStatus::kOk);
  ASSERT_EQ(no_errors.open(bus_name(0).c_str(), quiet), CanStatus::kOk);
  // Only a controller raises error frames; on vcan the test writes one raw (ERR | BUSOFF |
  // CRTL, TX passive), then an ordinary frame as a marker.
  can_frame e{};
  e.can_id = 0x20000044u;
  e.len = 8;
  e.data[1] = 0x20;
  EXPECT_EQ(tx.send(counter_frame(0x100, 0)), CanStatus::kOk);
  if (::write(tx.fd(), &e, sizeof e) != static_cast<ssize_t>(sizeof e)) {
    GTEST_SKIP() << "this kernel does not loop back error frames written by a socket";
  }
  ASSERT_EQ(tx.send(counter_frame(0x101, 1)), CanStatus::kOk);
  StaticFrameQueue<8> q, q2;
  receive_n(rx, q, 3);
  ASSERT_EQ(q.size(), 3);
  ASSERT_TRUE(q.at(1)->is_error());
  EXPECT_EQ(q.at(1)->id, 0x44u);
  EXPECT_EQ(rx.stats().error_frames, 1u);
  EXPECT_EQ(rx.last_error().primary, CanErrorReason::kBusOff);
  EXPECT_TRUE(rx.last_error().has(CanErrorReason::kErrorPassive));
  receive_n(no_errors, q2, 2);
  ASSERT_EQ(q2.size(), 2);
  EXPECT_FALSE(q2.at(0)->is_error());
  EXPECT_FALSE(q2.at(1)->is_error());
}

TEST(Vcan, BoundedWaitTimesOut) {
  SocketCanBus a;
  ASSERT_EQ(a.open(bus_name(1).c_str()), CanStatus::kOk);
  EXPECT_EQ(a.wait_readable(0), CanStatus::kTimeout);
  EXPECT_EQ(a.wait_readable(2'000'000), CanStatus::kTimeout);
  SocketCanBus* one[1] = {&a};
  bool ready[1] = {true};
  EXPECT_EQ(wait_any_readable(one, 1, 1'000'000, ready), CanStatus::kTimeout);
  EXPECT_FALSE(ready[0]);
}

TEST(Vcan, ReceiveTimestampsAreMonotonic) {
  SocketCanBus a, b;
  ASSERT_EQ(a.open(bus_name(1).c_str()), CanStatus::kOk);
  ASSERT_EQ(b.open(bus_name(1).c_str()), CanStatus::kOk);
  StaticFrameQueue<64> q;
  int64_t previous = 0;
  for (uint32_t i = 0; i < 50; ++i) {
    const int64_t before = monotonic_ns();
    ASSERT_EQ(a.send(counter_frame(0x180, i)), CanStatus::kOk);
    receive_n(b, q, 1);
    const int64_t after = monotonic_ns();
    CanFrame f;
    ASSERT_TRUE(q.pop(f));
    EXPECT_GE(f.stamp_ns, before);
    EXPECT_LE(f.stamp_ns, after);
    EXPECT_GE(f.stamp_ns, previous);
    previous = f.stamp_ns;
  }
}

// Round trip as the master sees it: send a command, the other node answers once it is readable.
TEST(Vcan, RoundTripLatency) {
  SocketCanBus master, node;
  BusConfig mcfg, ncfg;
  ASSERT_TRUE(mcfg.add_filter(0x181, 0x7FF));
  ASSERT_TRUE(ncfg.add_filter(0x201, 0x7FF));
  ASSERT_EQ(master.open(bus_name(0).c_str(), mcfg), CanStatus::kOk);
  ASSERT_EQ(node.open(bus_name(0).c_str(), ncfg), CanStatus::kOk);
  StaticFrameQueue<8> mq, nq;
  constexpr int kN = 500;
  std::vector<int64_t> rtt, one_way;
  rtt.reserve(kN);
  one_way.reserve(kN);
  CanFrame cmd = make(0x201, 16, CanFrame::kFd | CanFrame::kBrs, 1);
  for (int i = 0; i < kN; ++i) {
    cmd.data[0] = static_cast<uint8_t>(i);
    const int64_t t0 = monotonic_ns();
    ASSERT_EQ(master.send(cmd), CanStatus::kOk);
    ASSERT_EQ(node.wait_readable(kWaitNs), CanStatus::kOk);
    ASSERT_EQ(node.poll_receive(nq), CanStatus::kOk);
    CanFrame got;
    ASSERT_TRUE(nq.pop(got));
    one_way.push_back(got.stamp_ns - t0);
    CanFrame reply = make(0x181, 16, CanFrame::kFd | CanFrame::kBrs, 2);
    reply.data[0] = got.data[0];
    ASSERT_EQ(node.send(reply), CanStatus::kOk);
    ASSERT_EQ(master.wait_readable(kWaitNs), CanStatus::kOk);
    ASSERT_EQ(master.poll_receive(mq), CanStatus::kOk);
    ASSERT_TRUE(mq.pop(got));
    rtt.push_back(got.stamp_ns - t0);
    EXPECT_EQ(got.data[0], static_cast<uint8_t>(i));
  }
  std::sort(rtt.begin(), rtt.end());
  std::sort(one_way.begin(), one_way.end());
  const auto us = [](int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  std::printf(
      "round trip (FD 16 B command -> FD 16 B reply, one thread): n=%d min=%.1f us "
      "p50=%.1f us p99=%.1f us max=%.1f us\n",
      kN, us(rtt.front()), us(rtt[kN / 2]), us(rtt[kN * 99 / 100]), us(rtt.back()));
  std::printf("one way (send -> receiver's read): p50=%.1f us p99=%.1f us max=%.1f us\n",
              us(one_way[kN / 2]), us(one_way[kN * 99 / 100]), us(one_way.back()));
}

TEST(Vcan, PollAndFlushDoNotAllocate) {
  SocketCanBus a, b;
  ASSERT_EQ(a.open(bus_name(1).c_str()), CanStatus::kOk);
  ASSERT_EQ(b.open(bus_name(1).c_str()), CanStatus::kOk);
  static StaticFrameQueue<64> out, in;
  std::array<SocketCanBus*, 2> both = {&a, &b};
  bool ready[2] = {false, false};
  int received = 0, bad = 0;
  balance::test::AllocationGuard guard;
  for (uint32_t cycle = 0; cycle < 100; ++cycle) {
    for (uint32_t k = 0; k < 8; ++k) {
      if (!out.push(make(0x200 + k, 16, CanFrame::kFd, static_cast<uint8_t>(cycle)))) ++bad;
    }
    if (a.flush_send(out) != CanStatus::kOk) ++bad;
    while (received < static_cast<int>((cycle + 1) * 8)) {
      if (wait_any_readable(both.data(), 2, kWaitNs, ready) != CanStatus::kOk || !ready[1]) {
        ++bad;
        break;
      }
      if (b.poll_receive(in) != CanStatus::kOk) ++bad;
      CanFrame f;
      while (in.pop(f)) ++received;
    }
    if (a.poll_receive(in) != CanStatus::kOk || !in.empty()) ++bad;  // own frames: none
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(received, 800);
}

}  // namespace
}  // namespace hal::can
