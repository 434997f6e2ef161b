#pragma once
// The ground-truth statistics of a run (box, falls, foot slip, base estimation error), from the
// backend's GroundTruthObserver when it has one (the simulation), otherwise from the estimate
// (a fall judged from the estimated base height; box and slip unknown). Log and summary only:
// never an input of the control.
#include <array>

#include "firmware/backend.hpp"
#include "firmware/log_record.hpp"
#include "firmware/loop_summary.hpp"
#include "firmware/state_estimator.hpp"

namespace firmware {

class GroundTruthTracker {
 public:
  // observer: nullptr when the backend has no ground truth. fall_height_m: the base height
  // below which the robot has fallen (the robot config's <fall>).
  void configure(const GroundTruthObserver* observer, double fall_height_m) {
    observer_ = observer;
    fall_height_m_ = fall_height_m;
  }
  [[nodiscard]] bool available() const { return observer_ != nullptr; }
  [[nodiscard]] double box_x_m() const { return observer_->box_x_m(); }  // available() only
  // Activation: the soles' positions that the slip is measured from.
  void start();
  // After the step: the record's ground-truth fields and the summary's fall and slip.
  void observe(const Estimate& estimate, LogRecord& record, LoopSummary& summary) const;

 private:
  const GroundTruthObserver* observer_ = nullptr;
  double fall_height_m_ = 0.45;
  std::array<wbc::Vector3, 2> sole_start_m_{wbc::Vector3::Zero(), wbc::Vector3::Zero()};
};

}  // namespace firmware
