#pragma once
// An optional second thread for the exact method's cross-sections. With one attached to a
// workspace (attach_section_thread), compute_region(RegionMethod::kExact) computes the K
// per-acceleration cross-sections on the calling thread and on this one, each thread taking the
// next section not yet taken, and merges them in acceleration order: the region is bit-identical
// to the single-thread call's (a section's result does not depend on the thread or the workspace
// that computed it). start() (configure time) allocates the thread's own section workspace and
// starts the thread; a call then neither allocates nor creates a thread, and wakes the thread
// through a futex (std::atomic wait / notify). Off unless attached; the 3D hull that follows the
// sections stays on the calling thread.
#include <atomic>
#include <cstdint>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/capacity.hpp"
#include "balance/wake_thread.hpp"

namespace balance {

namespace detail {
struct SectionJob;
struct SectionScratch;
}  // namespace detail

class SectionThread {
 public:
  SectionThread();
  SectionThread(const SectionThread&) = delete;
  SectionThread& operator=(const SectionThread&) = delete;
  ~SectionThread();

  // Configure time: allocates (and touches) the thread's workspace, starts the thread. False if
  // out of memory or already running.
  [[nodiscard]] bool start();
  void stop();
  [[nodiscard]] bool running() const { return thread_.running(); }
  // Cross-sections this thread computed since it started (the others ran on the callers).
  [[nodiscard]] std::uint64_t sections_computed() const {
    return computed_.load(std::memory_order_relaxed);
  }

  // Internal (the exact method): runs sections 0 .. count - 1 of job on the calling thread (in
  // caller's scratch) and on this thread; returns when every section is done. One call at a
  // time per SectionThread. Without a running thread the caller computes them all.
  void run_job(const detail::SectionJob& job, int count, detail::SectionScratch& caller);

 private:
  struct Workspace;
  void run();
  bool claim(int* section);

  std::unique_ptr<Workspace> workspace_;
  // The current job: its generation's low 32 bits, section count (16 bits), next section (16
  // bits). job_ and job_generation_ are written before it and read by the thread only after it
  // took a section of that job.
  std::atomic<std::uint64_t> claim_{0};
  const detail::SectionJob* job_ = nullptr;
  std::uint64_t job_generation_ = 0;                         // 1, 2, ...: 64 bits, never wraps
  std::atomic<std::uint64_t> done_[kMaxAccelerations] = {};  // generation that finished section j
  std::atomic<std::uint64_t> computed_{0};
  WakeThread thread_;  // last: stopped (joined) before the members it uses go
};

// compute_region(kExact) on data shares its cross-sections with thread (a started
// SectionThread; nullptr detaches). The thread is not owned and must outlive the attachment;
// two workspaces may share one thread only if their calls never overlap.
void attach_section_thread(BalanceData& data, SectionThread* thread);

}  // namespace balance
