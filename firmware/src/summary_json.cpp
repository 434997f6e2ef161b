#include "firmware/summary_json.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/cli_options.hpp"

namespace firmware {
namespace {

// LoopSummary's "never updated" initial values (loop_summary.hpp).
constexpr double kUnsetMin = 1e9;

class JsonWriter {
 public:
  std::string& out() { return out_; }

  void key(const char* k) {
    separator();
    quoted(k);
    out_ += ": ";
    fresh_ = true;  // the value follows without a separator
  }
  void begin_object() {
    separator();
    out_ += depth_ == 0 ? "{\n  " : "{";
    ++depth_;
    fresh_ = true;
  }
  void end_object() {
    --depth_;
    out_ += depth_ == 0 ? "\n}" : "}";
    fresh_ = false;
  }
  void begin_array() {
    separator();
    out_ += "[";
    ++depth_;
    fresh_ = true;
  }
  void end_array() {
    --depth_;
    out_ += "]";
    fresh_ = false;
  }
  void string(std::string_view s) {
    separator();
    quoted(s);
  }

  void number(double v) {
    separator();
    if (!std::isfinite(v)) {
      out_ += "null";
      return;
    }
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.9g", v);
    out_ += buf;
  }
  void integer(long long v) {
    separator();
    out_ += std::to_string(v);
  }
  void boolean(bool v) {
    separator();
    out_ += v ? "true" : "false";
  }
  void null() {
    separator();
    out_ += "null";
  }

  void field(const char* k, double v) {
    key(k);
    number(v);
  }
  void field_int(const char* k, long long v) {
    key(k);
    integer(v);
  }
  void field_bool(const char* k, bool v) {
    key(k);
    boolean(v);
  }
  void field_string(const char* k, std::string_view v) {
    key(k);
    string(v);
  }
  // v, or null when it is the "not measured" value.
  void field_measured(const char* k, double v, bool measured) {
    key(k);
    if (measured) {
      number(v);
    } else {
      null();
    }
  }

 private:
  void quoted(std::string_view s) {
    out_ += '"';
    for (const char c : s) {
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\t':
          out_ += "\\t";
          break;
        case '\r':
          out_ += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(c));
            out_ += buf;
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
  }
  // A comma before every value of an object but the first (keys reset fresh_ for theirs);
  // one top-level field per line.
  void separator() {
    if (!fresh_) out_ += depth_ == 1 ? ",\n  " : ", ";
    fresh_ = false;
  }
  std::string out_;
  int depth_ = 0;
  bool fresh_ = true;
};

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
  }
  return "unknown";
}

