#pragma once
// Single-producer single-consumer lock-free ring of fixed capacity, for handing log records
// from the control thread to the writer thread. push() is wait-free and allocation-free: when
// the ring is full it drops the record, counts the drop and returns false, so a slow disk can
// never stall the control loop. Exactly one thread may push and exactly one may pop.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace firmware {

template <class T, std::size_t N>
class LogRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "records are copied with plain assignment");
  static_assert(std::atomic<uint64_t>::is_always_lock_free);

 public:
  static constexpr std::size_t kCapacity = N;

  LogRing() = default;
  LogRing(const LogRing&) = delete;
  LogRing& operator=(const LogRing&) = delete;

  // Producer thread only. Wait-free; false (and one more drop) when full.
  [[nodiscard]] bool push(const T& value) {
    const uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ >= N) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ >= N) {
        // Only the producer writes the counter: a load + store avoids a locked RMW.
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[tail & kMask] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer thread only. False when empty.
  [[nodiscard]] bool pop(T& out) {
    const uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & kMask];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Any thread; approximate while the other side is running.
  [[nodiscard]] std::size_t size() const {
    const uint64_t tail = tail_.load(std::memory_order_acquire);
    const uint64_t head = head_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(tail - head);
  }
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] uint64_t pushed() const { return tail_.load(std::memory_order_acquire); }
  [[nodiscard]] uint64_t popped() const { return head_.load(std::memory_order_acquire); }
  [[nodiscard]] uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

  // Only while neither side is running.
  void reset() {
    head_.store(0, std::memory_order_relaxed);
    tail_.store(0, std::memory_order_relaxed);
    dropped_.store(0, std::memory_order_relaxed);
    head_cache_ = 0;
    tail_cache_ = 0;
  }

 private:
  static constexpr uint64_t kMask = N - 1;
  static constexpr std::size_t kLine = 64;  // keep the two sides' indices on separate lines

  // Producer side: its index, its view of the consumer's, its drop counter.
  alignas(kLine) std::atomic<uint64_t> tail_{0};
  uint64_t head_cache_ = 0;
  std::atomic<uint64_t> dropped_{0};
  // Consumer side.
  alignas(kLine) std::atomic<uint64_t> head_{0};
  uint64_t tail_cache_ = 0;
  alignas(kLine) std::array<T, N> slots_{};
};

}  // namespace firmware
