#pragma once
// Worst-case bus load of the HRP-4 layout over one control cycle (ISO 11898-1:2015 frame
// formats, worst-case bit stuffing). Pure computation, no heap.
//
// Classic base frame (11-bit id), n data bytes, all bits at the nominal rate:
//   SOF 1 + id 11 + RTR 1 + IDE 1 + r0 1 + DLC 4 + data 8n + CRC 15 + CRC delimiter 1
//   + ACK slot 1 + ACK delimiter 1 + EOF 7 + intermission 3 = 47 + 8n bits,
//   plus stuff bits: the 34 + 8n bits from SOF to the end of the CRC sequence are stuffed (a
//   complement bit after 5 equal bits; a stuff bit starts the next run, so after the first one
//   every 4 bits can need one): at most floor((34 + 8n - 1) / 4).
// CAN FD base frame (FBFF), n data bytes, CRC-17 for n <= 16 and CRC-21 above:
//   arbitration phase at the nominal rate: SOF 1 + id 11 + RRS 1 + IDE 1 + FDF 1 + res 1 + BRS
//   1 = 17 bits (BRS counted whole at the nominal rate, an upper bound: the switch happens at
//   its sample point), and after the data phase CRC delimiter 1 (likewise counted nominal) +
//   ACK slot 1 + ACK delimiter 1 + EOF 7 + intermission 3 = 13 bits;
//   data phase (at the data rate with BRS): ESI 1 + DLC 4 + data 8n + stuff count 4 (3-bit Gray
//   code + parity) + CRC 17 / 21, plus fixed stuff bits in the CRC field (one before the stuff
//   count and one after every 4 bits of stuff count + CRC: 6 for CRC-17, 7 for CRC-21);
//   dynamic stuffing applies from SOF to the end of the data field (22 + 8n bits): at most
//   floor((22 + 8n - 1) / 4) stuff bits, of which at most floor((17 - 1) / 4) = 4 fall in the
//   arbitration phase; the bound counts those 4 at the nominal rate and the rest at the data
//   rate (the costlier split).
// Load per cycle: SYNC + every RPDO1 + every TPDO1 of the bus, plus the heartbeats of the bus's
// nodes and the master (1 byte, classic) averaged over their period (100 ms). Not included:
// EMCY (event-driven, only on a fault), SDO and NMT (configuration, before cyclic operation),
// error frames and retransmissions.
#include <cstddef>
#include <cstdint>

#include "hal/can/protocol_status.hpp"

namespace hal::can {

struct BusTiming {
  int64_t nominal_bit_rate_bps = 1'000'000;
  int64_t data_bit_rate_bps = 5'000'000;
  int64_t cycle_period_us = 5'000;
  int64_t heartbeat_period_us = 100'000;
};

// Worst-case length of one frame, split by the bit rate it is sent at.
struct FrameBits {
  int nominal_bits = 0;
  int data_bits = 0;
};

[[nodiscard]] FrameBits classic_frame_worst_case_bits(int payload_bytes);
// With brs == false the whole frame is at the nominal rate (data_bits == 0).
[[nodiscard]] FrameBits fd_frame_worst_case_bits(int payload_bytes, bool brs);
[[nodiscard]] double frame_time_us(const FrameBits& bits, const BusTiming& timing);

// One kind of frame in a bus's cycle.
struct BudgetLine {
  const char* what = "";  // "SYNC", "drive RPDO1", "drive TPDO1", "FT TPDO1", "IMU TPDO1", ...
  int frames_per_cycle_x1000 = 0;  // frames per cycle times 1000 (heartbeats are fractional)
  int payload_bytes = 0;
  bool fd = false;
  FrameBits bits;      // worst case, one frame
  double time_us = 0;  // worst case, all these frames in one cycle
};

inline constexpr int kMaxBudgetLines = 8;

struct BusBudget {
  int bus = 0;
  int line_count = 0;
  BudgetLine lines[kMaxBudgetLines];
  double busy_us = 0;  // worst-case bus time per cycle
  double load = 0;     // busy_us / cycle period (1.0 = 100 %)
};

inline constexpr double kMaxBusLoad = 0.60;  // the protocol's budget per bus

[[nodiscard]] ProtocolStatus compute_bus_budget(int bus, const BusTiming& timing,
                                                BusBudget& budget);

// Writes the budget table of every bus (one line per frame kind, the total and the load) into
// `buffer` (always NUL-terminated when capacity > 0). `written` receives the characters written
// without the NUL. kBufferTooSmall when the table was truncated.
[[nodiscard]] ProtocolStatus write_bus_budget_table(const BusTiming& timing, char* buffer,
                                                    std::size_t capacity, std::size_t& written);

}  // namespace hal::can
