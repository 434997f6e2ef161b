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

// The outline's hull drops a point whose turn is at most this (m^2: twice the triangle's area).
// The prism's top and bottom copies of a vertex differ in x, y by rounding (~1e-16 m): with 0
// the hull kept or dropped such a twin by the sign of that rounding, so a change of the region
// in its last bits changed the logged outline's vertex count. Over a 0.3 m edge this is a
// sideways offset of ~3e-12 m, far below the 9 printed digits.
inline constexpr double kSnapshotHullTurnTolerance_m2 = 1e-12;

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
