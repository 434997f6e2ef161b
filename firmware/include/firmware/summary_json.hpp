#pragma once
// The machine-readable run summary of hrp4-controller (--summary FILE): one JSON object.
//
//   {"scenario": "force-regulation", "backend": "sim", "outcome": "completed",
//    "realtime": false, "com_admittance": true, "region_mode": "worker",
//    "ground_truth": "simulator" | "none", "fell": false,
//    "box_start_x_m", "box_end_x_m", "box_displacement_m",
//    "force_rms_error_N": {"right_hand", "left_hand"}, "force_max_error_N": {...},
//    "force_regulated_ticks": {...}, "min_margin_m", "ticks_without_region",
//    "com_outside_region_ticks", "tick_us": {"p50", "p99", "max"}, "qp_failures",
//    "estimator_degraded_ticks",
//    "qp_iterations": {"mean", "max"}, "ticks", "overruns", "sim_time_s", "wall_time_s",
//    "realtime_ratio", "base_height_min_m", "foot_slip_max_m", "region_computations",
//    "region_inline_computations", "regions_superseded",
//    "region_age_ticks": {"p50", "max", "stale_ticks"},
//    "tick_counters": {"status", "instructions_p50", "instructions_max", "cycles_p50",
//                      "cycles_max"},
//    "log_path", "log_records_dropped",
//    "fault": null | {"device", "index", "reason", "time_s", "detail", "bus", "node",
//                     "hold_ticks"},
//    "detected_fault": null | {"fault", "device", "index", "value", "time_s",
//                              "safe_mode_ticks"},
//    "regions_late", "perturbation": null | {the --perturb draw}}
//
// Written with nlohmann-json: numbers as the shortest text that reads back to the same double
// (integers as integers); NaN and infinities as null (JSON has neither). So are values
// that were never measured: a hand's force error with no regulated tick, min_margin_m with no
// region, base_height_min_m with no tick, realtime_ratio with no wall time.
// "outcome" is a stable token: ok, completed, hal_fault, safe_stop, model_error, sim_error,
// hal_error, estimator_error, controller_error, region_error, log_error, wrong_state,
// interrupted (SIGINT / SIGTERM), monitor_error.
#include <string>

#include "firmware/loop_config.hpp"
#include "firmware/loop_summary.hpp"

namespace firmware {

[[nodiscard]] const char* outcome_token(LoopStatus status);

// The summary as a JSON document (ends with a newline).
[[nodiscard]] std::string summary_json(const LoopSummary& summary, const LoopConfig& config);

// Writes summary_json() to path; false (and errno set) if the file cannot be written.
[[nodiscard]] bool write_summary_json(const std::string& path, const LoopSummary& summary,
                                      const LoopConfig& config);

}  // namespace firmware
