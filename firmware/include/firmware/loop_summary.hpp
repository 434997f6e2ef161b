#pragma once
// What a run of the loop reports (LoopSummary), how it is accumulated tick by tick
// (SummaryRecorder, apart from the step: it reads the step's log record and state) and its
// one-screen print.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/input_monitor.hpp"
#include "firmware/log_record.hpp"
#include "firmware/loop_config.hpp"
#include "hal/perf_counters.hpp"
#include "hal/types.hpp"

namespace firmware {

class ControlStep;
struct StepResult;

struct ContactStats {
  int samples = 0;
  double sum_sq = 0.0;
  double max_abs = 0.0;
  [[nodiscard]] double rms() const;
};

struct LoopSummary {
  LoopStatus outcome = LoopStatus::kOk;
  hal::Fault fault;
  int fault_bus = -1;  // bus backends: the bus and node of the fault (-1 / 0: none)
  int fault_node = 0;
  int fault_hold_ticks = 0;  // run(): ticks the backend cycled with the drives stopped
  uint64_t ticks = 0;
  double time_s = 0.0;
  // Right / left hand: |target - estimated normal force| over the ticks the hand is regulated
  // outside its own ramps (ScenarioState::regulated: from the end of its ramp-in to the start
  // of its ramp-out, the left hand's push excluded).
  std::array<ContactStats, 2> force_error{};
  double box_start_x_m = 0.0, box_end_x_m = 0.0;
  double min_margin_m = 1e9;  // command CoM vs the region in use (ticks with a region)
  int ticks_without_region = 0;
  int qp_failures = 0;  // ticks whose QP failed (not counting the held ones below)
  // Ticks held by the QP's per-tick change budget (ControllerStatus::kQpContinued).
  int qp_held_ticks = 0;
  // Ticks whose estimate() did not return kOk (no foot contact, a stale, non-finite or invalid
  // reading: the estimate was held or only partly updated); the log has the status per tick.
  int estimator_degraded_ticks = 0;
  // Falls and slips (ground truth of the simulator, for the summary and tests only). Without
  // it (the CAN backend: the simulator is another process) `fell` is judged from the estimated
  // base height and the box and the slip are unknown (the emulator reports them).
  bool ground_truth = false;
  bool fell = false;                 // base below the fall height (ground_truth.cpp)
  double base_height_min_m = 1e9;    // simulator base (BODY) height
  double foot_slip_max_m = 0.0;      // horizontal sole displacement since activation
  int com_outside_region_ticks = 0;  // command CoM outside the region in use (margin < 0)
  // The first fault the input monitor detected (fault kNone: none); the loop then runs the
  // scenario's safe behaviour for the rest of the run.
  MonitorEvent detected;
  int safe_mode_ticks = 0;
  double wall_time_s = 0.0;      // activate .. finish, wall clock
  int overruns = 0;              // ticks that missed their deadline (realtime: the wall-clock one)
  double max_lateness_us = 0.0;  // realtime: the worst overrun
  int region_computations = 0;
  int region_inline_computations = 0;  // of them in the tick (inline, auto)
  int regions_superseded = 0;          // auto: worker regions a newer inline one replaced
  int regions_late = 0;                // worker, realtime: ticks a due region was not ready
  double region_compute_max_us = 0.0;  // inline mode: the loop's region computation
  // Region age (RegionUpdater::age_ticks) over the ticks: its median, its maximum and the
  // ticks with a region older than the newest due contact set.
  uint64_t region_age_p50_ticks = 0, region_age_max_ticks = 0;
  int region_stale_ticks = 0;
  double tick_p50_us = 0.0, tick_p99_us = 0.0, tick_max_us = 0.0;
  // Hardware counters of the tick's computation (hal/perf_counters.hpp), where the machine has
  // them; otherwise hw_counters false and hw_counters_reason says why.
  bool hw_counters = false;
  std::string hw_counters_reason;
  uint64_t tick_instructions_p50 = 0, tick_instructions_max = 0;
  uint64_t tick_cycles_p50 = 0, tick_cycles_max = 0;
  int qp_iterations_max = 0;
  double qp_iterations_mean = 0.0;
  uint64_t log_records_dropped = 0;
  std::string log_path;
};

class SummaryRecorder {
 public:
  static constexpr std::size_t kAgeBins = 64;
  // Configure time: reserves the tick times of `duration_s`.
  void configure(const LoopConfig& config, bool ground_truth, double duration_s);
  [[nodiscard]] LoopSummary& summary() { return summary_; }
  [[nodiscard]] const LoopSummary& summary() const { return summary_; }
  // After each step: force errors of the regulated hands, the margin of the command CoM, the
  // QP's outcome, the safe-behaviour ticks, the detected fault and the region's statistics.
  void add_step(const ControlStep& step, const StepResult& result, const LogRecord& record);
  // A step that stopped at a HAL fault: its detected fault and QP outcome, if it got that far.
  void add_faulted_step(const ControlStep& step, const StepResult& result);
  void add_tick_time_us(double us);
  // The tick's hardware counts (only called where the machine has counters).
  void add_tick_counts(const hal::PerfSample& counts);
  // After the last tick: the region's statistics, the tick-time percentiles and the mean QP
  // iterations.
  void finish(const ControlStep& step);

 private:
  LoopSummary summary_;
  std::vector<double> tick_us_;                       // reserved at configure
  std::vector<hal::PerfSample> tick_counts_;          // reserved at configure
  std::array<uint64_t, kAgeBins> region_age_bins_{};  // last bin: kAgeBins - 1 ticks or older
  double qp_iterations_sum_ = 0.0;
};

// Prints the one-screen summary.
void print_summary(const LoopSummary& summary, const LoopConfig& config);

}  // namespace firmware
