#include "firmware/control_loop.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <span>
#include <string_view>

namespace firmware {
namespace {

constexpr int kSettleTicks = 20;      // inactive ticks before activation: touchdown of reset()
constexpr int kFaultHoldTicks = 100;  // 0.5 s of supervised stop after a HAL fault

const char* backend_label(Backend backend) { return backend == Backend::kSim ? "sim" : "can"; }

// The names of an enum's values 0, 1, ... (its to_string() up to the first "unknown"), for the
// plotjuggler log's enum columns.
using NameTable = std::array<std::string_view, 32>;
template <class Enum>
std::span<const std::string_view> value_names(NameTable& out) {
  std::size_t n = 0;
  for (; n < out.size(); ++n) {
    const std::string_view name = to_string(static_cast<Enum>(n));
    if (name == "unknown") break;
    out[n] = name;
  }
  return {out.data(), n};
}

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
    case LoopStatus::kWrongState:
      return "wrong state";
    case LoopStatus::kInterrupted:
      return "interrupted";
    case LoopStatus::kMonitorError:
      return "input monitor error";
  }
  return "unknown";
}

ControlLoop::ControlLoop() = default;
ControlLoop::~ControlLoop() {
  step_.stop_region_worker();
  if (log_ && log_->running()) (void)log_->stop();
}

