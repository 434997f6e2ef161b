#include "firmware/control_step.hpp"

#include "firmware/contact_slots.hpp"
#include "firmware/stopwatch.hpp"

namespace firmware {
namespace {

// A foot in the contact set carries at least this much (the monitor calls it lost below its
// contact_lost_fraction of it); the lowest seen in the scenarios is about 90 N.
constexpr double kFootExpected_N = 100.0;
// A regulated hand is expected to carry its target once the target is at least this much.
constexpr double kHandExpectedMin_N = 10.0;

static_assert(kMonitorContactSlots == kContactSlotCount);

// The command state moves on to output's q_next / v_next: a solved tick, or one held by the
// QP's per-tick budget (wbc::continue_command).
bool moves_on(wbc::ControllerStatus status) {
  return status == wbc::ControllerStatus::kOk || status == wbc::ControllerStatus::kQpContinued;
}

}  // namespace

ControlStep::ControlStep() = default;
ControlStep::~ControlStep() = default;

LoopStatus ControlStep::configure(const wbc::Model& model, const wbc::SurfaceSet& surfaces,
                                  const LoopConfig& config) {
  model_ = &model;
  surfaces_ = &surfaces;
  if (configure_estimator(model, estimator_settings_, estimator_) != EstimatorStatus::kOk)
    return LoopStatus::kEstimatorError;
  monitor_settings_.joint_count = model.n_joints;
  monitor_settings_.qp_continued_ticks = config.qp_continued_ticks_limit;
  if (configure_monitor(monitor_settings_, monitor_) != MonitorStatus::kOk)
    return LoopStatus::kMonitorError;
  detected_ = MonitorEvent{};

  controller_settings_.dt_s = kPeriodS;
  controller_settings_.max_active_set_changes_per_tick = config.qp_changes_per_tick;
  controller_ = wbc::make_controller_data();
  if (!controller_) return LoopStatus::kControllerError;
  if (wbc::init_controller(model, controller_settings_, *controller_) != wbc::ControllerStatus::kOk)
    return LoopStatus::kControllerError;
  wbc::init_input(model, input_);
  kinematics_ = &controller_->dynamics;
  wbc::init_data(model, measured_kinematics_);
  ScenarioScript script = config.scenario;
  script.settings.com_admittance = config.com_admittance;
  if (!configure_scenario(script, surfaces, scenario_, scenario_surfaces_))
    return LoopStatus::kModelError;
  if (!region_.configure(config)) return LoopStatus::kRegionError;
  return LoopStatus::kOk;
}

hal::HalConfig ControlStep::hal_config(const wbc::Model& model, int64_t period_ns) const {
  hal::HalConfig hc;
  hc.joint_count = model.n_joints;
  for (int j = 0; j < model.n_joints; ++j)
    hc.joint_names[static_cast<std::size_t>(j)] =
        model.joint_names[static_cast<std::size_t>(j)].c_str();
  for (std::size_t i = 0; i < hal::kForceSensorCount; ++i)
    hc.force_sensor_frames[i] = estimator_settings_.ft_frames[i];
  hc.imu_frame = estimator_settings_.imu_frame;
  hc.period_ns = period_ns;
  return hc;
}

LoopStatus ControlStep::settle(hal::RobotHal& hal, int ticks, int64_t period_ns) {
  EstimatorStatus es = EstimatorStatus::kNotConfigured;
  for (int k = 0; k < ticks; ++k) {
    if (hal.wait_for_tick(hal.now_ns() + period_ns) != hal::HalStatus::kOk)
      return LoopStatus::kHalError;
    if (hal.read(readings_) != hal::HalStatus::kOk) return LoopStatus::kHalError;
    es = estimate(*model_, estimator_settings_, estimator_, readings_, hints_, estimate_);
  }
  return es == EstimatorStatus::kOk ? LoopStatus::kOk : LoopStatus::kEstimatorError;
}

LoopStatus ControlStep::start() {
  input_.q = estimate_.q;
  input_.v.setZero(model_->nv());
  start_scenario(*surfaces_, scenario_surfaces_, scenario_, input_);
  commands_.count = model_->n_joints;
  for (int j = 0; j < model_->n_joints; ++j)
    commands_.position_rad[static_cast<std::size_t>(j)] = input_.q.joint_positions[j];
  // The first region before the first step (configure-time latency is fine here).
  if (!region_.start(*model_, scenario_, *kinematics_, input_)) return LoopStatus::kRegionError;
  // Outside the cyclic deadline: the first tick warm-starts (18 changes cold in the push stance).
  wbc::prime_working_set(*model_, controller_settings_, *controller_, input_, output_);
  return LoopStatus::kOk;
}

StepResult ControlStep::run(hal::RobotHal& hal, uint64_t tick, double time_s,
                            bool may_block_for_region) {
  StepResult r;
  const auto t_start = SteadyClock::now();
  if (!read(hal)) {
    r.hal_fault = true;
    return r;
  }
  r.estimator = estimate(*model_, estimator_settings_, estimator_, readings_, hints_, estimate_);
  r.times.estimate_us = us_since(t_start);

  r.events = run_scenario(time_s);
  measure_contact_forces();
  if (!scenario_.safe) monitor_expected_contacts();

  const auto t_region = SteadyClock::now();
  // A failed update leaves input.region at nullptr or the last good region: the QP runs
  // without (or with the older) planes, and the log and the summary count it.
  (void)region_.update(*model_, scenario_, r.events, tick, may_block_for_region, *kinematics_,
                       input_);
  r.times.region_us = us_since(t_region);

  const auto t_qp = SteadyClock::now();
  r.controller = solve();
  r.times.qp_us = us_since(t_qp);

  if (!write(hal, r.controller)) {
    r.hal_fault = true;
    return r;
  }
  advance_command(r.controller);
  return r;
}

bool ControlStep::read(hal::RobotHal& hal) {
  if (hal.read(readings_) != hal::HalStatus::kOk) return false;
  MonitorEvent event;
  if (const MonitorFault mf = monitor_readings(monitor_settings_, monitor_, readings_, &event);
      mf != MonitorFault::kNone)
    latch(mf, event);
  return true;
}

ScenarioEvents ControlStep::run_scenario(double time_s) {
  const wbc::Model& model = *model_;
  // What the scenario measures: palms from the estimated configuration (the estimator's own
  // kinematics when they are of it, as after a successful estimate), hand forces.
  measured_source_ = &estimator_.data;
  bool measured_ok = wbc::holds_kinematics(model, estimator_.data, estimate_.q, estimate_.v);
  if (!measured_ok) {
    measured_source_ = &measured_kinematics_;
    measured_ok = wbc::forward_kinematics(model, measured_kinematics_, estimate_.q, estimate_.v) ==
                  wbc::DynamicsStatus::kOk;
  }
  if (measured_ok)
    for (int h = 0; h < kHandCount; ++h)
      measured_.palm_m[static_cast<std::size_t>(h)] =
          wbc::frame_placement(model, *measured_source_, scenario_.surface_frames[hand_slot(h)])
              .translation();
  measured_.hand_force_N = estimate_.hand_contact_force_N;
  measured_.command_com_m = output_.com_m;
  // The scenario on the kinematics of the command state; after a detected fault, its safe
  // behaviour.
  (void)wbc::forward_kinematics(model, *kinematics_, input_.q, input_.v);
  if (detected_.fault != MonitorFault::kNone && !scenario_.safe)
    enter_safe_mode(model, *kinematics_, measured_, time_s, scenario_, input_);
  const ScenarioEvents ev = update_scenario(model, *kinematics_, *surfaces_, scenario_surfaces_,
                                            measured_, time_s, scenario_, input_);
  if (ev.contact_not_found) {
    MonitorEvent event;
    event.device = MonitorDevice::kContact;
    event.index = static_cast<int>(hand_slot(ev.contact_not_found_hand));
    event.time_ns = readings_.time_ns;
    event.value = ev.contact_not_found_depth_m;
    latch(MonitorFault::kContactNotFound, event);
  }
  if (ev.force_task_restarted)
    for (int i = 0; i < input_.force_tasks.size(); ++i)
      controller_->admittance_contact_frame[static_cast<std::size_t>(i)] = -1;
  return ev;
}

void ControlStep::measure_contact_forces() {
  for (int c = 0; c < input_.contacts.size(); ++c) {
    const int slot = slot_of_frame(scenario_.surface_frames, input_.contacts[c].frame);
    wbc::Vector3 f = wbc::Vector3::Zero();
    if (slot >= 0) {
      const auto s = static_cast<std::size_t>(slot);
      f = is_hand_slot(s) ? estimate_.hand_contact_force_N[hand_of_slot(s)]
                          : estimate_.foot_contact_force_N[s];
    }
    input_.measured_forces_N[static_cast<std::size_t>(c)] = f;
  }
}

// The contacts the script expects: the feet in the set, the regulated hands at their target
// (not during the recentring: a box that yields, like the light box under the paper's 26 N,
// slides away from the palm while the CoM goes back). The step acts on a lost contact only.
void ControlStep::monitor_expected_contacts() {
  const bool hands_expected = current_phase(scenario_) != Phase::kRecentre;
  std::array<ContactExpectation, kMonitorContactSlots> expected{};
  std::array<double, kMonitorContactSlots> measured_N{};
  for (int c = 0; c < input_.contacts.size(); ++c) {
    const int slot = slot_of_frame(scenario_.surface_frames, input_.contacts[c].frame);
    if (slot < 0) continue;
    const auto s = static_cast<std::size_t>(slot);
    const wbc::Vector3 n =
        wbc::frame_placement(*model_, *kinematics_, input_.contacts[c].frame).linear().col(2);
    measured_N[s] = n.dot(input_.measured_forces_N[static_cast<std::size_t>(c)]);
    if (!is_hand_slot(s)) {
      expected[s].expected = true;
      expected[s].min_normal_force_N = kFootExpected_N;
    } else if (const std::size_t h = hand_of_slot(s);
               hands_expected && scenario_.regulated[h] &&
               scenario_.target_force_N[h] >= kHandExpectedMin_N) {
      expected[s].expected = true;
      expected[s].min_normal_force_N = scenario_.target_force_N[h];
    }
  }
  MonitorEvent event;
  if (const MonitorFault mf = monitor_contacts(monitor_settings_, monitor_, expected, measured_N,
                                               readings_.time_ns, &event);
      mf == MonitorFault::kContactLost)
    latch(mf, event);
}

wbc::ControllerStatus ControlStep::solve() {
  const wbc::ControllerStatus cs =
      wbc::update(*model_, controller_settings_, *controller_, input_, output_);
  MonitorEvent event;
  // A tick held by the per-tick QP budget is not a failure: its solve continues next tick (the
  // monitor counts how many in a row).
  const QpOutcome outcome = cs == wbc::ControllerStatus::kOk            ? QpOutcome::kSolved
                            : cs == wbc::ControllerStatus::kQpContinued ? QpOutcome::kContinued
                                                                        : QpOutcome::kFailed;
  // The command goes on at the last command's velocity rather than the controller's hold (q, 0),
  // which stops the robot for a tick and restarts it: push-light-box's two held ticks at the
  // push raised the left hand's worst force error from 1.28 to 5.26 N with the stop, 1.28 N
  // with this. At most qp_continued_ticks_limit - 1 ticks in a row (then the fault's safe
  // behaviour takes over).
  if (cs == wbc::ControllerStatus::kQpContinued)
    wbc::continue_command(*model_, kPeriodS, input_, output_);
  if (const MonitorFault mf =
          monitor_controller(monitor_settings_, monitor_, outcome, static_cast<uint8_t>(cs),
                             readings_.time_ns, &event);
      mf != MonitorFault::kNone)
    latch(mf, event);
  return cs;
}

bool ControlStep::write(hal::RobotHal& hal, wbc::ControllerStatus status) {
  // On a controller failure output_ is the safe hold (q_next = q, v_next = 0), and the servos
  // get no velocity feedforward. Otherwise (a solved or a continued tick) the command's velocity
  // goes with its position: a position-only command lags by v / servo gain on each moving joint,
  // unevenly under load, which strains the closed chain through a held palm (force jumps of 40 N
  // in push-box).
  const bool ok = moves_on(status);
  commands_.count = model_->n_joints;
  commands_.use_velocity_feedforward = ok;
  for (int j = 0; j < model_->n_joints; ++j) {
    const auto js = static_cast<std::size_t>(j);
    commands_.position_rad[js] = output_.q_next.joint_positions[j];
    commands_.velocity_radps[js] = ok ? output_.v_next(6 + j) : 0.0;
  }
  return hal.write(commands_) != hal::HalStatus::kFault;
}

void ControlStep::advance_command(wbc::ControllerStatus status) {
  if (moves_on(status)) {
    input_.q = output_.q_next;
    input_.v = output_.v_next;
  } else {
    input_.v.setZero();
  }
}

void ControlStep::latch(MonitorFault fault, const MonitorEvent& event) {
  if (detected_.fault != MonitorFault::kNone) return;  // the first one stays
  detected_ = event;
  detected_.fault = fault;
}

}  // namespace firmware
