#pragma once
// The 5 ms control loop of the paper's experiments on the ODE simulation, through the HAL.
//
// configure(): loads the HRP-4 model, builds the scene (sim::PhysicsWorld: robot, table, box of
// the scenario's mass) and its HAL backend (sim::SimRobotHal: firmware alone picks the
// backend), sizes the controller, the estimator, the balance-region worker (mode kWorker) and
// the CSV log writer. Everything that allocates happens here.
// activate(): HAL active; the command state q_cmd starts at the estimated configuration, v = 0.
// tick(): deadline += 5 ms; hal.read; estimate; scenario; region; controller (linearised about
// the command state, measured forces from the estimate); hal.write(q_next joints); command
// state = q_next / v_next; one LogRecord; hal.wait_for_tick(deadline). Ground truth from the
// simulator goes to the log only (box x, base estimation error), never into the control.
// On a controller failure the command holds (the controller's safe hold); on a HAL fault the
// loop deactivates the HAL and stops with the fault reported.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "balance/balance_region.hpp"
#include "balance/region_worker.hpp"
#include "firmware/input_monitor.hpp"
#include "firmware/log_record.hpp"
#include "firmware/log_writer.hpp"
#include "firmware/scenario.hpp"
#include "firmware/state_estimator.hpp"
#include "hal/can/can_robot_hal.hpp"
#include "hal/deadline_timer.hpp"
#include "hal/robot_hal.hpp"
#include "hal/types.hpp"
#include "sim/physics_world.hpp"
#include "sim/sim_robot_hal.hpp"
#include "wbc/balance_problem.hpp"
#include "wbc/controller.hpp"

