#include "hal/can/socketcan_bus.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hal::can {

namespace {

constexpr uint32_t kSffMax = 0x7FFu;
constexpr uint32_t kEffMax = 0x1FFFFFFFu;

CanStatus status_from_errno(int err) {
  switch (err) {
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
      return CanStatus::kWouldBlock;
    case ENOBUFS:
      return CanStatus::kNoBufferSpace;
    case ENETDOWN:
      return CanStatus::kNetworkDown;
    case ENODEV:
    case ENXIO:
      return CanStatus::kInterfaceNotFound;
    case EINVAL:
      return CanStatus::kInvalidFrame;
    case EMSGSIZE:
      return CanStatus::kFrameTooLong;
    default:
      return CanStatus::kIoError;
  }
}

uint32_t linux_id(const CanFrame& f) {
  uint32_t id = f.id;
  if (f.is_error()) return (id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  if ((f.flags & CanFrame::kExtended) != 0) id |= CAN_EFF_FLAG;
  if ((f.flags & CanFrame::kRemote) != 0) id |= CAN_RTR_FLAG;
  return id;
}

// Id and format flags from a kernel can_id (shared by classic and FD frames).
void id_from_linux(uint32_t can_id, CanFrame& out) {
  if ((can_id & CAN_ERR_FLAG) != 0) {
    out.flags = static_cast<uint8_t>(out.flags | CanFrame::kError);
    out.id = can_id & CAN_ERR_MASK;
  } else if ((can_id & CAN_EFF_FLAG) != 0) {
    out.flags = static_cast<uint8_t>(out.flags | CanFrame::kExtended);
    out.id = can_id & CAN_EFF_MASK;
  } else {
    out.id = can_id & CAN_SFF_MASK;
  }
}

int64_t to_ns(const timespec& t) { return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec; }

timespec from_ns(int64_t ns) {
  if (ns < 0) ns = 0;
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1000000000);
  t.tv_nsec = static_cast<long>(ns % 1000000000);
  return t;
}

// ppoll over a set of descriptors with a deadline; EINTR resumes with the time left.
// One clock read per call (the first ppoll takes the whole timeout): under User-Mode Linux,
// which has no vDSO clock, each read is a system call (~150 us on a loaded host).
CanStatus poll_until(pollfd* fds, int count, int64_t timeout_ns) {
  if (timeout_ns < 0) timeout_ns = 0;
  const int64_t deadline = monotonic_ns() + timeout_ns;
  timespec left = from_ns(timeout_ns);
  for (;;) {
    const int r = ::ppoll(fds, static_cast<nfds_t>(count), &left, nullptr);
    if (r > 0) return CanStatus::kOk;
    if (r == 0) return CanStatus::kTimeout;
    if (errno != EINTR) return CanStatus::kIoError;
    left = from_ns(deadline - monotonic_ns());
  }
}

}  // namespace

const char* to_string(CanStatus status) {
  switch (status) {
    case CanStatus::kOk:
      return "ok";
    case CanStatus::kInterfaceNotFound:
      return "interface not found";
    case CanStatus::kSocketUnsupported:
      return "CAN sockets unsupported by this kernel (EAFNOSUPPORT)";
    case CanStatus::kSocketFailed:
      return "socket failed";
    case CanStatus::kBadName:
      return "bad interface name";
    case CanStatus::kTooManyFilters:
      return "too many filters";
    case CanStatus::kOptionFailed:
      return "socket option failed";
    case CanStatus::kBindFailed:
      return "bind failed";
    case CanStatus::kNotOpen:
      return "bus not open";
    case CanStatus::kWouldBlock:
      return "would block (send buffer full)";
    case CanStatus::kNoBufferSpace:
      return "no buffer space (transmit queue full)";
    case CanStatus::kNetworkDown:
      return "network down";
    case CanStatus::kQueueFull:
      return "queue full";
    case CanStatus::kFrameTooLong:
      return "frame too long";
    case CanStatus::kInvalidFrame:
      return "invalid frame";
    case CanStatus::kFdNotSupported:
      return "CAN FD not supported by the interface";
    case CanStatus::kTimeout:
      return "timeout";
    case CanStatus::kIoError:
      return "I/O error";
  }
  return "unknown";
}

