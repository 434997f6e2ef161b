#pragma once
// One Linux SocketCAN bus (CAN_RAW socket, CAN FD frames enabled), non-blocking, for the
// real-time loop: open() does every system setup; afterwards send / poll_receive / flush_send /
// wait_readable make one system call per frame (or per wait), never block (except the bounded
// wait) and never allocate. Errors are statuses, no exceptions.
//
// Receive timestamps: CLOCK_MONOTONIC read right after each recvmsg() returns (the time the
// frame reached this process, not the kernel's arrival time; SO_TIMESTAMP would give
// CLOCK_REALTIME, which the loop does not use).
//
// Not thread-safe: one bus object belongs to one thread.
#include <linux/can.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/frame_queue.hpp"

namespace hal::can {

enum class CanStatus : uint8_t {
  kOk,
  kInterfaceNotFound,  // no interface of that name (ENODEV)
  kSocketUnsupported,  // socket(PF_CAN) failed with EAFNOSUPPORT: the kernel has no CAN
  kSocketFailed,       // socket() failed otherwise (EMFILE, EPERM, ...)
  kBadName,            // empty name or longer than IFNAMSIZ - 1
  kTooManyFilters,     // more than kMaxFilters acceptance filters
  kOptionFailed,       // a setsockopt / ioctl of open() failed
  kBindFailed,         // bind() to the interface failed
  kNotOpen,            // a call on a closed bus
  kWouldBlock,         // EAGAIN: the socket's send buffer is full (or nothing to read)
  kNoBufferSpace,      // ENOBUFS: the interface's transmit queue is full (frame dropped)
  kNetworkDown,        // ENETDOWN: the interface is down
  kQueueFull,          // the caller's queue is full (frames stay in the socket / are kept)
  kFrameTooLong,       // payload longer than 8 (classic) or 64 (FD) bytes
  kInvalidFrame,       // bad FD length, id out of range, remote FD frame, BRS without FD, ...
  kFdNotSupported,     // an FD frame on an interface whose MTU is classic CAN (16)
  kTimeout,            // wait_readable: nothing arrived in time
  kIoError,            // read / write / poll failed otherwise (see last_errno())
};
[[nodiscard]] const char* to_string(CanStatus status);

// An acceptance filter: a received data frame passes when (frame id & mask) == (id & mask) and
// its format (11-bit / 29-bit) is `extended`. Remote frames never pass.
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool extended = false;
};

inline constexpr int kMaxFilters = 32;

// Controller error classes the socket reports as error frames (CAN_RAW_ERR_FILTER bits of
// linux/can/error.h: TX timeout, lost arbitration, controller problems, protocol violations,
// transceiver, no ACK, bus-off, bus error, restarted).
inline constexpr uint32_t kDefaultErrorMask = 0x1FFu;

struct BusConfig {
  std::array<CanFilter, kMaxFilters> filters{};
  int filter_count = 0;  // 0: accept every data frame (the kernel's default filter)
  uint32_t error_mask = kDefaultErrorMask;  // 0: no error frames
  bool receive_own = false;  // CAN_RAW_RECV_OWN_MSGS: also receive what this socket sent
  bool loopback = true;      // CAN_RAW_LOOPBACK: other sockets of this host see our frames
  // SO_SNDBUF in bytes (0: the kernel's default). Small values bound how many commands can
  // queue up in the kernel (they would be stale when they finally leave); the kernel doubles
  // the value and enforces a minimum.
  int send_buffer_bytes = 0;
  int receive_buffer_bytes = 0;  // SO_RCVBUF, likewise

  // Appends a filter; false when kMaxFilters are already set.
  [[nodiscard]] bool add_filter(uint32_t id, uint32_t mask, bool extended = false);
};

// Why an error frame was raised (linux/can/error.h), most severe first. An error frame can
// carry several; CanErrorInfo::primary is the most severe of them.
enum class CanErrorReason : uint8_t {
  kNone,
  kBusOff,
  kErrorPassive,  // controller reached error-passive (RX or TX)
  kErrorWarning,  // controller reached the warning level (RX or TX)
  kOverflow,      // controller RX / TX buffer overflow
  kNoAck,
  kTxTimeout,
  kTransceiver,
  kProtocolViolation,
  kBusError,
  kLostArbitration,
  kRestarted,
  kBackToActive,  // controller recovered to error-active
  kControllerOther,
  kCount,
};
[[nodiscard]] const char* to_string(CanErrorReason reason);

