#pragma once
// One CAN or CAN FD frame as the protocol code and the bus see it, independent of the socket
// API (hal/can/socketcan_bus converts to and from struct canfd_frame). Fixed size, no
// allocation.
#include <array>
#include <cstdint>

namespace hal::can {

inline constexpr int kMaxFdPayload = 64;
inline constexpr int kMaxClassicPayload = 8;

struct CanFrame {
  enum Flags : uint8_t {
    kFd = 1u << 0,        // a CAN FD frame (payload up to 64 bytes)
    kBrs = 1u << 1,       // CAN FD bit-rate switch (data phase at the data bit rate)
    kExtended = 1u << 2,  // 29-bit identifier
    kRemote = 1u << 3,    // remote transmission request (classic only)
    kError = 1u << 4,     // an error frame reported by the controller (id = error class)
  };
  uint32_t id = 0;  // 11-bit (or 29-bit with kExtended) identifier, without flag bits
  uint8_t len = 0;  // payload bytes: 0..8 classic; 0..8, 12, 16, 20, 24, 32, 48, 64 FD
  uint8_t flags = 0;
  std::array<uint8_t, kMaxFdPayload> data{};
  int64_t stamp_ns = 0;  // receive time (CLOCK_MONOTONIC) or 0 when not known

  [[nodiscard]] bool is_fd() const { return (flags & kFd) != 0; }
  [[nodiscard]] bool is_error() const { return (flags & kError) != 0; }
};

// The CAN FD payload lengths (DLC 9..15 code 12, 16, 20, 24, 32, 48, 64 bytes).
[[nodiscard]] constexpr bool is_valid_fd_length(int len) {
  return (len >= 0 && len <= 8) || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

}  // namespace hal::can
