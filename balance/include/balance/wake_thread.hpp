#pragma once
// A thread that sleeps until it is woken: the loop under RegionWorker and SectionThread. A wake
// is a counter increment (C++20 atomic wait / notify, a futex on Linux), so a wake that comes
// before the thread waits is not lost, and waking takes no lock and allocates nothing. start()
// creates the thread (configure time: it may allocate); stop() wakes it and joins it.
#include <atomic>
#include <cstdint>
#include <thread>

namespace balance {

class WakeThread {
 public:
  WakeThread() = default;
  WakeThread(const WakeThread&) = delete;
  WakeThread& operator=(const WakeThread&) = delete;
  ~WakeThread() { stop(); }

  // Runs body() on a new thread; body loops `while (wait(&seen))`. Not while running.
  template <class Body>
  void start(Body body) {
    stop_.store(false);
    thread_ = std::thread(body);
    running_ = true;
  }

  void wake() {
    wake_.fetch_add(1, std::memory_order_acq_rel);
    wake_.notify_one();
  }

  // On the thread: sleeps until a wake after *seen (the count it last saw, from 0); false when
  // the thread must return.
  [[nodiscard]] bool wait(std::uint32_t* seen) {
    wake_.wait(*seen, std::memory_order_acquire);
    *seen = wake_.load(std::memory_order_acquire);
    return !stop_.load(std::memory_order_acquire);
  }

  void stop() {
    if (!running_) return;
    stop_.store(true, std::memory_order_release);
    wake();
    thread_.join();
    running_ = false;
  }

  [[nodiscard]] bool running() const { return running_; }

 private:
  std::thread thread_;
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<bool> stop_{false};
  bool running_ = false;
};

}  // namespace balance
