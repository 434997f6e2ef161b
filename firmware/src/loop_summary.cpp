#include "firmware/loop_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "firmware/contact_slots.hpp"
#include "firmware/control_step.hpp"

namespace firmware {

double ContactStats::rms() const { return samples > 0 ? std::sqrt(sum_sq / samples) : 0.0; }

void SummaryRecorder::configure(const LoopConfig& config, bool ground_truth, double duration_s) {
  tick_us_.clear();
  tick_us_.reserve(static_cast<std::size_t>(duration_s / kPeriodS) + 64);
  tick_counts_.clear();
  tick_counts_.reserve(tick_us_.capacity());
  region_age_bins_.fill(0);
  qp_iterations_sum_ = 0.0;
  summary_ = LoopSummary{};
  summary_.log_path = config.log_path;
  summary_.ground_truth = ground_truth;
}

void SummaryRecorder::add_faulted_step(const ControlStep& step, const StepResult& result) {
  summary_.detected = step.detected();
  if (result.controller == wbc::ControllerStatus::kQpContinued)
    ++summary_.qp_held_ticks;
  else if (result.controller != wbc::ControllerStatus::kOk)
    ++summary_.qp_failures;
  if (result.estimator != EstimatorStatus::kOk) ++summary_.estimator_degraded_ticks;
}

void SummaryRecorder::add_step(const ControlStep& step, const StepResult& result,
                               const LogRecord& record) {
  add_faulted_step(step, result);
  const ScenarioState& scenario = step.scenario();
  if (scenario.safe) ++summary_.safe_mode_ticks;
  for (int h = 0; h < 2; ++h) {
    const ContactLog& cl = record.contacts[hand_slot(h)];
    if (cl.active == 0 || !scenario.regulated[static_cast<std::size_t>(h)]) continue;
    ContactStats& st = summary_.force_error[static_cast<std::size_t>(h)];
    const double e = std::abs(cl.target_normal_force_N - cl.measured_normal_force_N);
    ++st.samples;
    st.sum_sq += e * e;
    st.max_abs = std::max(st.max_abs, e);
  }
  if (step.input().region != nullptr) {
    summary_.min_margin_m = std::min(summary_.min_margin_m, record.region_margin_m);
    if (record.region_margin_m < 0.0) ++summary_.com_outside_region_ticks;
  } else {
    ++summary_.ticks_without_region;
  }
  const int iterations = step.output().qp_iterations;
  summary_.qp_iterations_max = std::max(summary_.qp_iterations_max, iterations);
  qp_iterations_sum_ += iterations;
  const RegionStats& rs = step.region().stats();
  summary_.region_computations = rs.computations;
  summary_.region_inline_computations = rs.inline_computations;
  summary_.regions_superseded = rs.superseded;
  summary_.regions_late = rs.late;
  summary_.region_compute_max_us = rs.compute_max_us;
  const uint64_t age = step.region().age_ticks();
  ++region_age_bins_[std::min<std::size_t>(age, kAgeBins - 1)];
  summary_.region_age_max_ticks = std::max(summary_.region_age_max_ticks, age);
  if (age > 0) ++summary_.region_stale_ticks;
}

void SummaryRecorder::add_tick_time_us(double us) {
  if (tick_us_.size() < tick_us_.capacity()) tick_us_.push_back(us);
}

void SummaryRecorder::add_tick_counts(const hal::PerfSample& counts) {
  if (tick_counts_.size() < tick_counts_.capacity()) tick_counts_.push_back(counts);
}

void SummaryRecorder::finish(const ControlStep& step) {
  const RegionStats& rs = step.region().stats();
  summary_.region_computations = rs.computations;
  summary_.region_inline_computations = rs.inline_computations;
  summary_.regions_superseded = rs.superseded;
  summary_.regions_late = rs.late;
  summary_.region_compute_max_us = rs.compute_max_us;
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
  uint64_t aged = 0, total = 0;
  for (const uint64_t n : region_age_bins_) total += n;
  for (std::size_t a = 0; a < kAgeBins; ++a) {
    aged += region_age_bins_[a];
    if (2 * aged >= total && total > 0) {
      summary_.region_age_p50_ticks = a;
      break;
    }
  }
  if (!tick_counts_.empty()) {
    std::vector<uint64_t> instructions, cycles;
    for (const hal::PerfSample& c : tick_counts_) {
      instructions.push_back(c.instructions);
      cycles.push_back(c.cycles);
    }
    std::sort(instructions.begin(), instructions.end());
    std::sort(cycles.begin(), cycles.end());
    summary_.tick_instructions_p50 = instructions[(instructions.size() - 1) / 2];
    summary_.tick_instructions_max = instructions.back();
    summary_.tick_cycles_p50 = cycles[(cycles.size() - 1) / 2];
    summary_.tick_cycles_max = cycles.back();
  }
  if (summary_.ticks > 0)
    summary_.qp_iterations_mean = qp_iterations_sum_ / static_cast<double>(summary_.ticks);
}

void print_summary(const LoopSummary& s, const LoopConfig& config) {
  std::printf("scenario      %s (region: %s)\n", config.scenario.title.data(),
              to_string(config.region_mode));
  std::printf("outcome       %s after %llu ticks (%.2f s)\n", to_string(s.outcome),
              static_cast<unsigned long long>(s.ticks), s.time_s);
  if (const Perturbation& p = config.perturbation; p.enabled) {
    std::printf(
        "perturb       seed %llu: box %.2f kg, friction x%.3f; table dz %+.1f dx %+.1f dy %+.1f "
        "mm; noise x%.2f; latency +%d tick\n",
        static_cast<unsigned long long>(p.seed), p.box_mass_kg, p.box_friction_scale,
        1e3 * p.table_dz_m, 1e3 * p.table_dx_m, 1e3 * p.table_dy_m, p.noise_scale,
        p.extra_latency_ticks);
    std::printf("perturb       targets right %+.1f %+.1f mm, left %+.1f %+.1f mm; FT z bias",
                1e3 * p.right_target_dx_m, 1e3 * p.right_target_dy_m, 1e3 * p.left_target_dy_m,
                1e3 * p.left_target_dz_m);
    for (const auto& b : p.ft_bias_N) std::printf(" %+.2f", b[2]);
    std::printf(" N\n");
    for (const BasePush& push : p.pushes)
      std::printf("perturb       push %.1f N at %.2f s for %.1f s (%+.1f, %+.1f N)\n",
                  std::hypot(push.force_N[0], push.force_N[1]), push.start_s, push.duration_s,
                  push.force_N[0], push.force_N[1]);
  }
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
  std::printf(
      "qp            %d failures; %d ticks held at the per-tick change budget; "
      "iterations mean %.1f max %d\n",
      s.qp_failures, s.qp_held_ticks, s.qp_iterations_mean, s.qp_iterations_max);
  std::printf("estimator     %d degraded ticks (status not ok)\n", s.estimator_degraded_ticks);
  std::printf("tick compute  p50 %.0f us, p99 %.0f us, max %.0f us; %d overruns\n", s.tick_p50_us,
              s.tick_p99_us, s.tick_max_us, s.overruns);
  if (s.hw_counters)
    std::printf("tick counters instructions p50 %llu max %llu; cycles p50 %llu max %llu\n",
                static_cast<unsigned long long>(s.tick_instructions_p50),
                static_cast<unsigned long long>(s.tick_instructions_max),
                static_cast<unsigned long long>(s.tick_cycles_p50),
                static_cast<unsigned long long>(s.tick_cycles_max));
  else
    std::printf("tick counters none: %s\n", s.hw_counters_reason.c_str());
  std::printf(
      "region age    p50 %llu ticks, max %llu ticks; %d ticks older than the newest "
      "due contact set\n",
      static_cast<unsigned long long>(s.region_age_p50_ticks),
      static_cast<unsigned long long>(s.region_age_max_ticks), s.region_stale_ticks);
  if (config.region_mode == RegionMode::kInline)
    std::printf("region inline %d computations, max %.0f us\n", s.region_computations,
                s.region_compute_max_us);
  else if (config.region_mode == RegionMode::kAuto)
    std::printf(
        "region auto   %d in the tick (max %.0f us), %d from the worker (%d adopted %d "
        "ticks after submission, %d superseded); %d late\n",
        s.region_inline_computations, s.region_compute_max_us,
        s.region_computations - s.region_inline_computations,
        s.region_computations - s.region_inline_computations - s.regions_superseded,
        config.region_latency_ticks, s.regions_superseded, s.regions_late);
  else
    std::printf("region worker %d regions adopted %d ticks after submission; %d late\n",
                s.region_computations, config.region_latency_ticks, s.regions_late);
  std::printf("log           %s (%llu records dropped)\n",
              s.log_path.empty() ? "(none)" : s.log_path.c_str(),
              static_cast<unsigned long long>(s.log_records_dropped));
}

}  // namespace firmware