namespace firmware {

enum class RegionMode : uint8_t { kWorker, kInline };
// The HAL backend (firmware alone chooses it). kCan is the SocketCAN master of hal/ (issue 5).
enum class Backend : uint8_t { kSim, kCan };

enum class LoopStatus : uint8_t {
  kOk,
  kDone,        // the scenario finished (or the duration cap was reached)
  kHalFault,    // the HAL reported a fault: deactivated, see fault()
  kModelError,  // the HRP-4 model or surfaces did not load
  kSimError,    // the physics world could not be created / reset
  kHalError,    // configure / activate / read refused (not a fault)
  kEstimatorError,
  kControllerError,     // init_controller failed
  kRegionError,         // the worker did not start / the first region failed
  kLogError,            // the log writer did not start
  kBackendUnavailable,  // the requested backend is not built in this binary
  kSafeStop,            // the input monitor detected a fault; the safe behaviour ran to its end
  kWrongState,
};
[[nodiscard]] const char* to_string(LoopStatus status);

struct LoopConfig {
  ScenarioId scenario = ScenarioId::kBoxPush;
  Backend backend = Backend::kSim;
  // Pace the loop to the wall clock (absolute 5 ms deadlines, clock_nanosleep); otherwise the
  // simulation runs as fast as it can, in lock-step. Over CAN: the master's real-time cycling
  // (sleep to each deadline) instead of lock-step with the emulated drives.
  bool realtime = false;
  // CAN backend: the four interfaces (bus 0..3 of hal/can/bus_layout.hpp).
  std::array<std::string, 4> can_interfaces{"vcan0", "vcan1", "vcan2", "vcan3"};
  // The paper's CoM admittance task (section IV-B) on the regulated hand contacts.
  bool com_admittance = true;
  RegionMode region_mode = RegionMode::kWorker;
  std::string log_path;         // empty: no log
  double duration_cap_s = 0.0;  // > 0: stop after this much controller time
  int log_digits = 9;           // significant digits in the CSV (17: exact)
  ScenarioSettings scenario_settings;
  // Simulator: a saturated-P servo of Kp_j = this x effort_j N m/rad (see sim::ServoConfig);
  // 0 gives the rigid ODE motor.
  double servo_stiffness_per_effort = 100.0;
  double region_tolerance_m = 1e-3;  // exact method
  // Test hook: the simulated table top this much above its scripted height (a contact the
  // script expects where there is none).
  double table_top_offset_m = 0.0;
  int region_every_ticks = 20;  // recomputation period during force ramps
  // Worker mode: a region is adopted exactly this many ticks after its contact set was
  // submitted (lock-step: the loop waits for it if the worker is late; realtime: it keeps
  // the previous region and counts a late one), so runs are reproducible bit for bit.
  int region_latency_ticks = 4;
};

struct ContactStats {
  int samples = 0;
  double sum_sq = 0.0;
  double max_abs = 0.0;
  [[nodiscard]] double rms() const;
};

struct LoopSummary {
  LoopStatus outcome = LoopStatus::kOk;
  hal::Fault fault;
  int fault_bus = -1;  // CAN backend: the bus and node of the fault (-1 / 0: none)
  int fault_node = 0;
  int fault_hold_ticks = 0;  // run(): ticks the backend cycled with the drives stopped
  uint64_t ticks = 0;
  double time_s = 0.0;
  std::array<ContactStats, 2> force_error{};  // right / left hand, regulated phases
  double box_start_x_m = 0.0, box_end_x_m = 0.0;
  double min_margin_m = 1e9;  // command CoM vs the region in use (ticks with a region)
  int ticks_without_region = 0;
  int qp_failures = 0;
  // Falls and slips (ground truth of the simulator, for the summary and tests only). Without
  // it (the CAN backend: the simulator is another process) `fell` is judged from the estimated
  // base height and the box and the slip are unknown (the emulator reports them).
  bool ground_truth = false;
  bool fell = false;                 // base below kFallHeight_m or a foot lifted / slid away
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
  int regions_late = 0;                // worker, realtime: ticks a due region was not ready
  double region_compute_max_us = 0.0;  // inline mode: the loop's region computation
  double tick_p50_us = 0.0, tick_p99_us = 0.0, tick_max_us = 0.0;
  int qp_iterations_max = 0;
  double qp_iterations_mean = 0.0;
  uint64_t log_records_dropped = 0;
  std::string log_path;
};

// Prints the one-screen summary.
void print_summary(const LoopSummary& summary, const LoopConfig& config);

class ControlLoop {
 public:
  ControlLoop();
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  [[nodiscard]] LoopStatus configure(const LoopConfig& config);
  [[nodiscard]] LoopStatus activate();
  // One tick: kOk, kDone (scenario finished or cap reached) or kHalFault.
  [[nodiscard]] LoopStatus tick();
  // Stops the worker and the log, fills the summary (call once, after the last tick).
  const LoopSummary& finish();
  // configure + activate + tick until done / fault + finish.
  [[nodiscard]] LoopStatus run(const LoopConfig& config);

  [[nodiscard]] const LogRecord& last_record() const { return record_; }
  [[nodiscard]] const LoopSummary& summary() const { return summary_; }
  // The simulation backend and its world (the sim backend only: test hooks and ground truth).
  [[nodiscard]] sim::SimRobotHal& sim_hal() { return *sim_hal_; }
  [[nodiscard]] const sim::PhysicsWorld& world() const { return *world_; }
  [[nodiscard]] hal::RobotHal& robot_hal() { return *hal_; }
  [[nodiscard]] const wbc::ControllerInput& input() const { return input_; }
  [[nodiscard]] const wbc::ControllerOutput& output() const { return output_; }
  [[nodiscard]] const Estimate& estimate_now() const { return estimate_; }
  [[nodiscard]] const ScenarioState& scenario() const { return scenario_; }
  [[nodiscard]] const wbc::Model& model() const { return *model_; }
  // Test hooks: the HAL backend's sensor-fault injection, and the controller input the next
  // tick starts from (e.g. to make the QP infeasible).
  [[nodiscard]] wbc::ControllerInput& input_for_test() { return input_; }
  [[nodiscard]] const MonitorSettings& monitor_settings() const { return monitor_settings_; }
  // Region the controller used this tick (nullptr: none).
  [[nodiscard]] const balance::Region* region_in_use() const { return input_.region; }
  // The last command written to the HAL.
  [[nodiscard]] const hal::Commands& commands() const { return commands_; }

