#include "balance/region_worker.hpp"

namespace balance {

bool RegionWorker::start(RegionMethod method, const RegionSettings& settings) {
  if (running_) return false;
  method_ = method;
  settings_ = settings;
  data_ = make_balance_data();
  if (!data_ || !input_.create() || !output_.create()) return false;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
  running_ = true;
  return true;
}

void RegionWorker::stop() {
  if (!running_) return;
  stop_.store(true, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_acq_rel);
  wake_.notify_one();
  thread_.join();
  running_ = false;
}

void RegionWorker::submit(const BalanceProblem& problem) {
  Input& slot = input_.back();
  slot.problem = problem;
  slot.sequence = ++submitted_;
  input_.publish();
  wake_.fetch_add(1, std::memory_order_acq_rel);
  wake_.notify_one();
}

const Region* RegionWorker::acquire_latest() {
  if (output_.acquire()) have_region_ = true;
  return have_region_ ? &output_.front().region : nullptr;
}

void RegionWorker::run() {
  std::uint32_t seen = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    wake_.wait(seen, std::memory_order_acquire);
    seen = wake_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) break;
    if (!input_.acquire()) continue;
    const Input& in = input_.front();
    Output& out = output_.back();
    (void)compute_region(in.problem, method_, settings_, *data_, out.region);
    out.sequence = in.sequence;
    output_.publish();
    computed_.fetch_add(1, std::memory_order_acq_rel);
  }
}

}  // namespace balance
