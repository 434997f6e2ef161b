#pragma once
// What the control loop is asked to run (LoopConfig: scenario, backend, region mode, log,
// test hooks) and how a run ends (LoopStatus). Plain data, no backend.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "firmware/log_format.hpp"
#include "firmware/perturbation.hpp"
#include "firmware/scenario.hpp"

namespace firmware {

// The control period.
inline constexpr int64_t kPeriodNs = 5'000'000;
inline constexpr double kPeriodS = 0.005;

// The balance region: on a worker thread, in the tick, or in the tick whenever the exact
// method's declared worst case for the contact set fits the tick (region_inline_bound.hpp),
// on the worker otherwise (kAuto).
enum class RegionMode : uint8_t { kWorker, kInline, kAuto };
[[nodiscard]] const char* to_string(RegionMode mode);  // "worker", "inline", "auto"
// The HAL backend (firmware alone chooses it, backend_factory.hpp): the ODE simulation in this
// process, or the SocketCAN master of hal/can.
enum class Backend : uint8_t { kSim, kCan };

enum class LoopStatus : uint8_t {
  kOk,
  kDone,        // the scenario finished (or the duration cap was reached)
  kHalFault,    // the HAL reported a fault: deactivated, see fault()
  kModelError,  // the robot's model, surfaces or config did not load (or fit the backend)
  kSimError,    // the physics world could not be created / reset
  kHalError,    // configure / activate / read refused (not a fault)
  kEstimatorError,
  kControllerError,  // init_controller failed
  kRegionError,      // the worker did not start / the first region failed
  kLogError,         // the log writer did not start
  kSafeStop,         // the input monitor detected a fault; the safe behaviour ran to its end
  kWrongState,
  kInterrupted,   // LoopConfig::stop_request was raised (SIGINT / SIGTERM): ended between ticks
  kMonitorError,  // the input monitor's settings were refused (configure_monitor)
};
[[nodiscard]] const char* to_string(LoopStatus status);

struct LoopConfig {
  // The robot's folder (hrp4/robot_config.hpp: <name>.urdf, <name>.rsdf, <name>.robot.xml);
  // empty: the bundled HRP-4 (share/hrp4_balance/models/hrp4).
  std::string robot_dir;
  // The scenario (read from its file at configure time: scenario_file.hpp; main then applies
  // the robot's scene on top, robot_model.hpp); a default-constructed one has no steps and is
  // refused by configure (kModelError).
  ScenarioScript scenario;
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
  std::string log_path;                          // empty: no log
  double duration_cap_s = 0.0;                   // > 0: stop after this much controller time
  int log_digits = 9;                            // significant digits in the CSV (17: exact)
  LogFormat log_format = LogFormat::kAnnotated;  // see log_format.hpp
  // Simulator: a saturated-P servo of Kp_j = this x effort_j N m/rad (see sim::ServoConfig);
  // 0 gives the rigid ODE motor.
  double servo_stiffness_per_effort = 100.0;
  double region_tolerance_m = 1e-3;  // exact method
  // Test hook: the simulated table top this much above its scripted height (a contact the
  // script expects where there is none).
  double table_top_offset_m = 0.0;
  // wbc::ControllerSettings::max_active_set_changes_per_tick (0: off): at this many QP
  // active-set changes the tick is held (the last command goes on at its velocity) and the next
  // tick's QP continues from the working set, so a tick's QP costs at most this many changes
  // (docs/qp-tick-budget.md). 4: the most that keeps the worst-case tick within 1 ms of the
  // declared target; the push-box run holds 1 tick of 5625 with it.
  int qp_changes_per_tick = 4;
  // This many consecutive ticks held by that budget (kQpContinued) are a QP fault (the monitor's
  // qp_continued_ticks; >= 1): 4 = 20 ms, a QP still held after 4 x qp_changes_per_tick
  // changes. The push-box run holds at most 1 tick in a row, push-light-box 2.
  int qp_continued_ticks_limit = 4;
  int region_every_ticks = 20;  // recomputation period during force ramps
  // Worker mode: a region is adopted exactly this many ticks after its contact set was
  // submitted (lock-step: the loop waits for it if the worker is late; realtime: it keeps
  // the previous region and counts a late one), so runs are reproducible bit for bit.
  int region_latency_ticks = 4;
  // Raised from outside (a signal handler: lock-free, async-signal-safe), read between ticks:
  // the loop then ends with kInterrupted, the log flushed and the summary filled. nullptr: never.
  const std::atomic<bool>* stop_request = nullptr;
  // Auto mode: the instructions a region computed in the tick may take (declared worst case
  // for its contact set, region_inline_bound.hpp): the 5 ms tick at the declared target (1
  // instruction per cycle at 1.6 GHz: 8.0 M) less 2.4 M for the rest of the tick (its counted
  // worst case without a region is 1.9 M, tests/timing/README.md).
  int64_t region_inline_budget_instructions = 5'600'000;
  // --perturb SEED: the world part is the simulation backend's (backend_factory.cpp); the
  // controller part is already in `scenario` (the CLI applied it). Reported in the summary.
  Perturbation perturbation;
};

}  // namespace firmware
