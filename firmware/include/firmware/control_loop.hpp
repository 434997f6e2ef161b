#pragma once
// The 5 ms control loop of the paper's experiments, over whichever HAL backend it is given
// (BackendPorts: the ODE simulation or the CAN bus, built by backend_factory.hpp).
//
// configure(): configures the HAL with the model's joints, then the step (ControlStep: the
// estimator, the monitor, the controller, the scenario, the region workspace and worker), the
// CSV log writer and the summary. Everything that allocates happens here.
// activate(): settle ticks with the HAL inactive, HAL active, the step started (command state
// at the estimate, at rest; first region), the first region snapshot.
// tick(): deadline += 5 ms; the step (read -> estimate -> scenario -> region -> QP -> write);
// its log record and region snapshot, its part of the summary, the ground truth (the
// simulation backend only: log and summary, never the control); hal.wait_for_tick(deadline).
// On a controller failure the command holds (the controller's safe hold); on a HAL fault the
// loop deactivates the HAL and stops with the fault reported.
#include <atomic>
#include <cstdint>
#include <memory>

#include "firmware/backend.hpp"
#include "firmware/control_step.hpp"
#include "firmware/ground_truth.hpp"
#include "firmware/log_record.hpp"
#include "firmware/log_writer.hpp"
#include "firmware/loop_config.hpp"
#include "firmware/loop_summary.hpp"
#include "firmware/robot_model.hpp"
#include "firmware/stopwatch.hpp"
#include "firmware/tick_record.hpp"
#include "hal/deadline_timer.hpp"
#include "hal/robot_hal.hpp"

namespace firmware {

// What another thread may read while the loop runs (a progress display): relaxed atomics,
// stored once per tick, lock-free.
struct LoopProgress {
  std::atomic<uint64_t> ticks{0};
  std::atomic<double> min_margin_m{1e9};  // 1e9: no region yet
  std::atomic<bool> active{false};
};
static_assert(std::atomic<uint64_t>::is_always_lock_free &&
              std::atomic<double>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

class ControlLoop {
 public:
  ControlLoop();
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // `robot` and the backend behind `backend` outlive the loop.
  [[nodiscard]] LoopStatus configure(const LoopConfig& config, const RobotModel& robot,
                                     const BackendPorts& backend);
  [[nodiscard]] LoopStatus activate();
  // One tick: kOk, kDone (scenario finished or cap reached), kSafeStop or kHalFault.
  [[nodiscard]] LoopStatus tick();
  // Stops the worker and the log, fills the summary (call once, after the last tick).
  const LoopSummary& finish();
  // configure + activate + tick until done / fault + finish.
  [[nodiscard]] LoopStatus run(const LoopConfig& config, const RobotModel& robot,
                               const BackendPorts& backend);

  [[nodiscard]] const ControlStep& step() const { return step_; }
  [[nodiscard]] const LogRecord& last_record() const { return record_; }
  [[nodiscard]] const LoopSummary& summary() const { return recorder_.summary(); }
  // Safe to read from any thread during run().
  [[nodiscard]] const LoopProgress& progress() const { return progress_; }
  [[nodiscard]] hal::RobotHal& robot_hal() { return *backend_.hal; }
  [[nodiscard]] const wbc::ControllerInput& input() const { return step_.input(); }
  [[nodiscard]] const wbc::ControllerOutput& output() const { return step_.output(); }
  [[nodiscard]] const Estimate& estimate_now() const { return step_.estimate_now(); }
  [[nodiscard]] const ScenarioState& scenario() const { return step_.scenario(); }
  [[nodiscard]] const wbc::Model& model() const { return step_.model(); }
  // Test hook: the controller input the next tick starts from (e.g. to make the QP
  // infeasible).
  [[nodiscard]] wbc::ControllerInput& input_for_test() { return step_.input_for_test(); }
  [[nodiscard]] const MonitorSettings& monitor_settings() const { return step_.monitor_settings(); }
  // Region the controller used this tick (nullptr: none).
  [[nodiscard]] const balance::Region* region_in_use() const { return step_.input().region; }
  // The last command written to the HAL.
  [[nodiscard]] const hal::Commands& commands() const { return step_.commands(); }

 private:
  [[nodiscard]] LoopStatus configure_hal_for(const wbc::Model& model);
  [[nodiscard]] LoopStatus start_log();
  [[nodiscard]] LoopStatus on_fault();
  [[nodiscard]] LoopStatus end_of_tick(const StepResult& result);
  void hold_after_fault();
  // --realtime, unless the backend paces itself (the CAN master's real-time cycling).
  [[nodiscard]] bool pace_to_wall_clock() const {
    return config_.realtime && !backend_.paces_itself;
  }

  LoopConfig config_;
  BackendPorts backend_;
  bool configured_ = false, active_ = false, finished_ = false;
  ControlStep step_;
  // Log, summary, ground truth.
  std::unique_ptr<LogWriter> log_;
  LogRecord record_{};
  RegionSnapshots snapshots_;
  SummaryRecorder recorder_;
  GroundTruthTracker ground_truth_;
  // Run.
  int64_t deadline_ns_ = 0;
  hal::PerfCounters perf_;  // the tick's cycles and instructions, where the machine has them
  hal::PerfSample perf_start_;
  hal::DeadlineTimer wall_timer_;  // --realtime: absolute 5 ms deadlines on CLOCK_MONOTONIC
  uint64_t tick_ = 0;
  SteadyClock::time_point wall_start_{};
  SteadyClock::time_point tick_start_{};
  LoopProgress progress_;
};

}  // namespace firmware
