#include "balance/region_worker.hpp"

namespace balance {

bool RegionWorker::start(RegionMethod method, const RegionSettings& settings) {
  if (thread_.running()) return false;
  method_ = method;
  settings_ = settings;
  data_ = make_balance_data();
  if (!data_ || !input_.create() || !output_.create()) return false;
  thread_.start([this] { run(); });
  return true;
}

void RegionWorker::stop() { thread_.stop(); }

void RegionWorker::submit(const BalanceProblem& problem) {
  Input& slot = input_.back();
  slot.problem = problem;
  slot.sequence = ++submitted_;
  input_.publish();
  thread_.wake();
}

const Region* RegionWorker::acquire_latest() {
  if (output_.acquire()) have_region_ = true;
  return have_region_ ? &output_.front().region : nullptr;
}

void RegionWorker::run() {
  std::uint32_t seen = 0;
  while (thread_.wait(&seen)) {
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