 private:
  void hold_after_fault();
  [[nodiscard]] LoopStatus configure_sim_backend(const LoopConfig& config);
  [[nodiscard]] LoopStatus configure_can_backend(const LoopConfig& config);
  // --realtime on the simulation: the loop sleeps to each deadline itself (over CAN the
  // master's real-time cycling does).
  [[nodiscard]] bool pace_to_wall_clock() const {
    return config_.realtime && config_.backend == Backend::kSim;
  }
  [[nodiscard]] bool update_region(bool due);
  [[nodiscard]] bool build_region_problem();
  [[nodiscard]] bool submit_region(uint64_t due_tick);
  void push_snapshot(bool contact_set_changed);

  LoopConfig config_;
  bool configured_ = false, active_ = false, finished_ = false;
  std::unique_ptr<wbc::Model> model_;
  wbc::SurfaceSet surfaces_;
  std::unique_ptr<sim::PhysicsWorld> world_;
  std::unique_ptr<hal::RobotHal> hal_;
  sim::SimRobotHal* sim_hal_ = nullptr;       // == hal_ on the sim backend
  hal::can::CanRobotHal* can_hal_ = nullptr;  // == hal_ on the CAN backend
  hal::HalConfig hal_config_;
  hal::Readings readings_;
  hal::Commands commands_;
  EstimatorSettings estimator_settings_;
  EstimatorState estimator_;
  Estimate estimate_;
  ContactHints hints_;
  wbc::ControllerSettings controller_settings_;
  std::unique_ptr<wbc::ControllerData> controller_;
  wbc::ControllerInput input_;
  wbc::ControllerOutput output_;
  wbc::Data kinematics_;           // forward kinematics of the command state
  wbc::Data measured_kinematics_;  // forward kinematics of the estimate (sensors)
  ScenarioMeasurements measured_;
  ScenarioState scenario_;
  MonitorSettings monitor_settings_;
  MonitorState monitor_;
  void latch_fault(MonitorFault fault, const MonitorEvent& event);
  ScenarioSurfaces scenario_surfaces_;
  // Region.
  std::unique_ptr<balance::BalanceProblem> problem_;
  std::unique_ptr<balance::Region> region_;  // inline mode
  balance::BalanceDataPtr region_data_;
  std::unique_ptr<balance::RegionWorker> worker_;
  wbc::BalanceProblemSettings problem_settings_;
  int ticks_since_region_ = 0;
  uint32_t region_sequence_ = 0;
  bool pending_ = false, deferred_ = false;  // worker: a submission in flight / one asked for
  uint64_t pending_sequence_ = 0, pending_due_tick_ = 0, submissions_ = 0;
  const balance::Region* worker_region_ = nullptr;
  // Log.
  std::unique_ptr<LogWriter> log_;
  LogRecord record_{};
  SnapshotScheduler snapshots_;
  RegionSnapshot snapshot_{};  // ~4 kB: a member, not on the control thread's stack
  // Outline of the region for the snapshot (convex hull of the vertices' x, y).
  std::array<Eigen::Vector2d, balance::kMaxRegionVertices> hull_points_{};
  std::array<Eigen::Vector2d, balance::kMaxRegionVertices + 1> hull_{};
  // Run.
  int64_t deadline_ns_ = 0;
  hal::DeadlineTimer wall_timer_;  // --realtime: absolute 5 ms deadlines on CLOCK_MONOTONIC
  uint64_t tick_ = 0;
  int sim_base_frame_ = -1;
  // Ground truth for the fall / slip statistics (never fed to the control).
  std::array<int, 2> sim_sole_frames_{-1, -1};
  std::array<wbc::Vector3, 2> sole_start_m_{wbc::Vector3::Zero(), wbc::Vector3::Zero()};
  std::chrono::steady_clock::time_point wall_start_{};
  std::vector<double> tick_us_;  // reserved at configure
  double qp_iterations_sum_ = 0.0;
  LoopSummary summary_;
};

}  // namespace firmware
