#include "firmware/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "balance/region_queries.hpp"
#include "hrp4/hrp4.hpp"

namespace firmware {
namespace {

constexpr int64_t kPeriodNs = 5'000'000;
constexpr double kPeriodS = 0.005;
constexpr int kSettleTicks = 20;      // inactive ticks before activation: touchdown of reset()
constexpr int kFaultHoldTicks = 100;  // 0.5 s of supervised stop after a HAL fault

using Clock = std::chrono::steady_clock;
double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// Base (BODY) height below which the robot has fallen (half-sitting: about 0.73 m).
constexpr double kFallHeight_m = 0.45;

const char* backend_label(firmware::Backend backend) {
  return backend == firmware::Backend::kSim ? "sim" : "can";
}
// Region snapshot labels (RegionSnapshot::label).
constexpr std::string_view kSnapshotLabels[] = {"contact_change", "ramp_or_move"};

// FSM state of the loop (LogRecord::fsm_state).
constexpr std::string_view kFsmNames[] = {"active", "hold", "fault", "safe"};
constexpr uint8_t kFsmActive = 0, kFsmHold = 1, kFsmFault = 2, kFsmSafe = 3;
// A foot in the contact set carries at least this much (the monitor calls it lost below its
// contact_lost_fraction of it); the lowest seen in the scenarios is about 90 N.
constexpr double kFootExpected_N = 100.0;
// A regulated hand is expected to carry its target once the target is at least this much.
constexpr double kHandExpectedMin_N = 10.0;

}  // namespace

const char* to_string(LoopStatus s) {
  switch (s) {
    case LoopStatus::kOk:
      return "ok";
    case LoopStatus::kDone:
      return "completed";
    case LoopStatus::kHalFault:
      return "hal fault";
    case LoopStatus::kModelError:
      return "model error";
    case LoopStatus::kSimError:
      return "simulator error";
    case LoopStatus::kHalError:
      return "hal error";
    case LoopStatus::kEstimatorError:
      return "estimator error";
    case LoopStatus::kControllerError:
      return "controller error";
    case LoopStatus::kRegionError:
      return "region error";
    case LoopStatus::kLogError:
      return "log error";
    case LoopStatus::kSafeStop:
      return "safe stop after a detected fault";
    case LoopStatus::kBackendUnavailable:
      return "backend unavailable (the CAN backend is issue 5: not in this build)";
    case LoopStatus::kWrongState:
      return "wrong state";
  }
  return "unknown";
}

double ContactStats::rms() const { return samples > 0 ? std::sqrt(sum_sq / samples) : 0.0; }

ControlLoop::ControlLoop() = default;
ControlLoop::~ControlLoop() {
  if (worker_) worker_->stop();
  if (log_ && log_->running()) (void)log_->stop();
}

// The ODE simulation in this process: the scene of the scenario, reset to the half-sitting, and
// sim::SimRobotHal over it; the world also gives the ground truth of the statistics.
LoopStatus ControlLoop::configure_sim_backend(const LoopConfig& config) {
  const wbc::Model& model = *model_;

  // The scene: robot, table, box of the scenario's mass.
  sim::SceneConfig scene;
  scene.urdf_path = hrp4::default_urdf_path();
  scene.box.mass_kg = config.scenario == ScenarioId::kBoxPushLight ? 7.5 : 12.5;
  scene.servo.stiffness_per_effort_per_rad = config.servo_stiffness_per_effort;
  scene.table.top_z += config.table_top_offset_m;
  world_ = std::make_unique<sim::PhysicsWorld>();
  if (const sim::Status ss = world_->create(scene); ss != sim::Status::kOk) {
    std::fprintf(stderr, "physics world: %s\n", sim::to_string(ss));
    return LoopStatus::kSimError;
  }
  wbc::Configuration q0 = wbc::neutral_configuration(model);
  if (!hrp4::set_half_sitting(model, q0)) return LoopStatus::kModelError;
  std::vector<double> q_world(static_cast<std::size_t>(world_->num_joints()), 0.0);
  for (int j = 0; j < model.n_joints; ++j) {
    const int w = world_->joint_index(model.joint_names[static_cast<std::size_t>(j)].c_str());
    if (w < 0) return LoopStatus::kSimError;
    q_world[static_cast<std::size_t>(w)] = q0.joint_positions[j];
  }
  if (const sim::Status ss = world_->reset(q_world); ss != sim::Status::kOk) {
    std::fprintf(stderr, "physics world reset: %s\n", sim::to_string(ss));
    return LoopStatus::kSimError;
  }
  sim_base_frame_ = world_->frame_index(hrp4::kBody);
  sim_sole_frames_ = {world_->frame_index(hrp4::kRightSole), world_->frame_index(hrp4::kLeftSole)};

  auto sim_hal = std::make_unique<sim::SimRobotHal>(*world_);
  sim_hal_ = sim_hal.get();
  hal_ = std::move(sim_hal);
  return LoopStatus::kOk;
}

// The SocketCAN master of hal/can: the drives, FT sensors and IMU on four buses (a robot, or
// hrp4-joint-emulator with the simulation behind it). Lock-step with the emulator unless
// --realtime. The drives get the model's joint limits at configuration (SDO).
LoopStatus ControlLoop::configure_can_backend(const LoopConfig& config) {
  const wbc::Model& model = *model_;
  hal::can::CanMasterConfig mc;
  for (std::size_t b = 0; b < mc.interfaces.size(); ++b)
    mc.interfaces[b] = config_.can_interfaces[b].c_str();
  mc.mode = config.realtime ? hal::can::CycleMode::kRealTime : hal::can::CycleMode::kLockStep;
  for (int j = 0; j < model.n_joints; ++j) {
    const wbc::JointLimits& l = model.limits[static_cast<std::size_t>(j)];
    hal::can::CanJointSpec spec;
    spec.name = model.joint_names[static_cast<std::size_t>(j)].c_str();
    spec.lower_rad = l.position_min;
    spec.upper_rad = l.position_max;
    spec.velocity_max_radps = l.velocity_max;
    spec.effort_max_Nm = l.effort_max;
    if (!mc.add_joint(spec)) return LoopStatus::kModelError;
  }
  auto can_hal = std::make_unique<hal::can::CanRobotHal>(mc);
  can_hal_ = can_hal.get();
  hal_ = std::move(can_hal);
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::configure(const LoopConfig& config) {
  if (configured_) return LoopStatus::kWrongState;
  config_ = config;
  model_ = std::make_unique<wbc::Model>();
  if (hrp4::load_hrp4(*model_, surfaces_) != hrp4::LoadStatus::kOk) return LoopStatus::kModelError;
  const wbc::Model& model = *model_;
  config_.scenario_settings.com_admittance = config.com_admittance;

  // The HAL backend: firmware alone chooses it.
  const LoopStatus bs = config.backend == Backend::kSim ? configure_sim_backend(config)
                                                        : configure_can_backend(config);
  if (bs != LoopStatus::kOk) return bs;
  hal_config_.joint_count = model.n_joints;
  for (int j = 0; j < model.n_joints; ++j)
    hal_config_.joint_names[static_cast<std::size_t>(j)] =
        model.joint_names[static_cast<std::size_t>(j)].c_str();
  for (std::size_t i = 0; i < hal::kForceSensorCount; ++i)
    hal_config_.force_sensor_frames[i] = estimator_settings_.ft_frames[i];
  hal_config_.imu_frame = estimator_settings_.imu_frame;
  hal_config_.period_ns = kPeriodNs;
  if (const hal::HalStatus hs = hal_->configure(hal_config_); hs != hal::HalStatus::kOk) {
    std::fprintf(stderr, "HAL (%s backend) configure: %s", backend_label(config.backend),
                 hal::to_string(hs));
    if (can_hal_ != nullptr) {
      const hal::can::ConfigureError& e = can_hal_->configure_error();
      std::fprintf(
          stderr, " at step '%s' (bus %d node 0x%02x joint %d, SDO 0x%04x:%u abort 0x%08x, bus %s)",
          hal::can::to_string(e.step), e.bus, e.node_id, e.joint_index, e.sdo_index, e.sdo_subindex,
          e.abort_code, hal::can::to_string(e.bus_status));
    }
    if (hal_->state() == hal::LifecycleState::kFault) {
      const hal::Fault f = hal_->fault();
      std::fprintf(stderr, " (device %s index %d: %s, detail 0x%x)", hal::to_string(f.device),
                   f.index, hal::to_string(f.reason), f.detail);
    }
    std::fputc('\n', stderr);
    return LoopStatus::kHalError;
  }

  if (configure_estimator(model, estimator_settings_, estimator_) != EstimatorStatus::kOk)
    return LoopStatus::kEstimatorError;
  monitor_settings_.joint_count = model.n_joints;
  if (configure_monitor(monitor_settings_, monitor_) != MonitorStatus::kOk)
    return LoopStatus::kEstimatorError;

  controller_settings_.dt_s = kPeriodS;
  controller_ = std::make_unique<wbc::ControllerData>();
  if (wbc::init_controller(model, controller_settings_, *controller_) != wbc::ControllerStatus::kOk)
    return LoopStatus::kControllerError;
  wbc::init_input(model, input_);
  wbc::init_data(model, kinematics_);
  wbc::init_data(model, measured_kinematics_);
  if (!configure_scenario(config.scenario, config_.scenario_settings, surfaces_, scenario_,
                          scenario_surfaces_))
    return LoopStatus::kModelError;

  problem_ = std::make_unique<balance::BalanceProblem>();
  region_ = std::make_unique<balance::Region>();
  region_data_ = balance::make_balance_data();
  if (!region_data_) return LoopStatus::kRegionError;
  if (config.region_mode == RegionMode::kWorker) {
    worker_ = std::make_unique<balance::RegionWorker>();
    balance::RegionSettings rs;
    rs.tolerance_m = config.region_tolerance_m;
    if (!worker_->start(balance::RegionMethod::kExact, rs)) return LoopStatus::kRegionError;
  }

  if (!config.log_path.empty()) {
    log_ = std::make_unique<LogWriter>();
    LogHeader header;
    header.scenario = to_string(config.scenario);
    header.backend = backend_label(config.backend);
    header.period_s = kPeriodS;
    header.phase_names = std::span<const std::string_view>(kPhaseNames.data(), kPhaseNames.size());
    header.fsm_state_names = std::span<const std::string_view>(kFsmNames, std::size(kFsmNames));
    header.snapshot_labels =
        std::span<const std::string_view>(kSnapshotLabels, std::size(kSnapshotLabels));
    LogWriterConfig lc;
    lc.double_digits = config.log_digits;
    if (log_->start(config.log_path, header, lc) != LogStatus::kOk) return LoopStatus::kLogError;
  }
  const double duration =
      config.duration_cap_s > 0.0 ? config.duration_cap_s : scenario_duration_s(config.scenario);
  tick_us_.reserve(static_cast<std::size_t>(duration / kPeriodS) + 64);
  summary_ = LoopSummary{};
  summary_.log_path = config.log_path;
  summary_.ground_truth = world_ != nullptr;
  if (world_) summary_.box_start_x_m = world_->box_pose().translation().x();
  configured_ = true;
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::activate() {
  if (!configured_ || active_) return LoopStatus::kWrongState;
  // Let the touchdown transient of the reset pass with the drives holding (inactive HAL),
  // estimating all along so that the estimator's filters have started.
  EstimatorStatus es = EstimatorStatus::kNotConfigured;
  for (int k = 0; k < kSettleTicks; ++k) {
    if (hal_->wait_for_tick(hal_->now_ns() + kPeriodNs) != hal::HalStatus::kOk)
      return LoopStatus::kHalError;
    if (hal_->read(readings_) != hal::HalStatus::kOk) return LoopStatus::kHalError;
    es = estimate(*model_, estimator_settings_, estimator_, readings_, hints_, estimate_);
  }
  if (es != EstimatorStatus::kOk) return LoopStatus::kEstimatorError;
  if (hal_->activate() != hal::HalStatus::kOk) return LoopStatus::kHalError;
  // The command state starts at the estimate, at rest.
  input_.q = estimate_.q;
  input_.v.setZero(model_->nv());
  start_scenario(surfaces_, scenario_surfaces_, scenario_, input_);
  commands_.count = model_->n_joints;
  for (int j = 0; j < model_->n_joints; ++j)
    commands_.position_rad[static_cast<std::size_t>(j)] = input_.q.joint_positions[j];
  // The first region before the first tick (configure-time latency is fine here).
  tick_ = 0;
  if (worker_) {
    pending_ = deferred_ = false;
    if (!submit_region(0) || !update_region(false) || worker_region_ == nullptr)
      return LoopStatus::kRegionError;
  } else if (!update_region(true)) {
    return LoopStatus::kRegionError;
  }
  for (std::size_t f = 0; f < 2; ++f)
    if (sim_sole_frames_[f] >= 0)
      sole_start_m_[f] = world_->frame_pose(sim_sole_frames_[f]).translation();
  snapshots_ = SnapshotScheduler{};
  push_snapshot(true);
  deadline_ns_ = hal_->now_ns();
  tick_ = 0;
  wall_start_ = Clock::now();
  if (pace_to_wall_clock() && wall_timer_.start(kPeriodNs) != hal::TimerStatus::kOnTime)
    return LoopStatus::kHalError;
  active_ = true;
  return LoopStatus::kOk;
}

bool ControlLoop::build_region_problem() {
  if (wbc::forward_kinematics(*model_, kinematics_, input_.q, input_.v) != wbc::DynamicsStatus::kOk)
    return false;
  problem_->com_accelerations_mps2.clear();
  // A contact ramping out counts with its bound a little ahead of the ramp (the region is
  // used until the next one arrives, while the bound keeps falling).
  balance::FixedVector<wbc::ContactConstraint, wbc::kMaxContacts> kept;
  for (int c = 0; c < input_.contacts.size(); ++c) {
    (void)kept.push_back(input_.contacts[c]);
    for (std::size_t h = 0; h < 2; ++h) {
      if (input_.contacts[c].frame != scenario_.surface_frames[2 + h]) continue;
      wbc::ContactConstraint& k = kept[kept.size() - 1];
      k.max_normal_force_N = std::min(k.max_normal_force_N, scenario_.hand_region_bound_N[h]);
      if (k.max_normal_force_N <= k.min_normal_force_N + 1e-9) kept.pop_back();
    }
  }
  return wbc::make_balance_problem(*model_, kinematics_, kept.data(), kept.size(),
                                   problem_settings_, *problem_);
}

bool ControlLoop::submit_region(uint64_t due_tick) {
  if (!build_region_problem()) return false;
  worker_->submit(*problem_);
  pending_ = true;
  pending_sequence_ = ++submissions_;
  pending_due_tick_ = due_tick;
  return true;
}

bool ControlLoop::update_region(bool due) {
  if (!worker_) {
    if (!due) return true;
    ticks_since_region_ = 0;
    if (!build_region_problem()) return false;
    balance::RegionSettings rs;
    rs.tolerance_m = config_.region_tolerance_m;
    const auto t0 = Clock::now();
    const balance::RegionStatus st = balance::compute_region(
        *problem_, balance::RegionMethod::kExact, rs, *region_data_, *region_);
    const double us = us_since(t0);
    ++summary_.region_computations;
    summary_.region_compute_max_us = std::max(summary_.region_compute_max_us, us);
    input_.region = st == balance::RegionStatus::kOk ? region_.get() : nullptr;
    ++region_sequence_;
    return st == balance::RegionStatus::kOk;
  }
  // Worker: one submission in flight, adopted exactly region_latency_ticks after it was
  // submitted, so that a run does not depend on the thread's timing. A recomputation asked
  // for while one is in flight is submitted when that one is adopted.
  if (due) {
    ticks_since_region_ = 0;
    if (pending_) {
      deferred_ = true;
    } else if (!submit_region(tick_ + static_cast<uint64_t>(config_.region_latency_ticks))) {
      return false;
    }
  }
  if (pending_ && tick_ >= pending_due_tick_) {
    const balance::Region* r = worker_->acquire_latest();
    // Lock-step: wait for it (up to 2 s). Paced to the wall clock: never block the tick; keep
    // the previous region and look again next tick.
    const bool may_wait = !config_.realtime || !active_;
    for (int k = 0; may_wait && k < 100000 && worker_->latest_sequence() < pending_sequence_; ++k) {
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      r = worker_->acquire_latest();
    }
    if (r != nullptr && worker_->latest_sequence() >= pending_sequence_) {
      worker_region_ = r->status == balance::RegionStatus::kOk ? r : nullptr;
      ++region_sequence_;
      ++summary_.region_computations;
      pending_ = false;
      if (deferred_) {
        deferred_ = false;
        if (!submit_region(tick_ + static_cast<uint64_t>(config_.region_latency_ticks)))
          return false;
      }
    } else {
      ++summary_.regions_late;
    }
  }
  input_.region = worker_region_;
  return true;
}

LoopStatus ControlLoop::tick() {
  if (!active_) return LoopStatus::kWrongState;
  const wbc::Model& model = *model_;
  const auto t_start = Clock::now();
  reset(record_);
  deadline_ns_ += kPeriodNs;
  const double time_s = static_cast<double>(tick_) * kPeriodS;

  auto on_fault = [&]() {
    (void)hal_->deactivate();  // from kFault the drives already hold their last command
    active_ = false;
    summary_.outcome = LoopStatus::kHalFault;
    summary_.fault = hal_->fault();
    if (can_hal_ != nullptr) {
      summary_.fault_bus = can_hal_->fault_location().bus;
      summary_.fault_node = can_hal_->fault_location().node_id;
    }
    record_.fsm_state = kFsmFault;
    if (log_) (void)log_->push(record_);
    return LoopStatus::kHalFault;
  };

  if (hal_->read(readings_) != hal::HalStatus::kOk) return on_fault();
  MonitorEvent event;
  if (const MonitorFault mf = monitor_readings(monitor_settings_, monitor_, readings_, &event);
      mf != MonitorFault::kNone)
    latch_fault(mf, event);
  const EstimatorStatus es =
      estimate(model, estimator_settings_, estimator_, readings_, hints_, estimate_);
  (void)es;  // on a rejected reading the previous estimate stays (logged via the error)
  const double estimate_us = us_since(t_start);

  // What the scenario measures: palms from the estimated configuration, hand forces.
  if (wbc::forward_kinematics(model, measured_kinematics_, estimate_.q, estimate_.v) ==
      wbc::DynamicsStatus::kOk)
    for (std::size_t h = 0; h < 2; ++h)
      measured_.palm_m[h] =
          wbc::frame_placement(model, measured_kinematics_, scenario_.surface_frames[2 + h])
              .translation();
  measured_.hand_force_N = estimate_.hand_contact_force_N;
  measured_.command_com_m = output_.com_m;
  // Scenario on the kinematics of the command state; after a detected fault, its safe
  // behaviour.
  (void)wbc::forward_kinematics(model, kinematics_, input_.q, input_.v);
  if (summary_.detected.fault != MonitorFault::kNone && !scenario_.safe)
    enter_safe_mode(model, kinematics_, measured_, time_s, scenario_, input_);
  const ScenarioEvents ev = update_scenario(model, kinematics_, surfaces_, scenario_surfaces_,
                                            measured_, time_s, scenario_, input_);
  if (ev.force_task_restarted)
    for (int i = 0; i < input_.force_tasks.size(); ++i)
      controller_->admittance_contact_frame[static_cast<std::size_t>(i)] = -1;

  // Measured contact forces (world axes): feet from the ankle sensors, hands from the wrists.
  for (int c = 0; c < input_.contacts.size(); ++c) {
    const int frame = input_.contacts[c].frame;
    wbc::Vector3 f = wbc::Vector3::Zero();
    for (std::size_t s = 0; s < 4; ++s)
      if (scenario_.surface_frames[s] == frame)
        f = s < 2 ? estimate_.foot_contact_force_N[s] : estimate_.hand_contact_force_N[s - 2];
    input_.measured_forces_N[static_cast<std::size_t>(c)] = f;
  }

  // Contacts the script expects: feet in the set, regulated hands at their target.
  if (!scenario_.safe) {
    std::array<ContactExpectation, kMonitorContactSlots> expected{};
    std::array<double, kMonitorContactSlots> measured_N{};
    for (int c = 0; c < input_.contacts.size(); ++c)
      for (std::size_t slot = 0; slot < 4; ++slot) {
        if (scenario_.surface_frames[slot] != input_.contacts[c].frame) continue;
        const wbc::Vector3 n =
            wbc::frame_placement(model, kinematics_, input_.contacts[c].frame).linear().col(2);
        measured_N[slot] = n.dot(input_.measured_forces_N[static_cast<std::size_t>(c)]);
        if (slot < 2) {
          expected[slot].expected = true;
          expected[slot].min_normal_force_N = kFootExpected_N;
        } else if (scenario_.regulated[slot - 2] &&
                   scenario_.target_force_N[slot - 2] >= kHandExpectedMin_N) {
          expected[slot].expected = true;
          expected[slot].min_normal_force_N = scenario_.target_force_N[slot - 2];
        }
      }
    if (const MonitorFault mf = monitor_contacts(monitor_settings_, monitor_, expected, measured_N,
                                                 readings_.time_ns, &event);
        mf == MonitorFault::kContactLost)
      latch_fault(mf, event);
  }

  // Region: recomputed on contact changes and every N ticks while a bound ramps.
  const auto t_region = Clock::now();
  ++ticks_since_region_;
  const bool due =
      ev.contact_set_changed || (ev.ramping && ticks_since_region_ >= config_.region_every_ticks);
  (void)update_region(due);
  const double region_us = us_since(t_region);

  // Whole-body QP about the command state.
  const auto t_qp = Clock::now();
  const wbc::ControllerStatus cs =
      wbc::update(model, controller_settings_, *controller_, input_, output_);
  const double qp_us = us_since(t_qp);
  if (cs != wbc::ControllerStatus::kOk) ++summary_.qp_failures;
  if (const MonitorFault mf =
          monitor_controller(monitor_settings_, monitor_, cs == wbc::ControllerStatus::kOk,
                             static_cast<uint8_t>(cs), readings_.time_ns, &event);
      mf != MonitorFault::kNone)
    latch_fault(mf, event);
  // On failure output_ is the safe hold (q_next = q, v_next = 0).
  commands_.count = model.n_joints;
  for (int j = 0; j < model.n_joints; ++j)
    commands_.position_rad[static_cast<std::size_t>(j)] = output_.q_next.joint_positions[j];
  const hal::HalStatus ws = hal_->write(commands_);
  if (ws == hal::HalStatus::kFault) return on_fault();

  // Log (before the command state moves on: margins of the state the QP constrained).
  record_.tick = tick_;
  record_.time_s = time_s;
  record_.phase = static_cast<uint8_t>(current_phase(scenario_));
  record_.fsm_state = cs != wbc::ControllerStatus::kOk ? kFsmHold
                      : scenario_.safe                 ? kFsmSafe
                                                       : kFsmActive;
  record_.detected_fault = static_cast<uint8_t>(summary_.detected.fault);
  if (scenario_.safe) ++summary_.safe_mode_ticks;
  for (int c = 0; c < input_.contacts.size(); ++c) {
    const int frame = input_.contacts[c].frame;
    for (std::size_t s = 0; s < 4; ++s) {
      if (scenario_.surface_frames[s] != frame) continue;
      ContactLog& cl = record_.contacts[s];
      const auto ci = static_cast<std::size_t>(c);
      const wbc::Vector3 normal = wbc::frame_placement(model, kinematics_, frame).linear().col(2);
      const wbc::Vector3& fm = input_.measured_forces_N[ci];
      cl.active = 1;
      cl.target_normal_force_n = s >= 2 ? scenario_.target_force_N[s - 2] : 0.0;
      cl.measured_normal_force_n = normal.dot(fm);
      for (int k = 0; k < 3; ++k) {
        cl.measured_force_n[k] = fm(k);
        cl.qp_force_n[k] = output_.contact_forces_N[ci](k);
      }
      if (s >= 2 && scenario_.regulated[s - 2]) {
        ContactStats& st = summary_.force_error[s - 2];
        const double e = std::abs(cl.target_normal_force_n - cl.measured_normal_force_n);
        ++st.samples;
        st.sum_sq += e * e;
        st.max_abs = std::max(st.max_abs, e);
      }
    }
  }
  for (std::size_t slot = 0; slot < 4; ++slot) {
    const wbc::Vector3 p =
        wbc::frame_placement(model, measured_kinematics_, scenario_.surface_frames[slot])
            .translation();
    for (int k = 0; k < 3; ++k) record_.contacts[slot].position_m[k] = p(k);
  }
  for (int k = 0; k < 3; ++k) {
    record_.command_com_m[k] = output_.com_m(k);
    record_.com_m[k] = estimate_.com_m(k);
    record_.com_velocity_mps[k] = estimate_.com_velocity_mps(k);
    record_.com_target_velocity_mps[k] = output_.com_admittance_velocity_mps(k);
  }
  if (input_.region != nullptr) {
    record_.region_faces = static_cast<uint16_t>(input_.region->halfspaces.size());
    record_.region_vertices = static_cast<uint16_t>(input_.region->vertices.size());
    record_.region_margin_m = balance::signed_margin_m(*input_.region, output_.com_m);
    summary_.min_margin_m = std::min(summary_.min_margin_m, record_.region_margin_m);
  } else {
    record_.region_margin_m = std::numeric_limits<double>::quiet_NaN();
    ++summary_.ticks_without_region;
  }
  record_.region_sequence = region_sequence_;
  record_.qp_status = static_cast<uint8_t>(output_.qp_status);
  record_.qp_iterations = static_cast<uint16_t>(output_.qp_iterations);
  record_.qp_active_set = static_cast<uint16_t>(output_.qp_active_set);
  record_.controller_status = static_cast<uint8_t>(cs);
  summary_.qp_iterations_max = std::max(summary_.qp_iterations_max, output_.qp_iterations);
  qp_iterations_sum_ += output_.qp_iterations;
  record_.estimate_us = estimate_us;
  record_.region_us = region_us;
  record_.qp_us = qp_us;
  if (world_) {
    record_.box_x_m = world_->box_pose().translation().x();  // ground truth: log only
    if (sim_base_frame_ >= 0)
      record_.base_position_error_m =
          (estimate_.q.base_position_m - world_->base_pose().translation()).norm();
    // Falls and foot slip: ground truth, statistics only.
    const double base_z = world_->base_pose().translation().z();
    record_.base_height_m = base_z;
    summary_.base_height_min_m = std::min(summary_.base_height_min_m, base_z);
    if (base_z < kFallHeight_m) summary_.fell = true;
    for (std::size_t f = 0; f < 2; ++f) {
      if (sim_sole_frames_[f] < 0) continue;
      const wbc::Vector3 d =
          world_->frame_pose(sim_sole_frames_[f]).translation() - sole_start_m_[f];
      summary_.foot_slip_max_m = std::max(summary_.foot_slip_max_m, d.head<2>().norm());
    }
  } else {
    // No simulator in this process: the box is unknown, a fall is judged from the estimate.
    record_.box_x_m = std::numeric_limits<double>::quiet_NaN();
    record_.base_position_error_m = std::numeric_limits<double>::quiet_NaN();
    const double base_z = estimate_.q.base_position_m.z();
    record_.base_height_m = base_z;
    summary_.base_height_min_m = std::min(summary_.base_height_min_m, base_z);
    if (base_z < kFallHeight_m) summary_.fell = true;
  }
  record_.foot_slip_m = summary_.foot_slip_max_m;
  if (input_.region != nullptr && record_.region_margin_m < 0.0)
    ++summary_.com_outside_region_ticks;
  if (snapshots_.due(tick_, ev.contact_set_changed, ev.ramping))
    push_snapshot(ev.contact_set_changed);

  // The command state moves on.
  if (cs == wbc::ControllerStatus::kOk) {
    input_.q = output_.q_next;
    input_.v = output_.v_next;
  } else {
    input_.v.setZero();
  }
  record_.total_us = us_since(t_start);
  if (tick_us_.size() < tick_us_.capacity()) tick_us_.push_back(record_.total_us);

  const hal::HalStatus wt = hal_->wait_for_tick(deadline_ns_);
  if (wt == hal::HalStatus::kDeadlineMiss) {
    record_.overrun = 1;
    ++summary_.overruns;
    deadline_ns_ = hal_->now_ns();
  }
  // Paced to the wall clock: the simulated tick (physics included) must fit in 5 ms.
  if (pace_to_wall_clock() && wall_timer_.wait_next() == hal::TimerStatus::kOverrun) {
    record_.overrun = 1;
    ++summary_.overruns;
    summary_.max_lateness_us = std::max(summary_.max_lateness_us,
                                        1e-3 * static_cast<double>(wall_timer_.last_lateness_ns()));
  }
  if (log_) (void)log_->push(record_);
  ++tick_;
  summary_.ticks = tick_;
  summary_.time_s = static_cast<double>(tick_) * kPeriodS;
  if (wt == hal::HalStatus::kFault) return on_fault();
  const LoopStatus end = scenario_.safe ? LoopStatus::kSafeStop : LoopStatus::kDone;
  if (ev.done) return end;
  if (config_.duration_cap_s > 0.0 && summary_.time_s >= config_.duration_cap_s - 1e-9) return end;
  return LoopStatus::kOk;
}

void ControlLoop::latch_fault(MonitorFault fault, const MonitorEvent& event) {
  if (summary_.detected.fault != MonitorFault::kNone) return;  // the first one stays
  summary_.detected = event;
  summary_.detected.fault = fault;
}

void ControlLoop::push_snapshot(bool contact_set_changed) {
  // The region in use at this tick: with the worker it may be a few ticks older than the
  // contact set (its sequence number says which).
  if (!log_ || input_.region == nullptr) return;
  RegionSnapshot& s = snapshot_;
  reset(s);
  s.tick = tick_;
  s.time_s = static_cast<double>(tick_) * kPeriodS;
  s.label = contact_set_changed ? 0 : 1;
  s.region_sequence = region_sequence_;
  for (int k = 0; k < 3; ++k) s.com_m[k] = output_.com_m(k);
  for (int c = 0; c < input_.contacts.size(); ++c)
    for (std::size_t slot = 0; slot < 4; ++slot)
      if (scenario_.surface_frames[slot] == input_.contacts[c].frame) {
        s.force_bounds_n[slot][0] = input_.contacts[c].min_normal_force_N;
        s.force_bounds_n[slot][1] = input_.contacts[c].max_normal_force_N;
      }
  // The horizontal cross-section's outline: the convex hull of the vertices' x, y (a 3D region
  // of zero-acceleration equilibrium is a vertical prism; its vertices are not one loop).
  const auto& v = input_.region->vertices;
  int n = 0;
  for (int i = 0; i < v.size() && n < static_cast<int>(hull_points_.size()); ++i)
    hull_points_[static_cast<std::size_t>(n++)] = v[i].head<2>();
  std::sort(hull_points_.begin(), hull_points_.begin() + n,
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
              return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
            });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  int k = 0;  // Andrew's monotone chain, counter-clockwise, into hull_
  for (int i = 0; i < n; ++i) {
    while (k >= 2 &&
           cross(hull_[static_cast<std::size_t>(k - 2)], hull_[static_cast<std::size_t>(k - 1)],
                 hull_points_[static_cast<std::size_t>(i)]) <= 0.0)
      --k;
    hull_[static_cast<std::size_t>(k++)] = hull_points_[static_cast<std::size_t>(i)];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower &&
           cross(hull_[static_cast<std::size_t>(k - 2)], hull_[static_cast<std::size_t>(k - 1)],
                 hull_points_[static_cast<std::size_t>(i)]) <= 0.0)
      --k;
    hull_[static_cast<std::size_t>(k++)] = hull_points_[static_cast<std::size_t>(i)];
  }
  if (k > 1) --k;  // the last point repeats the first
  struct HullView {
    const Eigen::Vector2d* p;
    int n;
    [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(n); }
    const Eigen::Vector2d& operator[](int i) const { return p[i]; }
  };
  (void)set_polygon(s, HullView{hull_.data(), n < 3 ? 0 : k});
  (void)log_->push_snapshot(s);
}

const LoopSummary& ControlLoop::finish() {
  if (finished_) return summary_;
  finished_ = true;
  if (active_ || summary_.ticks > 0)
    summary_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  if (worker_) worker_->stop();
  if (active_) {
    (void)hal_->deactivate();
    active_ = false;
  }
  if (summary_.outcome == LoopStatus::kOk)
    summary_.outcome =
        summary_.detected.fault != MonitorFault::kNone ? LoopStatus::kSafeStop : LoopStatus::kDone;
  if (log_ && log_->running()) {
    (void)log_->stop();
    summary_.log_records_dropped = log_->stats().records_dropped;
  }
  if (world_) summary_.box_end_x_m = world_->box_pose().translation().x();
  if (!tick_us_.empty()) {
    std::vector<double> t = tick_us_;
    std::sort(t.begin(), t.end());
    auto pct = [&](double p) {
      const auto i = static_cast<std::size_t>(p * static_cast<double>(t.size() - 1));
      return t[i];
    };
    summary_.tick_p50_us = pct(0.5);
    summary_.tick_p99_us = pct(0.99);
    summary_.tick_max_us = t.back();
  }
  if (summary_.ticks > 0)
    summary_.qp_iterations_mean = qp_iterations_sum_ / static_cast<double>(summary_.ticks);
  return summary_;
}

// After a HAL fault the backend keeps cycling for a while with the drives stopped (the CAN
// master sends quick stop with the last good targets; the simulation holds the last command),
// so that the stop completes under supervision and the bus stays alive, instead of the process
// leaving the drives to their own heartbeat-loss reaction at once.
void ControlLoop::hold_after_fault() {
  for (int k = 0; k < kFaultHoldTicks; ++k) {
    deadline_ns_ += kPeriodNs;
    const hal::HalStatus s = hal_->wait_for_tick(deadline_ns_);
    if (s != hal::HalStatus::kFault && s != hal::HalStatus::kOk) break;
    ++summary_.fault_hold_ticks;
  }
}

LoopStatus ControlLoop::run(const LoopConfig& config) {
  LoopStatus st = configure(config);
  if (st != LoopStatus::kOk) return st;
  st = activate();
  if (st != LoopStatus::kOk) return st;
  do {
    st = tick();
  } while (st == LoopStatus::kOk);
  if (st == LoopStatus::kHalFault) hold_after_fault();
  (void)finish();
  return summary_.outcome;
}

void print_summary(const LoopSummary& s, const LoopConfig& config) {
  std::printf("scenario      %s (region: %s)\n", to_string(config.scenario),
              config.region_mode == RegionMode::kWorker ? "worker" : "inline");
  std::printf("outcome       %s after %llu ticks (%.2f s)\n", to_string(s.outcome),
              static_cast<unsigned long long>(s.ticks), s.time_s);
  if (s.outcome == LoopStatus::kHalFault)
    std::printf(
        "fault         device %s index %d reason %s at %.3f s (detail 0x%x); drives stopped "
        "and held for %d ticks\n",
        hal::to_string(s.fault.device), s.fault.index, hal::to_string(s.fault.reason),
        1e-9 * static_cast<double>(s.fault.time_ns), s.fault.detail, s.fault_hold_ticks);
  if (s.outcome == LoopStatus::kHalFault && s.fault_bus >= 0)
    std::printf("fault at      bus %d node 0x%02x\n", s.fault_bus, s.fault_node);
  if (s.detected.fault != MonitorFault::kNone)
    std::printf("detected      %s on %s %d (value %.4g) at %.3f s: safe behaviour for %d ticks\n",
                to_string(s.detected.fault), to_string(s.detected.device), s.detected.index,
                s.detected.value, 1e-9 * static_cast<double>(s.detected.time_ns),
                s.safe_mode_ticks);
  const char* hands[2] = {"right hand", "left hand"};
  for (std::size_t h = 0; h < 2; ++h)
    if (s.force_error[h].samples > 0)
      std::printf("force error   %s: RMS %.2f N, max %.2f N over %d regulated ticks\n", hands[h],
                  s.force_error[h].rms(), s.force_error[h].max_abs, s.force_error[h].samples);
  if (s.ground_truth)
    std::printf("box           x %.4f -> %.4f m (displacement %.1f mm)\n", s.box_start_x_m,
                s.box_end_x_m, 1e3 * (s.box_end_x_m - s.box_start_x_m));
  else
    std::printf("box           not observed by the controller (see the simulator's summary)\n");
  std::printf("balance       min margin %.1f mm (command CoM); %d ticks without region\n",
              1e3 * s.min_margin_m, s.ticks_without_region);
  std::printf("qp            %d failures; iterations mean %.1f max %d\n", s.qp_failures,
              s.qp_iterations_mean, s.qp_iterations_max);
  std::printf("tick compute  p50 %.0f us, p99 %.0f us, max %.0f us; %d overruns\n", s.tick_p50_us,
              s.tick_p99_us, s.tick_max_us, s.overruns);
  if (config.region_mode == RegionMode::kInline)
    std::printf("region inline %d computations, max %.0f us\n", s.region_computations,
                s.region_compute_max_us);
  else
    std::printf("region worker %d regions adopted %d ticks after submission; %d late\n",
                s.region_computations, config.region_latency_ticks, s.regions_late);
  std::printf("log           %s (%llu records dropped)\n",
              s.log_path.empty() ? "(none)" : s.log_path.c_str(),
              static_cast<unsigned long long>(s.log_records_dropped));
}

}  // namespace firmware
