#pragma once
// The log of the loop, filled from the step apart from it: one LogRecord per tick and, when the
// SnapshotScheduler says so, a RegionSnapshot of the region in use (its outline: the convex
// hull of the x-y of the region's vertices, since the region is a vertical prism whose vertices
// are not one loop). No allocation.
#include <array>
#include <cstdint>
#include <string_view>

#include "balance/region.hpp"
#include "firmware/log_record.hpp"
#include "firmware/log_writer.hpp"

namespace firmware {

class ControlStep;
struct StepResult;

// The loop's state in LogRecord::fsm_state (names in the log header).
inline constexpr std::string_view kFsmNames[] = {"active", "hold", "fault", "safe"};
inline constexpr uint8_t kFsmActive = 0, kFsmHold = 1, kFsmFault = 2, kFsmSafe = 3;
// Why a region snapshot was taken (RegionSnapshot::label; names in the log header).
inline constexpr std::string_view kSnapshotLabels[] = {"contact_change", "ramp_or_move"};

// The step's part of the record (everything but the ground truth and the tick's total time).
void fill_step_record(const ControlStep& step, const StepResult& result, uint64_t tick,
                      double time_s, LogRecord& record);

class RegionSnapshots {
 public:
  void start() { scheduler_ = SnapshotScheduler{}; }
  // Pushes a snapshot into `log` when one is due (always when `contact_set_changed`).
  void on_tick(const ControlStep& step, uint64_t tick, bool contact_set_changed, bool ramping,
               LogWriter& log);
  // Pushes one now (nothing without a region).
  void push(const ControlStep& step, uint64_t tick, bool contact_set_changed, LogWriter& log);

 private:
  SnapshotScheduler scheduler_;
  RegionSnapshot snapshot_{};  // ~4 kB: a member, not on the control thread's stack
  std::array<Eigen::Vector2d, balance::kMaxRegionVertices> points_{};
  std::array<Eigen::Vector2d, balance::kMaxRegionVertices + 1> hull_{};
};

}  // namespace firmware
