#pragma once
// Batched frame I/O on an open SocketCAN socket (sendmmsg / recvmmsg): one system call moves a
// whole cycle's frames of a bus. Under User-Mode Linux a system call costs ~80 us, so the
// per-frame calls of SocketCanBus (send / poll_receive) would take more than a 5 ms cycle for
// the 77 cycle frames of the four buses. Buffers are members: no allocation, no exceptions.
// Not thread-safe (one object per thread).
#include <linux/can.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <array>
#include <cstdint>

#include "hal/can/can_frame.hpp"

namespace hal::can {

class BatchIo {
 public:
  static constexpr int kMaxBatch = 64;

  // Sends frames[0..count) in order; a partial send (full socket buffer) is retried a few times.
  // Returns the frames sent (< count: the rest was dropped, last_errno() says why). Frames that
  // do not convert (invalid length, ...) stop the batch.
  [[nodiscard]] int send(int fd, const CanFrame* frames, int count);
  // Receives what the socket holds, at most `max` frames (<= kMaxBatch per call), without
  // blocking; every frame stamped with `stamp_ns`. Returns the count (0: nothing), or -1 on an
  // error other than EAGAIN. `drained` is true when the socket had no more frames than that.
  [[nodiscard]] int receive(int fd, CanFrame* out, int max, int64_t stamp_ns, bool& drained);

  [[nodiscard]] uint64_t syscalls() const { return syscalls_; }
  [[nodiscard]] uint64_t invalid_received() const { return invalid_received_; }
  [[nodiscard]] int last_errno() const { return last_errno_; }

 private:
  std::array<canfd_frame, kMaxBatch> buffers_{};
  std::array<iovec, kMaxBatch> iov_{};
  std::array<mmsghdr, kMaxBatch> msgs_{};
  uint64_t syscalls_ = 0;
  uint64_t invalid_received_ = 0;
  int last_errno_ = 0;
};

}  // namespace hal::can
