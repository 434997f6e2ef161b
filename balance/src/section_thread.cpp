#include "balance/section_thread.hpp"

#include <cstddef>
#include <new>

#include "balance_data.hpp"
#include "cross_section.hpp"

namespace balance {

// The thread's own buffers for one cross-section (what BalanceData holds for the caller).
struct SectionThread::Workspace {
  std::unique_ptr<std::byte[]> lp_memory;
  LpWorkspace lp;
  std::unique_ptr<Eigen::Vector2d[]> polygon;
  std::unique_ptr<Eigen::Vector2d[]> polygon_tmp;
  std::unique_ptr<int[]> stack;
  std::unique_ptr<bool[]> keep;
  detail::HalfPlane clip[kMaxClipEdges];
  detail::SectionScratch scratch;
};

namespace {

template <typename T>
std::unique_ptr<T[]> zeroed_array(int n, const T& zero) {
  std::unique_ptr<T[]> p(new (std::nothrow) T[static_cast<std::size_t>(n)]);
  if (p)
    for (int i = 0; i < n; ++i) p[i] = zero;  // touch the pages now, not in the first call
  return p;
}

}  // namespace

SectionThread::SectionThread() = default;
SectionThread::~SectionThread() { stop(); }

bool SectionThread::start() {
  if (thread_.running()) return false;
  auto ws = std::unique_ptr<Workspace>(new (std::nothrow) Workspace);
  if (!ws) return false;
  const LpCapacity cap = detail::section_lp_capacity();
  const std::size_t bytes = lp_memsize(cap);
  ws->lp_memory.reset(new (std::nothrow) std::byte[bytes]());
  ws->polygon = zeroed_array<Eigen::Vector2d>(kMaxPolygonVertices, Eigen::Vector2d::Zero());
  ws->polygon_tmp = zeroed_array<Eigen::Vector2d>(kMaxPolygonVertices + kMaxBoundVertices,
                                                  Eigen::Vector2d::Zero());
  ws->stack = zeroed_array<int>(4 * kMaxPolygonVertices, 0);
  ws->keep = zeroed_array<bool>(kMaxPolygonVertices, false);
  if (!ws->lp_memory || !ws->polygon || !ws->polygon_tmp || !ws->stack || !ws->keep) return false;
  if (lp_create(cap, ws->lp_memory.get(), bytes, &ws->lp) != LpStatus::kOk) return false;
  ws->scratch.lp = &ws->lp;
  ws->scratch.polygon = ws->polygon.get();
  ws->scratch.polygon_tmp = ws->polygon_tmp.get();
  ws->scratch.stack = ws->stack.get();
  ws->scratch.keep = ws->keep.get();
  ws->scratch.clip = ws->clip;
  workspace_ = std::move(ws);
  thread_.start([this] { run(); });
  return true;
}

void SectionThread::stop() { thread_.stop(); }

// Takes the next section of the current job (either thread): false when all are taken.
bool SectionThread::claim(int* section) {
  std::uint64_t c = claim_.load(std::memory_order_acquire);
  for (;;) {
    const int next = static_cast<int>(c & 0xffffu);
    const int count = static_cast<int>((c >> 16) & 0xffffu);
    if (next >= count) return false;
    if (claim_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel,
                                     std::memory_order_acquire)) {
      *section = next;
      return true;
    }
  }
}

void SectionThread::run_job(const detail::SectionJob& job, int count,
                            detail::SectionScratch& caller) {
  const std::uint64_t generation = ++job_generation_;
  job_ = &job;
  claim_.store((generation << 32) | (static_cast<std::uint64_t>(count) << 16),
               std::memory_order_release);
  if (thread_.running()) thread_.wake();
  bool mine[kMaxAccelerations] = {};
  int j = 0;
  while (claim(&j)) {
    detail::run_section(job, caller, j);
    mine[j] = true;
  }
  // The sections the thread took: wait until it has finished them.
  for (int k = 0; k < count; ++k) {
    if (mine[k]) continue;
    for (std::uint64_t v = done_[k].load(std::memory_order_acquire); v != generation;
         v = done_[k].load(std::memory_order_acquire))
      done_[k].wait(v, std::memory_order_acquire);
  }
}

void SectionThread::run() {
  std::uint32_t seen = 0;
  while (thread_.wait(&seen)) {
    int j = 0;
    while (claim(&j)) {
      const std::uint64_t generation = job_generation_;
      detail::run_section(*job_, workspace_->scratch, j);
      computed_.fetch_add(1, std::memory_order_relaxed);
      done_[j].store(generation, std::memory_order_release);
      done_[j].notify_one();
    }
  }
}

void attach_section_thread(BalanceData& data, SectionThread* thread) {
  data.section_thread = thread;
}

}  // namespace balance