const char* to_string(CanErrorReason reason) {
  switch (reason) {
    case CanErrorReason::kNone:
      return "none";
    case CanErrorReason::kBusOff:
      return "bus-off";
    case CanErrorReason::kErrorPassive:
      return "error-passive";
    case CanErrorReason::kErrorWarning:
      return "error-warning";
    case CanErrorReason::kOverflow:
      return "controller buffer overflow";
    case CanErrorReason::kNoAck:
      return "no ACK";
    case CanErrorReason::kTxTimeout:
      return "TX timeout";
    case CanErrorReason::kTransceiver:
      return "transceiver";
    case CanErrorReason::kProtocolViolation:
      return "protocol violation";
    case CanErrorReason::kBusError:
      return "bus error";
    case CanErrorReason::kLostArbitration:
      return "lost arbitration";
    case CanErrorReason::kRestarted:
      return "controller restarted";
    case CanErrorReason::kBackToActive:
      return "back to error-active";
    case CanErrorReason::kControllerOther:
      return "controller problem";
    case CanErrorReason::kCount:
      break;
  }
  return "unknown";
}

bool BusConfig::add_filter(uint32_t id, uint32_t mask, bool extended) {
  if (filter_count >= kMaxFilters) return false;
  filters[static_cast<std::size_t>(filter_count++)] = CanFilter{id, mask, extended};
  return true;
}

