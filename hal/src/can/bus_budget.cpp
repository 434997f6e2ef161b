#include "hal/can/bus_budget.hpp"

#include <cstdarg>
#include <cstdio>

#include "hal/can/bus_layout.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/pdo.hpp"

namespace hal::can {

FrameBits classic_frame_worst_case_bits(int payload_bytes) {
  const int n = payload_bytes;
  const int stuffed_region = 34 + 8 * n;  // SOF .. end of CRC sequence
  return FrameBits{47 + 8 * n + (stuffed_region - 1) / 4, 0};
}

FrameBits fd_frame_worst_case_bits(int payload_bytes, bool brs) {
  const int n = payload_bytes;
  constexpr int kArbitrationBits = 17;  // SOF .. BRS
  constexpr int kTrailerBits = 13;      // CRC delimiter, ACK slot + delimiter, EOF, intermission
  const bool crc21 = n > 16;
  const int crc_bits = crc21 ? 21 : 17;
  const int fixed_stuff_bits = crc21 ? 7 : 6;
  constexpr int kStuffCountBits = 4;
  const int dynamic_region = kArbitrationBits + 1 + 4 + 8 * n;  // .. ESI, DLC, data
  const int dynamic_stuff = (dynamic_region - 1) / 4;
  constexpr int kArbitrationStuff = (kArbitrationBits - 1) / 4;
  const int nominal = kArbitrationBits + kArbitrationStuff + kTrailerBits;
  const int data = 1 + 4 + 8 * n + (dynamic_stuff - kArbitrationStuff) + kStuffCountBits +
                   crc_bits + fixed_stuff_bits;
  if (!brs) return FrameBits{nominal + data, 0};
  return FrameBits{nominal, data};
}

double frame_time_us(const FrameBits& bits, const BusTiming& timing) {
  return 1e6 *
         (static_cast<double>(bits.nominal_bits) /
              static_cast<double>(timing.nominal_bit_rate_bps) +
          static_cast<double>(bits.data_bits) / static_cast<double>(timing.data_bit_rate_bps));
}

namespace {

void add_line(BusBudget& budget, const BusTiming& timing, const char* what,
              int frames_per_cycle_x1000, int payload_bytes, bool fd) {
  if (frames_per_cycle_x1000 == 0 || budget.line_count >= kMaxBudgetLines) return;
  BudgetLine& line = budget.lines[budget.line_count++];
  line.what = what;
  line.frames_per_cycle_x1000 = frames_per_cycle_x1000;
  line.payload_bytes = payload_bytes;
  line.fd = fd;
  line.bits = fd ? fd_frame_worst_case_bits(payload_bytes, true)
                 : classic_frame_worst_case_bits(payload_bytes);
  line.time_us = frame_time_us(line.bits, timing) * frames_per_cycle_x1000 / 1000.0;
  budget.busy_us += line.time_us;
}

}  // namespace

ProtocolStatus compute_bus_budget(int bus, const BusTiming& timing, BusBudget& budget) {
  if (bus < 0 || bus >= kBusCount) return ProtocolStatus::kUnknownBus;
  if (timing.nominal_bit_rate_bps <= 0 || timing.data_bit_rate_bps <= 0 ||
      timing.cycle_period_us <= 0 || timing.heartbeat_period_us <= 0) {
    return ProtocolStatus::kOutOfRange;
  }
  CycleFrame frames[kMaxCycleFramesPerBus];
  const int count = cycle_frames(bus, frames);
  if (count < 0) return ProtocolStatus::kBufferTooSmall;
  int sync = 0, rpdo = 0, drive_tpdo = 0, ft_tpdo = 0, imu_tpdo = 0;
  for (int i = 0; i < count; ++i) {
    switch (frames[i].kind) {
      case CycleFrameKind::kSync:
        ++sync;
        break;
      case CycleFrameKind::kRpdo1:
        ++rpdo;
        break;
      case CycleFrameKind::kTpdo1:
        if (frames[i].payload_bytes == kDrivePdoBytes) {
          ++drive_tpdo;
        } else if (frames[i].payload_bytes == kFtPdoBytes) {
          ++ft_tpdo;
        } else {
          ++imu_tpdo;
        }
        break;
    }
  }
  BusBudget out;
  out.bus = bus;
  add_line(out, timing, "SYNC", 1000 * sync, 1, false);
  add_line(out, timing, "drive RPDO1", 1000 * rpdo, kDrivePdoBytes, true);
  add_line(out, timing, "drive TPDO1", 1000 * drive_tpdo, kDrivePdoBytes, true);
  add_line(out, timing, "FT TPDO1", 1000 * ft_tpdo, kFtPdoBytes, true);
  add_line(out, timing, "IMU TPDO1", 1000 * imu_tpdo, kImuPdoBytes, true);
  const int64_t heartbeats_x1000 =
      1000 * heartbeat_producer_count(bus) * timing.cycle_period_us / timing.heartbeat_period_us;
  add_line(out, timing, "heartbeat", static_cast<int>(heartbeats_x1000), 1, false);
  out.load = out.busy_us / static_cast<double>(timing.cycle_period_us);
  budget = out;
  return ProtocolStatus::kOk;
}

namespace {

// Appends to a fixed buffer; remembers truncation.
struct Writer {
  char* buffer;
  std::size_t capacity;
  std::size_t length = 0;
  bool truncated = false;

