#pragma once
// Fixed-capacity FIFO ring of CAN frames over caller-owned storage, for the bus's receive and
// send queues. The storage is given once (FrameQueue) or embedded (StaticFrameQueue<N>); no
// operation allocates. Single-threaded: one owner pushes and pops (the control thread).
#include <array>
#include <cstdint>

#include "hal/can/can_frame.hpp"

namespace hal::can {

class FrameQueue {
 public:
  FrameQueue() = default;
  // storage must outlive the queue and hold `capacity` frames (capacity <= 0: a queue that is
  // always full and empty).
  FrameQueue(CanFrame* storage, int capacity)
      : storage_(storage), capacity_(storage != nullptr && capacity > 0 ? capacity : 0) {}
  FrameQueue(const FrameQueue&) = delete;
  FrameQueue& operator=(const FrameQueue&) = delete;

  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ >= capacity_; }
  // push() calls refused because the queue was full (the frame was not stored).
  [[nodiscard]] uint64_t rejected() const { return rejected_; }

  // False (and the frame is not stored) when full: the oldest frames are never overwritten,
  // so a consumer that falls behind sees a gap it can count, not silently reordered data.
  [[nodiscard]] bool push(const CanFrame& frame) {
    if (full()) {
      ++rejected_;
      return false;
    }
    storage_[wrap(head_ + size_)] = frame;
    ++size_;
    return true;
  }
  // The oldest frame, or nullptr when empty.
  [[nodiscard]] const CanFrame* front() const { return empty() ? nullptr : &storage_[head_]; }
  // The i-th oldest frame (0 = front), or nullptr when i is out of range.
  [[nodiscard]] const CanFrame* at(int i) const {
    return (i < 0 || i >= size_) ? nullptr : &storage_[wrap(head_ + i)];
  }
  void pop_front() {
    if (empty()) return;
    head_ = wrap(head_ + 1);
    --size_;
  }
  [[nodiscard]] bool pop(CanFrame& out) {
    if (empty()) return false;
    out = storage_[head_];
    pop_front();
    return true;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

 protected:
  // Rebinds to new storage (StaticFrameQueue's move target); drops the content.
  void rebind(CanFrame* storage, int capacity) {
    storage_ = storage;
    capacity_ = capacity;
    clear();
  }

 private:
  [[nodiscard]] int wrap(int i) const { return i >= capacity_ ? i - capacity_ : i; }

  CanFrame* storage_ = nullptr;
  int capacity_ = 0;
  int head_ = 0;
  int size_ = 0;
  uint64_t rejected_ = 0;
};

// A queue with its storage inside (N frames of ~80 bytes: place large ones statically or in a
// member, not on a small thread stack).
template <int N>
class StaticFrameQueue : public FrameQueue {
  static_assert(N > 0, "capacity must be positive");

 public:
  StaticFrameQueue() { rebind(buffer_.data(), N); }

 private:
  std::array<CanFrame, N> buffer_{};
};

}  // namespace hal::can