CanErrorInfo decode_error(const CanFrame& frame) {
  CanErrorInfo info;
  if (!frame.is_error()) return info;
  auto set = [&info](CanErrorReason r) { info.reasons |= 1u << static_cast<unsigned>(r); };
  const uint32_t cls = frame.id;
  const uint8_t crtl = frame.len > 1 ? frame.data[1] : 0;
  if ((cls & CAN_ERR_TX_TIMEOUT) != 0) set(CanErrorReason::kTxTimeout);
  if ((cls & CAN_ERR_LOSTARB) != 0) set(CanErrorReason::kLostArbitration);
  if ((cls & CAN_ERR_CRTL) != 0) {
    bool known = false;
    if ((crtl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) {
      set(CanErrorReason::kOverflow);
      known = true;
    }
    if ((crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      set(CanErrorReason::kErrorWarning);
      known = true;
    }
    if ((crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      set(CanErrorReason::kErrorPassive);
      known = true;
    }
    if ((crtl & CAN_ERR_CRTL_ACTIVE) != 0) {
      set(CanErrorReason::kBackToActive);
      known = true;
    }
    if (!known) set(CanErrorReason::kControllerOther);
  }
  if ((cls & CAN_ERR_PROT) != 0) set(CanErrorReason::kProtocolViolation);
  if ((cls & CAN_ERR_TRX) != 0) set(CanErrorReason::kTransceiver);
  if ((cls & CAN_ERR_ACK) != 0) set(CanErrorReason::kNoAck);
  if ((cls & CAN_ERR_BUSOFF) != 0) set(CanErrorReason::kBusOff);
  if ((cls & CAN_ERR_BUSERROR) != 0) set(CanErrorReason::kBusError);
  if ((cls & CAN_ERR_RESTARTED) != 0) set(CanErrorReason::kRestarted);
  if ((cls & CAN_ERR_CNT) != 0 && frame.len >= 8) {
    info.has_counters = true;
    info.tx_error_count = frame.data[6];
    info.rx_error_count = frame.data[7];
  }
  // The enum is ordered by severity: the first reason present is the primary one.
  for (unsigned r = 1; r < static_cast<unsigned>(CanErrorReason::kCount); ++r) {
    if ((info.reasons & (1u << r)) != 0) {
      info.primary = static_cast<CanErrorReason>(r);
      break;
    }
  }
  return info;
}

CanStatus validate(const CanFrame& f) {
  const bool extended = (f.flags & CanFrame::kExtended) != 0;
  const bool remote = (f.flags & CanFrame::kRemote) != 0;
  const bool brs = (f.flags & CanFrame::kBrs) != 0;
  if (f.is_error()) {
    if (f.id > CAN_ERR_MASK || f.is_fd() || f.len > kMaxClassicPayload) {
      return CanStatus::kInvalidFrame;
    }
    return CanStatus::kOk;
  }
  if (f.id > (extended ? kEffMax : kSffMax)) return CanStatus::kInvalidFrame;
  if (f.is_fd()) {
    if (remote) return CanStatus::kInvalidFrame;  // CAN FD has no remote frames
    if (f.len > kMaxFdPayload) return CanStatus::kFrameTooLong;
    if (!is_valid_fd_length(f.len)) return CanStatus::kInvalidFrame;
    return CanStatus::kOk;
  }
  if (brs) return CanStatus::kInvalidFrame;  // bit-rate switch exists only in FD frames
  if (f.len > kMaxClassicPayload) return CanStatus::kFrameTooLong;
  return CanStatus::kOk;
}

CanStatus to_can_frame(const CanFrame& in, can_frame& out) {
  if (in.is_fd()) return CanStatus::kInvalidFrame;
  const CanStatus s = validate(in);
  if (s != CanStatus::kOk) return s;
  std::memset(&out, 0, sizeof out);
  out.can_id = linux_id(in);
  out.len = in.len;  // for a remote frame: the requested length (DLC)
  if ((in.flags & CanFrame::kRemote) == 0) std::memcpy(out.data, in.data.data(), in.len);
  return CanStatus::kOk;
}

CanStatus to_canfd_frame(const CanFrame& in, canfd_frame& out) {
  if (!in.is_fd()) return CanStatus::kInvalidFrame;
  const CanStatus s = validate(in);
  if (s != CanStatus::kOk) return s;
  std::memset(&out, 0, sizeof out);
  out.can_id = linux_id(in);
  out.len = in.len;
  // CANFD_FDF stays unset: it only marks FD frames where one struct carries both kinds; the
  // frame size (CANFD_MTU) already says FD.
  out.flags = (in.flags & CanFrame::kBrs) != 0 ? CANFD_BRS : 0;
  std::memcpy(out.data, in.data.data(), in.len);
  return CanStatus::kOk;
}

CanStatus from_can_frame(const can_frame& in, CanFrame& out) {
  out = CanFrame{};
  id_from_linux(in.can_id, out);
  if (!out.is_error() && (in.can_id & CAN_RTR_FLAG) != 0) {
    out.flags = static_cast<uint8_t>(out.flags | CanFrame::kRemote);
  }
  if (in.len > CAN_MAX_DLEN) return CanStatus::kFrameTooLong;
  out.len = in.len;
  if ((out.flags & CanFrame::kRemote) == 0) std::memcpy(out.data.data(), in.data, in.len);
  return CanStatus::kOk;
}

CanStatus from_canfd_frame(const canfd_frame& in, CanFrame& out) {
  out = CanFrame{};
  id_from_linux(in.can_id, out);
  if ((in.can_id & CAN_RTR_FLAG) != 0 && !out.is_error()) return CanStatus::kInvalidFrame;
  if (in.len > CANFD_MAX_DLEN) return CanStatus::kFrameTooLong;
  if (!is_valid_fd_length(in.len)) return CanStatus::kInvalidFrame;
  out.flags = static_cast<uint8_t>(out.flags | CanFrame::kFd);
  if ((in.flags & CANFD_BRS) != 0) out.flags = static_cast<uint8_t>(out.flags | CanFrame::kBrs);
  out.len = in.len;
  std::memcpy(out.data.data(), in.data, in.len);
  return CanStatus::kOk;
}

CanStatus from_socket_bytes(const void* buffer, std::size_t bytes, CanFrame& out) {
  if (bytes == CAN_MTU) {
    can_frame f;
    std::memcpy(&f, buffer, sizeof f);
    return from_can_frame(f, out);
  }
  if (bytes == CANFD_MTU) {
    canfd_frame f;
    std::memcpy(&f, buffer, sizeof f);
    return from_canfd_frame(f, out);
  }
  return CanStatus::kInvalidFrame;
}

int64_t monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

CanStatus SocketCanBus::fail(CanStatus status, int err) {
  last_errno_ = err;
  close();
  return status;
}

CanStatus SocketCanBus::open(const char* interface, const BusConfig& config) {
  close();
  stats_ = BusStats{};
  last_error_ = CanErrorInfo{};
  last_errno_ = 0;
  const std::size_t n = interface != nullptr ? ::strnlen(interface, IFNAMSIZ) : 0;
  if (n == 0 || n >= IFNAMSIZ || n >= name_.size()) return CanStatus::kBadName;
  if (config.filter_count < 0 || config.filter_count > kMaxFilters) {
    return CanStatus::kTooManyFilters;
  }

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    // EPROTONOSUPPORT: CAN core present but no CAN_RAW protocol.
    const bool unsupported = err == EAFNOSUPPORT || err == EPROTONOSUPPORT;
    return fail(unsupported ? CanStatus::kSocketUnsupported : CanStatus::kSocketFailed, err);
  }

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface, n);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    return fail(err == ENODEV ? CanStatus::kInterfaceNotFound : CanStatus::kOptionFailed, err);
  }
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd_, SIOCGIFMTU, &ifr) < 0) return fail(CanStatus::kOptionFailed, errno);
  mtu_ = ifr.ifr_mtu;

  auto set_int = [this](int level, int option, int value) {
    return ::setsockopt(fd_, level, option, &value, sizeof value) == 0;
  };
  if (!set_int(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1)) return fail(CanStatus::kOptionFailed, errno);
  if (config.filter_count > 0) {
    std::array<can_filter, kMaxFilters> kf{};
    for (int i = 0; i < config.filter_count; ++i) {
      const CanFilter& f = config.filters[static_cast<std::size_t>(i)];
      can_filter& k = kf[static_cast<std::size_t>(i)];
      // The format bit is part of the match and remote frames never pass.
      k.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
      k.can_mask =
          (f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    const auto bytes =
        static_cast<socklen_t>(sizeof(can_filter) * static_cast<std::size_t>(config.filter_count));
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(), bytes) != 0) {
      return fail(CanStatus::kOptionFailed, errno);
    }
  }
  const can_err_mask_t err_mask = config.error_mask & CAN_ERR_MASK;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    return fail(CanStatus::kOptionFailed, errno);
  }
  if (!set_int(SOL_CAN_RAW, CAN_RAW_LOOPBACK, config.loopback ? 1 : 0) ||
      !set_int(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, config.receive_own ? 1 : 0) ||
      !set_int(SOL_SOCKET, SO_RXQ_OVFL, 1)) {
    return fail(CanStatus::kOptionFailed, errno);
  }
  if (config.send_buffer_bytes > 0 && !set_int(SOL_SOCKET, SO_SNDBUF, config.send_buffer_bytes)) {
    return fail(CanStatus::kOptionFailed, errno);
  }
  if (config.receive_buffer_bytes > 0 &&
      !set_int(SOL_SOCKET, SO_RCVBUF, config.receive_buffer_bytes)) {
    return fail(CanStatus::kOptionFailed, errno);
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return fail(CanStatus::kBindFailed, errno);
  }

  name_.fill('\0');
  std::memcpy(name_.data(), interface, n);
  rx_iov_.iov_base = &rx_frame_;
  rx_iov_.iov_len = sizeof rx_frame_;
  rx_msg_ = msghdr{};
  rx_msg_.msg_iov = &rx_iov_;
  rx_msg_.msg_iovlen = 1;
  rx_msg_.msg_control = rx_control_.data();
  return CanStatus::kOk;
}

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  mtu_ = 0;
}