LoopStatus ControlLoop::configure(const LoopConfig& config, const RobotModel& robot,
                                  const BackendPorts& backend) {
  if (configured_) return LoopStatus::kWrongState;
  if (backend.hal == nullptr) return LoopStatus::kHalError;
  config_ = config;
  backend_ = backend;
  // The robot config's sensor frames (a RobotModel filled by hand keeps the defaults).
  const hrp4::RobotConfig& rc = robot.config;
  if (!rc.imu_frame.empty())
    step_.set_sensor_frames(rc.imu_frame.c_str(),
                            {rc.sole_frames[0].c_str(), rc.sole_frames[1].c_str()},
                            {rc.ft_frames[0].c_str(), rc.ft_frames[1].c_str(),
                             rc.ft_frames[2].c_str(), rc.ft_frames[3].c_str()});
  if (const LoopStatus st = configure_hal_for(robot.model); st != LoopStatus::kOk) return st;
  if (const LoopStatus st = step_.configure(robot.model, robot.surfaces, config);
      st != LoopStatus::kOk)
    return st;
  if (const LoopStatus st = start_log(); st != LoopStatus::kOk) return st;
  const double duration =
      config.duration_cap_s > 0.0 ? config.duration_cap_s : scenario_duration_s(config.scenario);
  ground_truth_.configure(backend.ground_truth, robot.config.fall_height_m);
  recorder_.configure(config, ground_truth_.available(), duration);
  recorder_.summary().hw_counters = perf_.open() == hal::PerfStatus::kOk;
  recorder_.summary().hw_counters_reason = perf_.reason();
  if (ground_truth_.available()) recorder_.summary().box_start_x_m = ground_truth_.box_x_m();
  configured_ = true;
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::configure_hal_for(const wbc::Model& model) {
  hal::RobotHal& hal = *backend_.hal;
  const hal::HalConfig hc = step_.hal_config(model, kPeriodNs);
  const hal::HalStatus hs = hal.configure(hc);
  if (hs == hal::HalStatus::kOk) return LoopStatus::kOk;
  std::fprintf(stderr, "HAL (%s backend) configure: %s", backend_label(config_.backend),
               hal::to_string(hs));
  if (backend_.diagnostics != nullptr) backend_.diagnostics->print_configure_error(stderr);
  if (hal.state() == hal::LifecycleState::kFault) {
    const hal::Fault f = hal.fault();
    std::fprintf(stderr, " (device %s index %d: %s, detail 0x%x)", hal::to_string(f.device),
                 f.index, hal::to_string(f.reason), f.detail);
  }
  std::fputc('\n', stderr);
  return LoopStatus::kHalError;
}

LoopStatus ControlLoop::start_log() {
  if (config_.log_path.empty()) return LoopStatus::kOk;
  log_ = std::make_unique<LogWriter>();
  LogHeader header;
  header.scenario = config_.scenario.title.data();
  header.backend = backend_label(config_.backend);
  header.period_s = kPeriodS;
  header.phase_names = std::span<const std::string_view>(kPhaseNames.data(), kPhaseNames.size());
  header.fsm_state_names = std::span<const std::string_view>(kFsmNames, std::size(kFsmNames));
  header.snapshot_labels =
      std::span<const std::string_view>(kSnapshotLabels, std::size(kSnapshotLabels));
  NameTable qp_names{}, controller_names{}, estimator_names{}, fault_names{};  // copied by start()
  header.qp_status_names = value_names<wbc::QpStatus>(qp_names);
  header.controller_status_names = value_names<wbc::ControllerStatus>(controller_names);
  header.estimator_status_names = value_names<EstimatorStatus>(estimator_names);
  header.detected_fault_names = value_names<MonitorFault>(fault_names);
  LogWriterConfig lc;
  lc.format = config_.log_format;
  lc.double_digits = config_.log_digits;
  if (log_->start(config_.log_path, header, lc) != LogStatus::kOk) return LoopStatus::kLogError;
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::activate() {
  if (!configured_ || active_) return LoopStatus::kWrongState;
  hal::RobotHal& hal = *backend_.hal;
  // Let the touchdown transient of the reset pass with the drives holding (inactive HAL),
  // estimating all along so that the estimator's filters have started.
  if (const LoopStatus st = step_.settle(hal, kSettleTicks, kPeriodNs); st != LoopStatus::kOk)
    return st;
  if (hal.activate() != hal::HalStatus::kOk) return LoopStatus::kHalError;
  if (const LoopStatus st = step_.start(); st != LoopStatus::kOk) return st;
  ground_truth_.start();
  snapshots_.start();
  if (log_) snapshots_.push(step_, 0, true, *log_);
  deadline_ns_ = hal.now_ns();
  tick_ = 0;
  wall_start_ = SteadyClock::now();
  if (pace_to_wall_clock() && wall_timer_.start(kPeriodNs) != hal::TimerStatus::kOnTime)
    return LoopStatus::kHalError;
  active_ = true;
  progress_.active.store(true, std::memory_order_relaxed);
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::tick() {
  if (!active_) return LoopStatus::kWrongState;
  tick_start_ = SteadyClock::now();
  (void)perf_.read(perf_start_);
  reset(record_);
  deadline_ns_ += kPeriodNs;
  const double time_s = static_cast<double>(tick_) * kPeriodS;

  const StepResult r = step_.run(*backend_.hal, tick_, time_s, !config_.realtime);
  if (r.hal_fault) {
    recorder_.add_faulted_step(step_, r);
    return on_fault();
  }

  // Log (margins of the command state the QP constrained), summary, ground truth.
  fill_step_record(step_, r, tick_, time_s, record_);
  recorder_.add_step(step_, r, record_);
  ground_truth_.observe(step_.estimate_now(), record_, recorder_.summary());
  if (log_) snapshots_.on_tick(step_, tick_, r.events.contact_set_changed, r.events.ramping, *log_);
  record_.total_us = us_since(tick_start_);
  recorder_.add_tick_time_us(record_.total_us);
  if (hal::PerfSample now; perf_.read(now)) recorder_.add_tick_counts(now - perf_start_);
  return end_of_tick(r);
}

LoopStatus ControlLoop::end_of_tick(const StepResult& result) {
  LoopSummary& s = recorder_.summary();
  const hal::HalStatus wt = backend_.hal->wait_for_tick(deadline_ns_);
  if (wt == hal::HalStatus::kDeadlineMiss) {
    record_.overrun = 1;
    ++s.overruns;
    deadline_ns_ = backend_.hal->now_ns();
  }
  // Paced to the wall clock: the simulated tick (physics included) must fit in 5 ms.
  if (pace_to_wall_clock() && wall_timer_.wait_next() == hal::TimerStatus::kOverrun) {
    record_.overrun = 1;
    ++s.overruns;
    s.max_lateness_us =
        std::max(s.max_lateness_us, 1e-3 * static_cast<double>(wall_timer_.last_lateness_ns()));
  }
  if (log_) (void)log_->push(record_);
  ++tick_;
  s.ticks = tick_;
  s.time_s = static_cast<double>(tick_) * kPeriodS;
  progress_.ticks.store(tick_, std::memory_order_relaxed);
  progress_.min_margin_m.store(s.min_margin_m, std::memory_order_relaxed);
  if (wt == hal::HalStatus::kFault) return on_fault();
  const LoopStatus end = step_.scenario().safe ? LoopStatus::kSafeStop : LoopStatus::kDone;
  if (result.events.done) return end;
  if (config_.duration_cap_s > 0.0 && s.time_s >= config_.duration_cap_s - 1e-9) return end;
  return LoopStatus::kOk;
}

LoopStatus ControlLoop::on_fault() {
  hal::RobotHal& hal = *backend_.hal;
  (void)hal.deactivate();  // from kFault the drives already hold their last command
  active_ = false;
  LoopSummary& s = recorder_.summary();
  s.outcome = LoopStatus::kHalFault;
  s.fault = hal.fault();
  if (backend_.diagnostics != nullptr) {
    const FaultLocation where = backend_.diagnostics->fault_location();
    s.fault_bus = where.bus;
    s.fault_node = where.node;
  }
  record_.fsm_state = kFsmFault;
  if (log_) (void)log_->push(record_);
  return LoopStatus::kHalFault;
}

const LoopSummary& ControlLoop::finish() {
  LoopSummary& s = recorder_.summary();
  if (finished_) return s;
  finished_ = true;
  progress_.active.store(false, std::memory_order_relaxed);
  if (active_ || s.ticks > 0)
    s.wall_time_s = std::chrono::duration<double>(SteadyClock::now() - wall_start_).count();
  step_.stop_region_worker();
  if (active_) {
    (void)backend_.hal->deactivate();
    active_ = false;
  }
  if (s.outcome == LoopStatus::kOk)
    s.outcome = s.detected.fault != MonitorFault::kNone ? LoopStatus::kSafeStop : LoopStatus::kDone;
  if (log_ && log_->running()) {
    (void)log_->stop();
    s.log_records_dropped = log_->stats().records_dropped;
  }
  if (ground_truth_.available()) s.box_end_x_m = ground_truth_.box_x_m();
  recorder_.finish(step_);
  return s;
}

// After a HAL fault the backend keeps cycling for a while with the drives stopped (the CAN
// master sends quick stop with the last good targets; the simulation holds the last command),
// so that the stop completes under supervision and the bus stays alive, instead of the process
// leaving the drives to their own heartbeat-loss reaction at once.
void ControlLoop::hold_after_fault() {
  for (int k = 0; k < kFaultHoldTicks; ++k) {
    deadline_ns_ += kPeriodNs;
    const hal::HalStatus s = backend_.hal->wait_for_tick(deadline_ns_);
    if (s != hal::HalStatus::kFault && s != hal::HalStatus::kOk) break;
    ++recorder_.summary().fault_hold_ticks;
  }
}

LoopStatus ControlLoop::run(const LoopConfig& config, const RobotModel& robot,
                            const BackendPorts& backend) {
  LoopStatus st = configure(config, robot, backend);
  if (st != LoopStatus::kOk) return st;
  st = activate();
  if (st != LoopStatus::kOk) return st;
  const std::atomic<bool>* stop = config.stop_request;
  do {
    st = tick();
    if (st == LoopStatus::kOk && stop != nullptr && stop->load(std::memory_order_relaxed)) {
      st = LoopStatus::kInterrupted;
      recorder_.summary().outcome = st;
    }
  } while (st == LoopStatus::kOk);
  if (st == LoopStatus::kHalFault) hold_after_fault();
  (void)finish();
  return recorder_.summary().outcome;
}

}  // namespace firmware
