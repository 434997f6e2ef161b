#include "hal/can/batch_io.hpp"

#include <cerrno>
#include <cstring>

#include "hal/can/socketcan_bus.hpp"

namespace hal::can {

namespace {
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

int BatchIo::send(int fd, const CanFrame* frames, int count) {
  int sent = 0;
  int attempts = 0;
  while (sent < count && attempts < 4) {
    const int n = count - sent < kMaxBatch ? count - sent : kMaxBatch;
    int prepared = 0;
    for (int i = 0; i < n; ++i) {
      const CanFrame& f = frames[sent + i];
      canfd_frame& b = buffers_[idx(i)];
      std::size_t bytes = 0;
      if (f.is_fd()) {
        if (to_canfd_frame(f, b) != CanStatus::kOk) break;
        bytes = CANFD_MTU;
      } else {
        can_frame c{};
        if (to_can_frame(f, c) != CanStatus::kOk) break;
        std::memcpy(&b, &c, sizeof c);
        bytes = CAN_MTU;
      }
      iov_[idx(i)].iov_base = &b;
      iov_[idx(i)].iov_len = bytes;
      msgs_[idx(i)] = mmsghdr{};
      msgs_[idx(i)].msg_hdr.msg_iov = &iov_[idx(i)];
      msgs_[idx(i)].msg_hdr.msg_iovlen = 1;
      ++prepared;
    }
    if (prepared == 0) {
      last_errno_ = EINVAL;
      return sent;
    }
    ++syscalls_;
    const int r = ::sendmmsg(fd, msgs_.data(), static_cast<unsigned>(prepared), MSG_DONTWAIT);
    if (r < 0) {
      last_errno_ = errno;
      if (errno != EINTR && errno != EAGAIN && errno != ENOBUFS) return sent;
      ++attempts;
      continue;
    }
    sent += r;
    if (r < prepared) ++attempts;
    if (prepared < n && r == prepared) {  // a frame that cannot convert: stop there
      last_errno_ = EINVAL;
      return sent;
    }
  }
  return sent;
}

int BatchIo::receive(int fd, CanFrame* out, int max, int64_t stamp_ns, bool& drained) {
  drained = true;
  const int n = max < kMaxBatch ? max : kMaxBatch;
  if (n <= 0) {
    drained = false;
    return 0;
  }
  for (int i = 0; i < n; ++i) {
    iov_[idx(i)].iov_base = &buffers_[idx(i)];
    iov_[idx(i)].iov_len = sizeof(canfd_frame);
    msgs_[idx(i)] = mmsghdr{};
    msgs_[idx(i)].msg_hdr.msg_iov = &iov_[idx(i)];
    msgs_[idx(i)].msg_hdr.msg_iovlen = 1;
  }
  int r = -1;
  do {
    ++syscalls_;
    r = ::recvmmsg(fd, msgs_.data(), static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
  } while (r < 0 && errno == EINTR);
  if (r < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    last_errno_ = errno;
    return -1;
  }
  drained = r < n;
  int k = 0;
  for (int i = 0; i < r; ++i) {
    CanFrame f;
    if (from_socket_bytes(&buffers_[idx(i)], msgs_[idx(i)].msg_len, f) != CanStatus::kOk) {
      ++invalid_received_;
      continue;
    }
    f.stamp_ns = stamp_ns;
    out[k++] = f;
  }
  return k;
}

}  // namespace hal::can