CanStatus SocketCanBus::send(const CanFrame& frame) {
  if (fd_ < 0) return CanStatus::kNotOpen;
  if (frame.is_error()) return CanStatus::kInvalidFrame;  // only controllers raise those
  union {
    can_frame classic;
    canfd_frame fd;
  } buf;
  std::size_t bytes = 0;
  CanStatus s;
  if (frame.is_fd()) {
    s = to_canfd_frame(frame, buf.fd);
    if (s == CanStatus::kOk && mtu_ != static_cast<int>(CANFD_MTU)) s = CanStatus::kFdNotSupported;
    bytes = CANFD_MTU;
  } else {
    s = to_can_frame(frame, buf.classic);
    bytes = CAN_MTU;
  }
  if (s != CanStatus::kOk) return s;
  for (;;) {
    const ssize_t w = ::write(fd_, &buf, bytes);
    if (w == static_cast<ssize_t>(bytes)) {
      ++stats_.frames_sent;
      return CanStatus::kOk;
    }
    if (w >= 0) return CanStatus::kIoError;  // a partial CAN frame cannot happen
    if (errno == EINTR) continue;
    last_errno_ = errno;
    const CanStatus e = status_from_errno(errno);
    if (e == CanStatus::kWouldBlock) ++stats_.would_block;
    if (e == CanStatus::kNoBufferSpace) ++stats_.no_buffer_space;
    return e;
  }
}

