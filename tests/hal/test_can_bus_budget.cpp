// The bus budget (hal/can/bus_budget.hpp). Oracle: an independent bit-level frame builder
// (ISO 11898-1:2015 classic base frames and CAN FD base frames: the real CRC-15 / CRC-17 /
// CRC-21, dynamic stuffing applied bit by bit, the FD stuff count and fixed stuff bits) whose
// exact bit count the worst-case formula must bound, tightly for a maximally stuffed payload.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "hal/can/bus_budget.hpp"
#include "hal/can/bus_layout.hpp"

namespace {

using namespace hal::can;

// ---- The oracle ----

struct Bits {
  std::vector<int> v;
  void push(uint32_t value, int count) {  // most significant bit first
    for (int i = count - 1; i >= 0; --i) v.push_back(static_cast<int>((value >> i) & 1u));
  }
};

// CRC shift register per ISO 11898-1 (polynomial without its top term).
uint32_t crc(const std::vector<int>& bits, int width, uint32_t polynomial, uint32_t init) {
  const uint32_t mask = (1u << width) - 1u;
  uint32_t reg = init;
  for (const int b : bits) {
    const uint32_t next = static_cast<uint32_t>(b) ^ ((reg >> (width - 1)) & 1u);
    reg = (reg << 1) & mask;
    if (next != 0) reg ^= polynomial;
  }
  return reg;
}
constexpr uint32_t kCrc15 = 0x4599;    // x^15+x^14+x^10+x^8+x^7+x^4+x^3+1
constexpr uint32_t kCrc17 = 0x1685B;   // x^17+x^16+x^14+x^13+x^11+x^6+x^4+x^3+x+1
constexpr uint32_t kCrc21 = 0x102899;  // x^21+x^20+x^13+x^11+x^7+x^4+x^3+x+1

// Bit stuffing: after 5 equal bits insert the complement (which starts the next run).
struct Stuffer {
  std::vector<int> out;
  int run = 0;
  int last = -1;
  int stuff_bits = 0;
  void put(int b) {
    out.push_back(b);
    run = b == last ? run + 1 : 1;
    last = b;
    if (run == 5) {
      out.push_back(1 - b);
      last = 1 - b;
      run = 1;
      ++stuff_bits;
    }
  }
};

int dlc_of(int len) {
  if (len <= 8) return len;
  const int fd[] = {12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 7; ++i) {
    if (fd[i] == len) return 9 + i;
  }
  return -1;
}

// Classic base data frame: exact number of bits including the 3-bit intermission.
int exact_classic_bits(uint32_t id, const std::vector<uint8_t>& data) {
  Bits f;
  f.push(0, 1);  // SOF
  f.push(id, 11);
  f.push(0, 3);  // RTR, IDE, r0
  f.push(static_cast<uint32_t>(data.size()), 4);
  for (const uint8_t b : data) f.push(b, 8);
  f.push(crc(f.v, 15, kCrc15, 0), 15);
  Stuffer s;
  for (const int b : f.v) s.put(b);
  return static_cast<int>(s.out.size()) + 1 + 1 + 1 + 7 + 3;  // CRC del, ACK, ACK del, EOF, IFS
}

struct ExactFd {
  int nominal_bits;  // SOF .. BRS (with their stuff bits), CRC delimiter .. intermission
  int data_bits;     // ESI .. last CRC bit
};

// CAN FD base data frame with BRS.
ExactFd exact_fd_bits(uint32_t id, const std::vector<uint8_t>& data) {
  Bits head;
  head.push(0, 1);  // SOF
  head.push(id, 11);
  head.push(0, 1);  // RRS
  head.push(0, 1);  // IDE
  head.push(1, 1);  // FDF
  head.push(0, 1);  // res
  head.push(1, 1);  // BRS
  const int arbitration_bits = static_cast<int>(head.v.size());
  head.push(0, 1);  // ESI (error active)
  head.push(static_cast<uint32_t>(dlc_of(static_cast<int>(data.size()))), 4);
  for (const uint8_t b : data) head.push(b, 8);
  Stuffer s;
  int nominal = 0;
  for (int i = 0; i < static_cast<int>(head.v.size()); ++i) {
    s.put(head.v[i]);
    if (i == arbitration_bits - 1) nominal = static_cast<int>(s.out.size());
  }
  // Stuff count: (dynamic stuff bits mod 8) Gray coded, then even parity.
  const uint32_t gray_of[8] = {0b000, 0b001, 0b011, 0b010, 0b110, 0b111, 0b101, 0b100};
  const uint32_t gray = gray_of[s.stuff_bits % 8];
  const uint32_t parity = ((gray >> 2) ^ (gray >> 1) ^ gray) & 1u;
  Bits sbc;
  sbc.push(gray, 3);
  sbc.push(parity, 1);
  // The FD CRC covers the stuffed bit stream and the stuff count (not the fixed stuff bits).
  const bool crc21 = data.size() > 16;
  std::vector<int> covered = s.out;
  covered.insert(covered.end(), sbc.v.begin(), sbc.v.end());
  const int width = crc21 ? 21 : 17;
  const uint32_t c = crc(covered, width, crc21 ? kCrc21 : kCrc17, 1u << (width - 1));
  Bits crc_field;
  crc_field.v = sbc.v;
  crc_field.push(c, width);
  // Fixed stuff bits: one before the stuff count, then one after every 4 bits.
  std::vector<int> wire = s.out;
  for (int i = 0; i < static_cast<int>(crc_field.v.size()); ++i) {
    if (i % 4 == 0) wire.push_back(1 - wire.back());
    wire.push_back(crc_field.v[i]);
  }
  const int total_to_crc = static_cast<int>(wire.size());
  return ExactFd{nominal + 13, total_to_crc - nominal};
}

// A payload that maximises stuffing: each bit repeats the last bit on the wire.
std::vector<uint8_t> max_stuffing_payload(uint32_t id, int len, bool fd) {
  Bits head;
  head.push(0, 1);
  head.push(id, 11);
  if (fd) {
    head.push(0b00101, 5);  // RRS IDE FDF res BRS
    head.push(0, 1);        // ESI
    head.push(static_cast<uint32_t>(dlc_of(len)), 4);
  } else {
    head.push(0, 3);
    head.push(static_cast<uint32_t>(len), 4);
  }
  Stuffer s;
  for (const int b : head.v) s.put(b);
  std::vector<uint8_t> data(static_cast<size_t>(len), 0);
  for (int bit = 0; bit < 8 * len; ++bit) {
    const int b = s.out.back();
    s.put(b);
    if (b != 0) data[bit / 8] = static_cast<uint8_t>(data[bit / 8] | (0x80u >> (bit % 8)));
  }
  return data;
}

// ---- Tests ----

TEST(CanBudgetOracle, CrcOfItsOwnOutputLeavesNoRemainder) {
  // A property of any CRC: appending it to the message gives remainder 0.
  std::mt19937 rng(15);
  for (int t = 0; t < 100; ++t) {
    Bits m;
    for (int i = 0; i < 83; ++i) m.push(rng() & 1u, 1);
    for (const auto& [width, poly] : {std::pair{15, kCrc15}, {17, kCrc17}, {21, kCrc21}}) {
      Bits withcrc = m;
      withcrc.push(crc(m.v, width, poly, 0), width);
      EXPECT_EQ(crc(withcrc.v, width, poly, 0), 0u);
    }
  }
}

TEST(CanBudget, HandComputedFrameLengths) {
  // Classic: 47 + 8n + floor((33 + 8n) / 4).
  EXPECT_EQ(classic_frame_worst_case_bits(0).nominal_bits, 55);
  EXPECT_EQ(classic_frame_worst_case_bits(1).nominal_bits, 65);
  EXPECT_EQ(classic_frame_worst_case_bits(8).nominal_bits, 135);
  EXPECT_EQ(classic_frame_worst_case_bits(8).data_bits, 0);
  // FD, 16 bytes: nominal 17 + 4 + 13 = 34; data 5 + 128 + (37 - 4) + 4 + 17 + 6 = 193.
  EXPECT_EQ(fd_frame_worst_case_bits(16, true).nominal_bits, 34);
  EXPECT_EQ(fd_frame_worst_case_bits(16, true).data_bits, 193);
  // 32 bytes: 5 + 256 + (69 - 4) + 4 + 21 + 7 = 358; 48 bytes: 5 + 384 + 97 + 32 = 518.
  EXPECT_EQ(fd_frame_worst_case_bits(32, true).data_bits, 358);
  EXPECT_EQ(fd_frame_worst_case_bits(48, true).data_bits, 518);
  EXPECT_EQ(fd_frame_worst_case_bits(16, false).nominal_bits, 34 + 193);
  EXPECT_NEAR(frame_time_us(fd_frame_worst_case_bits(16, true), BusTiming{}), 34 + 38.6, 1e-9);
}

TEST(CanBudget, BoundsTheExactLengthOfRandomClassicFrames) {
  std::mt19937 rng(11898);
  for (int t = 0; t < 20000; ++t) {
    const uint32_t id = rng() & 0x7FF;
    const int len = static_cast<int>(rng() % 9);
    std::vector<uint8_t> data(static_cast<size_t>(len));
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    ASSERT_GE(classic_frame_worst_case_bits(len).nominal_bits, exact_classic_bits(id, data))
        << "id " << id << " len " << len;
  }
}

TEST(CanBudget, BoundsTheExactLengthOfRandomFdFrames) {
  std::mt19937 rng(2015);
  const int lengths[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  const BusTiming timing;
  for (int t = 0; t < 20000; ++t) {
    const uint32_t id = rng() & 0x7FF;
    const int len = lengths[rng() % 16];
    std::vector<uint8_t> data(static_cast<size_t>(len));
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    const ExactFd exact = exact_fd_bits(id, data);
    const FrameBits bound = fd_frame_worst_case_bits(len, true);
    ASSERT_GE(bound.nominal_bits, exact.nominal_bits) << len;
    ASSERT_GE(bound.nominal_bits + bound.data_bits, exact.nominal_bits + exact.data_bits) << len;
    ASSERT_GE(frame_time_us(bound, timing),
              frame_time_us(FrameBits{exact.nominal_bits, exact.data_bits}, timing));
  }
}

TEST(CanBudget, IsTightForAMaximallyStuffedPayload) {
  // The protocol's frames with the payload that stuffs most: the bound is within a few bits.
  // The slack left is in the parts the payload cannot choose: the 19 header bits fixed by the
  // id and DLC, and the CRC (in the stuffed region of a classic frame, up to 4 stuff bits each
  // in the worst case; FD stuffs its CRC field with a fixed number of bits, hence tighter).
  for (const auto& [id, len] : {std::pair{0x080u, 1}, {0x000u, 2}, {0x700u, 1}, {0x581u, 8}}) {
    const int exact = exact_classic_bits(id, max_stuffing_payload(id, len, false));
    const int bound = classic_frame_worst_case_bits(len).nominal_bits;
    EXPECT_GE(bound, exact);
    EXPECT_LE(bound - exact, 8) << "id " << id << " len " << len;
    std::printf("classic id 0x%03x %d bytes: exact %d bits, bound %d\n", id, len, exact, bound);
  }
  for (const auto& [id, len] : {std::pair{0x201u, 16}, {0x18Bu, 16}, {0x1B0u, 32}, {0x1B8u, 48}}) {
    const ExactFd exact = exact_fd_bits(id, max_stuffing_payload(id, len, true));
    const FrameBits bound = fd_frame_worst_case_bits(len, true);
    const int slack = bound.nominal_bits + bound.data_bits - exact.nominal_bits - exact.data_bits;
    EXPECT_GE(slack, 0);
    EXPECT_LE(slack, 5) << "id " << id << " len " << len;
    std::printf("FD id 0x%03x %d bytes: exact %d + %d bits, bound %d + %d\n", id, len,
                exact.nominal_bits, exact.data_bits, bound.nominal_bits, bound.data_bits);
  }
}

TEST(CanBudget, EveryBusWithinSixtyPercent) {
  // Hand-computed from the layout: SYNC 65 us; FD 16-byte PDO 34 + 193 / 5 = 72.6 us; FT 32
  // bytes 34 + 358 / 5 = 105.6 us; IMU 48 bytes 34 + 518 / 5 = 137.6 us; heartbeats 65 us x
  // producers / 20 cycles.
  const double expected_us[] = {
      65 + 12 * 72.6 + 105.6 + 8 * 65 / 20.0,
      65 + 12 * 72.6 + 105.6 + 8 * 65 / 20.0,
      65 + 22 * 72.6 + 105.6 + 13 * 65 / 20.0,
      65 + 22 * 72.6 + 105.6 + 137.6 + 14 * 65 / 20.0,
  };
  for (int bus = 0; bus < kBusCount; ++bus) {
    BusBudget b;
    ASSERT_EQ(compute_bus_budget(bus, BusTiming{}, b), ProtocolStatus::kOk);
    EXPECT_NEAR(b.busy_us, expected_us[bus], 1e-6) << bus;
    EXPECT_NEAR(b.load, expected_us[bus] / 5000.0, 1e-9) << bus;
    EXPECT_LE(b.load, kMaxBusLoad) << bus;
  }
  // 34 joints on one classic 1 Mbit/s bus would not fit: 68 eight-byte frames x 135 us.
  EXPECT_GT(68 * frame_time_us(classic_frame_worst_case_bits(8), BusTiming{}), 5000.0);
  BusBudget b;
  EXPECT_EQ(compute_bus_budget(4, BusTiming{}, b), ProtocolStatus::kUnknownBus);
  BusTiming bad;
  bad.data_bit_rate_bps = 0;
  EXPECT_EQ(compute_bus_budget(0, bad, b), ProtocolStatus::kOutOfRange);
}

TEST(CanBudget, TableIntoACallerBufferWithoutAllocation) {
  static char buffer[4096];
  std::size_t written = 0;
  balance::test::AllocationGuard guard;
  const ProtocolStatus status = write_bus_budget_table(BusTiming{}, buffer, sizeof buffer, written);
  const std::size_t allocations = guard.count();
  guard.release();
  ASSERT_EQ(status, ProtocolStatus::kOk);
  EXPECT_EQ(allocations, 0u) << guard.report();
  EXPECT_EQ(written, std::strlen(buffer));
  EXPECT_NE(std::strstr(buffer, "bus 3"), nullptr);
  EXPECT_NE(std::strstr(buffer, "load 39.0 %"), nullptr) << buffer;
  EXPECT_NE(std::strstr(buffer, "IMU TPDO1"), nullptr);
  EXPECT_EQ(std::strstr(buffer, "OVER BUDGET"), nullptr);
  std::printf("%s", buffer);
  char small[64];
  EXPECT_EQ(write_bus_budget_table(BusTiming{}, small, sizeof small, written),
            ProtocolStatus::kBufferTooSmall);
  EXPECT_EQ(written, sizeof small - 1);
  EXPECT_EQ(std::strlen(small), sizeof small - 1);
}

}  // namespace