  void print(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    if (truncated || capacity == 0) {
      truncated = true;
      return;
    }
    va_list args;
    va_start(args, format);
    const int n = std::vsnprintf(buffer + length, capacity - length, format, args);
    va_end(args);
    if (n < 0 || static_cast<std::size_t>(n) >= capacity - length) {
      truncated = true;
      buffer[capacity - 1] = '\0';
      length = capacity - 1;
      return;
    }
    length += static_cast<std::size_t>(n);
  }
};

}  // namespace

ProtocolStatus write_bus_budget_table(const BusTiming& timing, char* buffer, std::size_t capacity,
                                      std::size_t& written) {
  Writer w{buffer, capacity};
  if (capacity > 0) buffer[0] = '\0';
  w.print(
      "CAN bus budget: worst-case stuffing, nominal %.1f Mbit/s, data %.1f Mbit/s (BRS), "
      "cycle %.1f ms, heartbeat %.0f ms\n",
      static_cast<double>(timing.nominal_bit_rate_bps) * 1e-6,
      static_cast<double>(timing.data_bit_rate_bps) * 1e-6,
      static_cast<double>(timing.cycle_period_us) * 1e-3,
      static_cast<double>(timing.heartbeat_period_us) * 1e-3);
  for (int bus = 0; bus < kBusCount; ++bus) {
    BusBudget budget;
    if (const ProtocolStatus s = compute_bus_budget(bus, timing, budget);
        s != ProtocolStatus::kOk) {
      written = w.length;
      return s;
    }
    w.print("bus %d\n  %-12s %8s %5s %7s %8s %9s %10s\n", bus, "frame", "n/cycle", "bytes",
            "format", "nom.bits", "data.bits", "us/cycle");
    for (int i = 0; i < budget.line_count; ++i) {
      const BudgetLine& l = budget.lines[i];
      w.print("  %-12s %8.2f %5d %7s %8d %9d %10.1f\n", l.what, l.frames_per_cycle_x1000 / 1000.0,
              l.payload_bytes, l.fd ? "FD" : "classic", l.bits.nominal_bits, l.bits.data_bits,
              l.time_us);
    }
    w.print("  total %.1f us of %.0f us: load %.1f %% (budget %.0f %%)%s\n", budget.busy_us,
            static_cast<double>(timing.cycle_period_us), 100.0 * budget.load, 100.0 * kMaxBusLoad,
            budget.load <= kMaxBusLoad ? "" : "  OVER BUDGET");
  }
  written = w.length;
  return w.truncated ? ProtocolStatus::kBufferTooSmall : ProtocolStatus::kOk;
}

}  // namespace hal::can