CanStatus SocketCanBus::flush_send(FrameQueue& queue) {
  if (fd_ < 0) return CanStatus::kNotOpen;
  while (const CanFrame* f = queue.front()) {
    const CanStatus s = send(*f);
    if (s == CanStatus::kOk) {
      queue.pop_front();
      continue;
    }
    // A frame the bus can never take would block the queue forever: drop it, say why.
    if (s == CanStatus::kInvalidFrame || s == CanStatus::kFrameTooLong ||
        s == CanStatus::kFdNotSupported) {
      queue.pop_front();
      ++stats_.invalid_dropped;
    }
    return s;
  }
  return CanStatus::kOk;
}

CanStatus SocketCanBus::poll_receive(FrameQueue& queue) {
  if (fd_ < 0) return CanStatus::kNotOpen;
  for (;;) {
    if (queue.full()) {
      // Full: tell the caller only if something is still waiting in the socket.
      const ssize_t p = ::recv(fd_, &rx_frame_, sizeof rx_frame_, MSG_PEEK | MSG_DONTWAIT);
      return p > 0 ? CanStatus::kQueueFull : CanStatus::kOk;
    }
    rx_msg_.msg_controllen = rx_control_.size();
    rx_msg_.msg_flags = 0;
    const ssize_t r = ::recvmsg(fd_, &rx_msg_, MSG_DONTWAIT);
    if (r < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return CanStatus::kOk;  // drained
      last_errno_ = errno;
      return status_from_errno(errno);
    }
    const int64_t stamp = monotonic_ns();
    for (cmsghdr* c = CMSG_FIRSTHDR(&rx_msg_); c != nullptr; c = CMSG_NXTHDR(&rx_msg_, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::memcpy(&stats_.kernel_rx_dropped, CMSG_DATA(c), sizeof stats_.kernel_rx_dropped);
      }
    }
    CanFrame frame;
    if (from_socket_bytes(&rx_frame_, static_cast<std::size_t>(r), frame) != CanStatus::kOk) {
      ++stats_.rx_invalid;
      continue;
    }
    frame.stamp_ns = stamp;
    if (frame.is_error()) {
      ++stats_.error_frames;
      last_error_ = decode_error(frame);
    }
    ++stats_.frames_received;
    (void)queue.push(frame);  // cannot fail: checked full() above
  }
}

CanStatus SocketCanBus::wait_readable(int64_t timeout_ns) {
  if (fd_ < 0) return CanStatus::kNotOpen;
  pollfd p{fd_, POLLIN, 0};
  const CanStatus s = poll_until(&p, 1, timeout_ns);
  if (s == CanStatus::kIoError) last_errno_ = errno;
  return s;
}

CanStatus wait_any_readable(SocketCanBus* const* buses, int count, int64_t timeout_ns,
                            bool* ready) {
  constexpr int kMax = 16;
  if (buses == nullptr || ready == nullptr || count <= 0 || count > kMax) {
    return CanStatus::kNotOpen;
  }
  std::array<pollfd, kMax> fds{};
  for (int i = 0; i < count; ++i) {
    if (buses[i] == nullptr || !buses[i]->is_open()) return CanStatus::kNotOpen;
    fds[static_cast<std::size_t>(i)] = pollfd{buses[i]->fd(), POLLIN, 0};
  }
  const CanStatus s = poll_until(fds.data(), count, timeout_ns);
  for (int i = 0; i < count; ++i) {
    ready[i] = s == CanStatus::kOk && (fds[static_cast<std::size_t>(i)].revents & POLLIN) != 0;
  }
  return s;
}

}  // namespace hal::can
