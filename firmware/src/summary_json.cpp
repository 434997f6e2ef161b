#include "firmware/summary_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "firmware/cli_options.hpp"

namespace firmware {
namespace {

// LoopSummary's "never updated" initial values (loop_summary.hpp).
constexpr double kUnsetMin = 1e9;

using Json = nlohmann::ordered_json;  // keys in the order written here

// A number, or null when it is not finite (JSON has neither NaN nor infinities).
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
// v, or null when it is the "not measured" value.
Json measured(double v, bool is_measured) { return is_measured ? number(v) : Json(nullptr); }
template <class Int>
Json measured_int(Int v, bool is_measured) {
  return is_measured ? Json(v) : Json(nullptr);
}

// --perturb: the draw (perturbation.hpp), or null.
Json perturbation_json(const Perturbation& p) {
  if (!p.enabled) return nullptr;
  Json j;
  j["seed"] = p.seed;
  j["box_mass_kg"] = number(p.box_mass_kg);
  j["box_friction_scale"] = number(p.box_friction_scale);
  j["table_dz_m"] = number(p.table_dz_m);
  j["table_dx_m"] = number(p.table_dx_m);
  j["table_dy_m"] = number(p.table_dy_m);
  j["noise_scale"] = number(p.noise_scale);
  j["extra_latency_ticks"] = p.extra_latency_ticks;
  j["ft_bias_N"] = Json::array();
  for (const auto& sensor : p.ft_bias_N) {
    Json axes = Json::array();
    for (const double b : sensor) axes.push_back(number(b));
    j["ft_bias_N"].push_back(axes);
  }
  j["encoder_offset_counts"] = p.encoder_offset_counts;
  j["pushes"] = Json::array();
  for (const BasePush& push : p.pushes)
    j["pushes"].push_back({{"start_s", number(push.start_s)},
                           {"duration_s", number(push.duration_s)},
                           {"force_x_N", number(push.force_N[0])},
                           {"force_y_N", number(push.force_N[1])}});
  j["right_target_dx_m"] = number(p.right_target_dx_m);
  j["right_target_dy_m"] = number(p.right_target_dy_m);
  j["left_target_dy_m"] = number(p.left_target_dy_m);
  j["left_target_dz_m"] = number(p.left_target_dz_m);
  return j;
}

}  // namespace

const char* outcome_token(LoopStatus status) {
  switch (status) {
    case LoopStatus::kOk:
      return "ok";
    case LoopStatus::kDone:
      return "completed";
    case LoopStatus::kHalFault:
      return "hal_fault";
    case LoopStatus::kSafeStop:
      return "safe_stop";
    case LoopStatus::kModelError:
      return "model_error";
    case LoopStatus::kSimError:
      return "sim_error";
    case LoopStatus::kHalError:
      return "hal_error";
    case LoopStatus::kEstimatorError:
      return "estimator_error";
    case LoopStatus::kControllerError:
      return "controller_error";
    case LoopStatus::kRegionError:
      return "region_error";
    case LoopStatus::kLogError:
      return "log_error";
    case LoopStatus::kWrongState:
      return "wrong_state";
    case LoopStatus::kInterrupted:
      return "interrupted";
    case LoopStatus::kMonitorError:
      return "monitor_error";
  }
  return "unknown";
}

std::string summary_json(const LoopSummary& s, const LoopConfig& c) {
  Json j;
  j["scenario"] = c.scenario.name.data();
  j["backend"] = backend_name(c.backend);
  j["outcome"] = outcome_token(s.outcome);
  j["realtime"] = c.realtime;
  j["com_admittance"] = c.com_admittance;
  j["region_mode"] = to_string(c.region_mode);
  // Without the simulator in this process (the CAN backend) the box and the foot slip are not
  // known here (null; the emulator's own summary has them) and `fell` comes from the estimate.
  j["ground_truth"] = s.ground_truth ? "simulator" : "none";
  j["fell"] = s.fell;
  j["box_start_x_m"] = measured(s.box_start_x_m, s.ground_truth);
  j["box_end_x_m"] = measured(s.box_end_x_m, s.ground_truth);
  j["box_displacement_m"] = measured(s.box_end_x_m - s.box_start_x_m, s.ground_truth);

  const char* hands[2] = {"right_hand", "left_hand"};
  for (std::size_t h = 0; h < 2; ++h) {
    const bool regulated = s.force_error[h].samples > 0;
    j["force_rms_error_N"][hands[h]] = measured(s.force_error[h].rms(), regulated);
    j["force_max_error_N"][hands[h]] = measured(s.force_error[h].max_abs, regulated);
  }
  for (std::size_t h = 0; h < 2; ++h)
    j["force_regulated_ticks"][hands[h]] = s.force_error[h].samples;

  j["min_margin_m"] = measured(s.min_margin_m, s.min_margin_m < kUnsetMin);
  j["ticks_without_region"] = s.ticks_without_region;
  j["com_outside_region_ticks"] = s.com_outside_region_ticks;
  j["tick_us"] = {{"p50", number(s.tick_p50_us)},
                  {"p99", number(s.tick_p99_us)},
                  {"max", number(s.tick_max_us)}};
  j["qp_failures"] = s.qp_failures;
  j["qp_held_ticks"] = s.qp_held_ticks;
  j["estimator_degraded_ticks"] = s.estimator_degraded_ticks;
  j["qp_iterations"] = {{"mean", number(s.qp_iterations_mean)}, {"max", s.qp_iterations_max}};
  j["ticks"] = s.ticks;
  j["overruns"] = s.overruns;
  j["sim_time_s"] = number(s.time_s);
  j["wall_time_s"] = number(s.wall_time_s);
  j["realtime_ratio"] = measured(s.time_s / s.wall_time_s, s.wall_time_s > 0.0);
  j["base_height_min_m"] = measured(s.base_height_min_m, s.base_height_min_m < kUnsetMin);
  j["foot_slip_max_m"] = measured(s.foot_slip_max_m, s.ground_truth);
  j["region_computations"] = s.region_computations;
  j["region_inline_computations"] = s.region_inline_computations;
  j["regions_superseded"] = s.regions_superseded;
  j["region_age_ticks"] = {{"p50", s.region_age_p50_ticks},
                           {"max", s.region_age_max_ticks},
                           {"stale_ticks", s.region_stale_ticks}};
  // Hardware counters of the tick's computation, or why there are none (null values).
  j["tick_counters"] = {{"status", s.hw_counters ? "ok" : s.hw_counters_reason},
                        {"instructions_p50", measured_int(s.tick_instructions_p50, s.hw_counters)},
                        {"instructions_max", measured_int(s.tick_instructions_max, s.hw_counters)},
                        {"cycles_p50", measured_int(s.tick_cycles_p50, s.hw_counters)},
                        {"cycles_max", measured_int(s.tick_cycles_max, s.hw_counters)}};
  j["log_path"] = s.log_path;
  j["log_records_dropped"] = s.log_records_dropped;

  if (s.outcome == LoopStatus::kHalFault || s.fault.device != hal::Device::kNone ||
      s.fault.reason != hal::FaultReason::kNone) {
    j["fault"] = {{"device", hal::to_string(s.fault.device)},
                  {"index", s.fault.index},
                  {"reason", hal::to_string(s.fault.reason)},
                  {"time_s", number(1e-9 * static_cast<double>(s.fault.time_ns))},
                  {"detail", s.fault.detail},
                  {"bus", s.fault_bus},
                  {"node", s.fault_node},
                  {"hold_ticks", s.fault_hold_ticks}};
  } else {
    j["fault"] = nullptr;
  }
  // The input monitor's first detection (the loop then ran the safe behaviour).
  if (s.detected.fault != MonitorFault::kNone) {
    j["detected_fault"] = {{"fault", to_string(s.detected.fault)},
                           {"device", to_string(s.detected.device)},
                           {"index", s.detected.index},
                           {"value", number(s.detected.value)},
                           {"time_s", number(1e-9 * static_cast<double>(s.detected.time_ns))},
                           {"safe_mode_ticks", s.safe_mode_ticks}};
  } else {
    j["detected_fault"] = nullptr;
  }
  j["regions_late"] = s.regions_late;
  j["perturbation"] = perturbation_json(c.perturbation);
  // Invalid UTF-8 in a string (a log path) is replaced, not thrown on.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + '\n';
}

bool write_summary_json(const std::string& path, const LoopSummary& summary,
                        const LoopConfig& config) {
  const std::string text = summary_json(summary, config);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  return written && closed;
}

}  // namespace firmware
