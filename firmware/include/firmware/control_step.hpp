#pragma once
// One 5 ms step of the controller's data path, over any hal::RobotHal (the step never knows
// which backend it drives):
//   read      hal.read, then the input monitor's reading checks
//   estimate  the floating-base state estimator (state_estimator.hpp)
//   scenario  the FSM on the kinematics of the command state (after a detected fault: the
//             safe behaviour), measured by the palms' estimated positions and hand forces
//   contacts  the measured contact forces (feet: ankle sensors, hands: wrist sensors, world
//             axes) and the monitor of the contacts the script expects
//   region    RegionUpdater (inline or worker)
//   QP        wbc::update about the command state, then the monitor of its outcome
//   write     hal.write of q_next's joints with v_next's as velocity feedforward; the command
//             state becomes q_next / v_next (on a controller failure: the controller's safe
//             hold, v = 0, no feedforward)
// The first fault the input monitor detects is latched (detected()) and the scenario runs its
// safe behaviour from then on: a reading fault in the same step, a lost contact or a QP failure
// from the next.
// configure() allocates; settle(), start() and run() do not.
#include <array>
#include <cstdint>
#include <memory>

#include "firmware/input_monitor.hpp"
#include "firmware/loop_config.hpp"
#include "firmware/region_updater.hpp"
#include "firmware/scenario.hpp"
#include "firmware/state_estimator.hpp"
#include "hal/robot_hal.hpp"
#include "hal/types.hpp"
#include "wbc/controller.hpp"
#include "wbc/surfaces.hpp"

namespace firmware {

// Compute time of the step's parts (log and summary only).
struct StepTimes {
  double estimate_us = 0.0;  // read + estimate
  double region_us = 0.0;    // the step's share of the region (worker: fetch and submit)
  double qp_us = 0.0;        // QP build + solve
};

struct StepResult {
  bool hal_fault = false;  // read refused or write answered kFault: the step stopped there
  // kOk / kNoFootContact: a new estimate; otherwise the previous estimate stays (the input
  // monitor reports such readings: NaN, invalid, stale, bad IMU).
  EstimatorStatus estimator = EstimatorStatus::kOk;
  ScenarioEvents events;
  wbc::ControllerStatus controller = wbc::ControllerStatus::kOk;
  StepTimes times;
};

class ControlStep {
 public:
  ControlStep();
  ~ControlStep();
  ControlStep(const ControlStep&) = delete;
  ControlStep& operator=(const ControlStep&) = delete;

  // Configure time: estimator, monitor, controller, scenario, region workspace (and worker).
  [[nodiscard]] LoopStatus configure(const wbc::Model& model, const wbc::SurfaceSet& surfaces,
                                     const LoopConfig& config);
  // The robot's sensor and sole frames (its robot config), before hal_config() and configure();
  // the names must outlive the step. Without this call: EstimatorSettings' defaults.
  void set_sensor_frames(const char* imu_frame, const std::array<const char*, kFootCount>& soles,
                         const std::array<const char*, hal::kForceSensorCount>& force_sensors) {
    estimator_settings_.imu_frame = imu_frame;
    estimator_settings_.sole_frames = soles;
    estimator_settings_.ft_frames = force_sensors;
  }
  // What the HAL is configured with: the model's joints, the estimator's sensor frames (before
  // configure() too: the HAL is configured first).
  [[nodiscard]] hal::HalConfig hal_config(const wbc::Model& model, int64_t period_ns) const;
  // Before activation: `ticks` periods of the inactive HAL, estimating all along (the
  // estimator's filters start while the touchdown transient of the reset passes).
  [[nodiscard]] LoopStatus settle(hal::RobotHal& hal, int ticks, int64_t period_ns);
  // At activation: the command state at the estimate, at rest; the scenario's posture target
  // and foot contacts; the first region.
  [[nodiscard]] LoopStatus start();
  // One step at controller time `time_s` (tick `tick`). may_block_for_region: lock-step (the
  // worker's region may be waited for).
  [[nodiscard]] StepResult run(hal::RobotHal& hal, uint64_t tick, double time_s,
                               bool may_block_for_region);
  void stop_region_worker() { region_.stop(); }

  [[nodiscard]] const wbc::Model& model() const { return *model_; }
  [[nodiscard]] const wbc::ControllerInput& input() const { return input_; }
  [[nodiscard]] wbc::ControllerInput& input_for_test() { return input_; }
  [[nodiscard]] const wbc::ControllerOutput& output() const { return output_; }
  [[nodiscard]] const Estimate& estimate_now() const { return estimate_; }
  [[nodiscard]] const ScenarioState& scenario() const { return scenario_; }
  [[nodiscard]] const MonitorSettings& monitor_settings() const { return monitor_settings_; }
  [[nodiscard]] const MonitorEvent& detected() const { return detected_; }
  [[nodiscard]] const hal::Commands& commands() const { return commands_; }
  [[nodiscard]] const RegionUpdater& region() const { return region_; }
  // Forward kinematics of this step's command state and of its estimate.
  [[nodiscard]] const wbc::Data& command_kinematics() const { return *kinematics_; }
  [[nodiscard]] const wbc::Data& measured_kinematics() const { return *measured_source_; }

 private:
  [[nodiscard]] bool read(hal::RobotHal& hal);
  [[nodiscard]] ScenarioEvents run_scenario(double time_s);
  void measure_contact_forces();
  void monitor_expected_contacts();
  [[nodiscard]] wbc::ControllerStatus solve();
  [[nodiscard]] bool write(hal::RobotHal& hal, wbc::ControllerStatus status);
  void advance_command(wbc::ControllerStatus status);
  void latch(MonitorFault fault, const MonitorEvent& event);

  const wbc::Model* model_ = nullptr;
  const wbc::SurfaceSet* surfaces_ = nullptr;
  hal::Readings readings_;
  hal::Commands commands_;
  EstimatorSettings estimator_settings_;
  EstimatorState estimator_;
  Estimate estimate_;
  ContactHints hints_;
  MonitorSettings monitor_settings_;
  MonitorState monitor_;
  MonitorEvent detected_;  // the first fault detected (fault kNone: none)
  ScenarioState scenario_;
  ScenarioSurfaces scenario_surfaces_;
  ScenarioMeasurements measured_;
  wbc::ControllerSettings controller_settings_;
  wbc::ControllerDataPtr controller_;
  wbc::ControllerInput input_;  // the command state (q, v) and the task set
  wbc::ControllerOutput output_;
  // Forward kinematics of the command state: the controller's own Data (configure()), so that
  // its QP build finds them computed.
  wbc::Data* kinematics_ = nullptr;
  wbc::Data measured_kinematics_;  // forward kinematics of the estimate (sensors) when the
                                   // estimator's own are not of it
  const wbc::Data* measured_source_ = &measured_kinematics_;  // which of the two holds them
  RegionUpdater region_;
};

}  // namespace firmware