std::string summary_json(const LoopSummary& s, const LoopConfig& c) {
  JsonWriter w;
  w.begin_object();
  w.field_string("scenario", c.scenario.name.data());
  w.field_string("backend", backend_name(c.backend));
  w.field_string("outcome", outcome_token(s.outcome));
  w.field_bool("realtime", c.realtime);
  w.field_bool("com_admittance", c.com_admittance);
  w.field_string("region_mode", c.region_mode == RegionMode::kWorker ? "worker" : "inline");
  // Without the simulator in this process (the CAN backend) the box and the foot slip are not
  // known here (null; the emulator's own summary has them) and `fell` comes from the estimate.
  w.field_string("ground_truth", s.ground_truth ? "simulator" : "none");
  w.field_bool("fell", s.fell);
  w.field_measured("box_start_x_m", s.box_start_x_m, s.ground_truth);
  w.field_measured("box_end_x_m", s.box_end_x_m, s.ground_truth);
  w.field_measured("box_displacement_m", s.box_end_x_m - s.box_start_x_m, s.ground_truth);

  const char* hands[2] = {"right_hand", "left_hand"};
  w.key("force_rms_error_N");
  w.begin_object();
  for (std::size_t h = 0; h < 2; ++h)
    w.field_measured(hands[h], s.force_error[h].rms(), s.force_error[h].samples > 0);
  w.end_object();
  w.key("force_max_error_N");
  w.begin_object();
  for (std::size_t h = 0; h < 2; ++h)
    w.field_measured(hands[h], s.force_error[h].max_abs, s.force_error[h].samples > 0);
  w.end_object();
  w.key("force_regulated_ticks");
  w.begin_object();
  for (std::size_t h = 0; h < 2; ++h) w.field_int(hands[h], s.force_error[h].samples);
  w.end_object();

  w.field_measured("min_margin_m", s.min_margin_m, s.min_margin_m < kUnsetMin);
  w.field_int("ticks_without_region", s.ticks_without_region);
  w.field_int("com_outside_region_ticks", s.com_outside_region_ticks);
  w.key("tick_us");
  w.begin_object();
  w.field("p50", s.tick_p50_us);
  w.field("p99", s.tick_p99_us);
  w.field("max", s.tick_max_us);
  w.end_object();
  w.field_int("qp_failures", s.qp_failures);
  w.key("qp_iterations");
  w.begin_object();
  w.field("mean", s.qp_iterations_mean);
  w.field_int("max", s.qp_iterations_max);
  w.end_object();
  w.field_int("ticks", static_cast<long long>(s.ticks));
  w.field_int("overruns", s.overruns);
  w.field("sim_time_s", s.time_s);
  w.field("wall_time_s", s.wall_time_s);
  w.field_measured("realtime_ratio", s.time_s / s.wall_time_s, s.wall_time_s > 0.0);
  w.field_measured("base_height_min_m", s.base_height_min_m, s.base_height_min_m < kUnsetMin);
  w.field_measured("foot_slip_max_m", s.foot_slip_max_m, s.ground_truth);
  w.field_int("region_computations", s.region_computations);
  w.key("region_age_ticks");
  w.begin_object();
  w.field_int("p50", static_cast<long long>(s.region_age_p50_ticks));
  w.field_int("max", static_cast<long long>(s.region_age_max_ticks));
  w.field_int("stale_ticks", s.region_stale_ticks);
  w.end_object();
  // Hardware counters of the tick's computation, or why there are none (null values).
  w.key("tick_counters");
  w.begin_object();
  w.field_string("status", s.hw_counters ? "ok" : s.hw_counters_reason);
  w.field_measured("instructions_p50", static_cast<double>(s.tick_instructions_p50), s.hw_counters);
  w.field_measured("instructions_max", static_cast<double>(s.tick_instructions_max), s.hw_counters);
  w.field_measured("cycles_p50", static_cast<double>(s.tick_cycles_p50), s.hw_counters);
  w.field_measured("cycles_max", static_cast<double>(s.tick_cycles_max), s.hw_counters);
  w.end_object();
  w.field_string("log_path", s.log_path);
  w.field_int("log_records_dropped", static_cast<long long>(s.log_records_dropped));

  w.key("fault");
  if (s.outcome == LoopStatus::kHalFault || s.fault.device != hal::Device::kNone ||
      s.fault.reason != hal::FaultReason::kNone) {
    w.begin_object();
    w.field_string("device", hal::to_string(s.fault.device));
    w.field_int("index", s.fault.index);
    w.field_string("reason", hal::to_string(s.fault.reason));
    w.field("time_s", 1e-9 * static_cast<double>(s.fault.time_ns));
    w.field_int("detail", s.fault.detail);
    w.field_int("bus", s.fault_bus);
    w.field_int("node", s.fault_node);
    w.field_int("hold_ticks", s.fault_hold_ticks);
    w.end_object();
  } else {
    w.null();
  }
  // The input monitor's first detection (the loop then ran the safe behaviour).
  w.key("detected_fault");
  if (s.detected.fault != MonitorFault::kNone) {
    w.begin_object();
    w.field_string("fault", to_string(s.detected.fault));
    w.field_string("device", to_string(s.detected.device));
    w.field_int("index", s.detected.index);
    w.field("value", s.detected.value);
    w.field("time_s", 1e-9 * static_cast<double>(s.detected.time_ns));
    w.field_int("safe_mode_ticks", s.safe_mode_ticks);
    w.end_object();
  } else {
    w.null();
  }
  w.field_int("regions_late", s.regions_late);
  // --perturb: the draw (perturbation.hpp), or null.
  w.key("perturbation");
  if (const Perturbation& p = c.perturbation; p.enabled) {
    w.begin_object();
    w.field_int("seed", static_cast<long long>(p.seed));
    w.field("box_mass_kg", p.box_mass_kg);
    w.field("box_friction_scale", p.box_friction_scale);
    w.field("table_dz_m", p.table_dz_m);
    w.field("table_dx_m", p.table_dx_m);
    w.field("table_dy_m", p.table_dy_m);
    w.field("noise_scale", p.noise_scale);
    w.field_int("extra_latency_ticks", p.extra_latency_ticks);
    w.key("ft_bias_N");
    w.begin_array();
    for (const auto& sensor : p.ft_bias_N) {
      w.begin_array();
      for (const double b : sensor) w.number(b);
      w.end_array();
    }
    w.end_array();
    w.key("encoder_offset_counts");
    w.begin_array();
    for (const int counts : p.encoder_offset_counts) w.integer(counts);
    w.end_array();
    w.key("pushes");
    w.begin_array();
    for (const BasePush& push : p.pushes) {
      w.begin_object();
      w.field("start_s", push.start_s);
      w.field("duration_s", push.duration_s);
      w.field("force_x_N", push.force_N[0]);
      w.field("force_y_N", push.force_N[1]);
      w.end_object();
    }
    w.end_array();
    w.field("right_target_dx_m", p.right_target_dx_m);
    w.field("right_target_dy_m", p.right_target_dy_m);
    w.field("left_target_dy_m", p.left_target_dy_m);
    w.field("left_target_dz_m", p.left_target_dz_m);
    w.end_object();
  } else {
    w.null();
  }
  w.end_object();
  w.out() += '\n';
  return std::move(w.out());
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
