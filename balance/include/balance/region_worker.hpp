#pragma once
// Continuous recomputation (the paper's section V-C): a worker thread recomputes the region
// from the newest contact set and publishes the newest result. The control thread talks to it
// through two triple buffers: submit() and acquire_latest() are wait-free, lock-free and
// allocation-free; start() (configure time) allocates everything and starts the thread.
#include <atomic>
#include <cstdint>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/wake_thread.hpp"

namespace balance {

// Single-producer single-consumer triple buffer: the writer fills back(), publish() swaps it
// with the middle slot; the reader's acquire() takes the middle slot if it is newer.
template <typename T>
class TripleBuffer {
 public:
  [[nodiscard]] bool create() {
    slots_.reset(new (std::nothrow) T[3]);
    return slots_ != nullptr;
  }
  T& back() { return slots_[back_]; }
  void publish() {
    const std::uint8_t prev =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
  }
  // Returns true if a newer value was taken; front() is the reader's current value.
  bool acquire() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    return true;
  }
  const T& front() const { return slots_[front_]; }
  T& front() { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kFresh = 0x4, kIndex = 0x3;
  std::unique_ptr<T[]> slots_;
  std::uint8_t back_ = 0, front_ = 1;
  std::atomic<std::uint8_t> middle_{2};
};

class RegionWorker {
 public:
  RegionWorker() = default;
  RegionWorker(const RegionWorker&) = delete;
  RegionWorker& operator=(const RegionWorker&) = delete;
  ~RegionWorker() { stop(); }

  // Configure time: allocates the buffers and the workspace, starts the thread.
  [[nodiscard]] bool start(RegionMethod method, const RegionSettings& settings);
  void stop();

  // Control thread: hands over the newest contact set (copied) and wakes the worker.
  void submit(const BalanceProblem& problem);
  // Control thread: the newest region published, nullptr before the first one. Valid until the
  // next acquire_latest(). Regions whose status is not kOk are published too (check status).
  [[nodiscard]] const Region* acquire_latest();
  // Sequence number (1, 2, ...) of the submission the region from acquire_latest() came from.
  [[nodiscard]] std::uint64_t latest_sequence() const {
    return have_region_ ? output_.front().sequence : 0;
  }
  [[nodiscard]] std::uint64_t computed_count() const {
    return computed_.load(std::memory_order_acquire);
  }

 private:
  struct Input {
    BalanceProblem problem;
    std::uint64_t sequence = 0;
  };
  struct Output {
    Region region;
    std::uint64_t sequence = 0;
  };
  void run();

  RegionMethod method_ = RegionMethod::kExact;
  RegionSettings settings_;
  BalanceDataPtr data_;
  TripleBuffer<Input> input_;
  TripleBuffer<Output> output_;
  std::atomic<std::uint64_t> computed_{0};
  std::uint64_t submitted_ = 0;
  bool have_region_ = false;
  WakeThread thread_;  // last: stopped (joined) before the members it uses go
};

}  // namespace balance