struct CanErrorInfo {
  uint32_t reasons = 0;  // bit (1 << CanErrorReason) for every reason present
  CanErrorReason primary = CanErrorReason::kNone;
  bool has_counters = false;  // CAN_ERR_CNT: the error counters below are valid
  uint8_t tx_error_count = 0;
  uint8_t rx_error_count = 0;
  [[nodiscard]] bool has(CanErrorReason r) const {
    return (reasons & (1u << static_cast<unsigned>(r))) != 0;
  }
};
// Decodes an error frame (CanFrame::kError). A frame without kError gives reasons == 0.
[[nodiscard]] CanErrorInfo decode_error(const CanFrame& frame);

// Conversions to / from the kernel's structs. Classic frames use struct can_frame (CAN_MTU
// bytes), FD frames struct canfd_frame (CANFD_MTU bytes): CanFrame::kFd selects.
[[nodiscard]] CanStatus validate(const CanFrame& frame);
[[nodiscard]] CanStatus to_can_frame(const CanFrame& in, can_frame& out);
[[nodiscard]] CanStatus to_canfd_frame(const CanFrame& in, canfd_frame& out);
[[nodiscard]] CanStatus from_can_frame(const can_frame& in, CanFrame& out);
[[nodiscard]] CanStatus from_canfd_frame(const canfd_frame& in, CanFrame& out);
// What read() returned: `bytes` is CAN_MTU (classic) or CANFD_MTU (FD); other sizes are
// kInvalidFrame.
[[nodiscard]] CanStatus from_socket_bytes(const void* buffer, std::size_t bytes, CanFrame& out);

struct BusStats {
  uint64_t frames_sent = 0;
  uint64_t frames_received = 0;  // data frames and error frames moved into a queue
  uint64_t error_frames = 0;
  uint64_t would_block = 0;      // EAGAIN on send
  uint64_t no_buffer_space = 0;  // ENOBUFS on send
  uint64_t invalid_dropped = 0;  // frames flush_send dropped because they can never be sent
  uint64_t rx_invalid = 0;       // reads of an unexpected size (ignored)
  // Frames the kernel dropped for this socket because its receive buffer was full
  // (SO_RXQ_OVFL counter, cumulative since open).
  uint32_t kernel_rx_dropped = 0;
};

class SocketCanBus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus() { close(); }
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Creates the socket, enables FD frames, sets filters and options, binds to `interface`.
  // Closes a previously open socket first. On failure the bus stays closed.
  [[nodiscard]] CanStatus open(const char* interface, const BusConfig& config = BusConfig{});
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] int mtu() const { return mtu_; }  // 72: CAN FD interface, 16: classic
  [[nodiscard]] const char* interface() const { return name_.data(); }

  // One frame, never blocking. kWouldBlock / kNoBufferSpace: not sent, try again later.
  [[nodiscard]] CanStatus send(const CanFrame& frame);
  // Sends from the front of `queue` until it is empty or the socket refuses; frames not sent
  // stay queued, in order. Returns kOk when the queue is empty, else the reason it stopped
  // (kWouldBlock, kNoBufferSpace, kNetworkDown, ...). A frame that can never be sent (invalid,
  // too long, FD on a classic interface) is dropped and its status returned.
  [[nodiscard]] CanStatus flush_send(FrameQueue& queue);
  // Reads every frame the socket holds into `queue` without blocking: kOk when the socket is
  // drained, kQueueFull when the queue filled up first (the rest stays in the socket).
  // Error frames are queued like data frames (kError) and also kept in last_error().
  [[nodiscard]] CanStatus poll_receive(FrameQueue& queue);
  // Waits at most timeout_ns (0: just test) for a frame to read (ppoll). kOk, kTimeout.
  [[nodiscard]] CanStatus wait_readable(int64_t timeout_ns);

  [[nodiscard]] const BusStats& stats() const { return stats_; }
  [[nodiscard]] const CanErrorInfo& last_error() const { return last_error_; }
  [[nodiscard]] int last_errno() const { return last_errno_; }

 private:
  CanStatus fail(CanStatus status, int err);

  int fd_ = -1;
  int mtu_ = 0;
  int last_errno_ = 0;
  std::array<char, 16> name_{};
  BusStats stats_{};
  CanErrorInfo last_error_{};
  // recvmsg state, set up at open() so receiving needs no setup per call.
  canfd_frame rx_frame_{};
  iovec rx_iov_{};
  msghdr rx_msg_{};
  alignas(cmsghdr) std::array<unsigned char, 64> rx_control_{};
};

// Waits at most timeout_ns until any of the `count` buses has a frame to read; ready[i] is set
// for each readable one. kOk (at least one ready), kTimeout, kNotOpen, kIoError. count <= 16.
[[nodiscard]] CanStatus wait_any_readable(SocketCanBus* const* buses, int count, int64_t timeout_ns,
                                          bool* ready);

// CLOCK_MONOTONIC in ns (the clock of CanFrame::stamp_ns).
[[nodiscard]] int64_t monotonic_ns();

}  // namespace hal::can
