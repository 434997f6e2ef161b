#include "firmware/ground_truth.hpp"

#include <algorithm>
#include <limits>

namespace firmware {

void GroundTruthTracker::start() {
  if (observer_ == nullptr) return;
  for (int f = 0; f < 2; ++f)
    sole_start_m_[static_cast<std::size_t>(f)] = observer_->sole_position_m(f);
}

void GroundTruthTracker::observe(const Estimate& estimate, LogRecord& record,
                                 LoopSummary& summary) const {
  double base_z = 0.0;
  if (observer_ != nullptr) {
    record.box_x_m = observer_->box_x_m();
    const wbc::Vector3 base = observer_->base_position_m();
    record.base_position_error_m = (estimate.q.base_position_m - base).norm();
    base_z = base.z();
    for (int f = 0; f < 2; ++f) {
      const wbc::Vector3 d =
          observer_->sole_position_m(f) - sole_start_m_[static_cast<std::size_t>(f)];
      summary.foot_slip_max_m = std::max(summary.foot_slip_max_m, d.head<2>().norm());
    }
  } else {
    // No simulator in this process: the box is unknown, a fall is judged from the estimate.
    record.box_x_m = std::numeric_limits<double>::quiet_NaN();
    record.base_position_error_m = std::numeric_limits<double>::quiet_NaN();
    base_z = estimate.q.base_position_m.z();
  }
  record.base_height_m = base_z;
  summary.base_height_min_m = std::min(summary.base_height_min_m, base_z);
  if (base_z < fall_height_m_) summary.fell = true;
  record.foot_slip_m = summary.foot_slip_max_m;
}

}  // namespace firmware
