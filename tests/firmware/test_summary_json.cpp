// firmware::summary_json: a summary with known values (a fault, NaN and infinities, unmeasured
// fields, a path needing escapes) written out and parsed back by an independent, strict JSON
// parser (nlohmann::json: rejects NaN literals, trailing commas, bad escapes), with duplicate
// keys detected while parsing; every key and value checked against the values set here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/scenario_file.hpp"
#include "firmware/summary_json.hpp"

namespace firmware {
namespace {

using nlohmann::json;

// Parses strictly and fails the test on a key repeated within one object.
json parse_strict(const std::string& text) {
  std::vector<std::set<std::string>> keys;
  bool duplicate = false;
  std::string duplicate_key;
  const json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end) keys.pop_back();
    if (event == json::parse_event_t::key &&
        !keys.back().insert(parsed.get<std::string>()).second) {
      duplicate = true;
      duplicate_key = parsed.get<std::string>();
    }
    return true;
  };
  json j = json::parse(text, cb);  // throws on invalid JSON: the test fails
  EXPECT_FALSE(duplicate) << "duplicate key " << duplicate_key;
  return j;
}

const std::vector<std::string> kRequiredKeys = {"scenario",
                                                "backend",
                                                "outcome",
                                                "fell",
                                                "box_displacement_m",
                                                "force_rms_error_N",
                                                "force_max_error_N",
                                                "min_margin_m",
                                                "com_outside_region_ticks",
                                                "tick_us",
                                                "qp_failures",
                                                "qp_held_ticks",
                                                "estimator_degraded_ticks",
                                                "ticks",
                                                "overruns",
                                                "sim_time_s",
                                                "wall_time_s",
                                                "realtime_ratio",
                                                "base_height_min_m",
                                                "foot_slip_max_m",
                                                "fault"};

void expect_near_rel(const json& v, double expected, const std::string& what) {
  ASSERT_TRUE(v.is_number()) << what << " is " << v.dump();
  const double got = v.get<double>();
  // Full precision (the text reads back to the same double): within a few ulps of a value
  // computed another way (0.25 - 0.1 is not the double nearest 0.15), where %.9g text was 1e-9 off.
  EXPECT_NEAR(got, expected, 1e-15 * std::abs(expected)) << what;
}

LoopSummary known_summary() {
  LoopSummary s;
  s.outcome = LoopStatus::kHalFault;
  s.fault.device = hal::Device::kJoint;
  s.fault.index = 7;
  s.fault.reason = hal::FaultReason::kDriveFault;
  s.fault.time_ns = 1'234'500'000;
  s.fault.detail = 0x3210;
  s.ticks = 1'099'511'627'776ULL;  // 2^40: exact as an integer
  s.time_s = 1.0;
  s.force_error[0].samples = 4;
  s.force_error[0].sum_sq = 36.0;  // RMS 3 N
  s.force_error[0].max_abs = 4.5;
  s.ground_truth = true;
  s.box_start_x_m = 0.1;
  s.box_end_x_m = 0.25;
  s.min_margin_m = 0.0123456789012;
  s.ticks_without_region = 3;
  s.qp_failures = 2;
  s.qp_held_ticks = 4;
  s.estimator_degraded_ticks = 3;
  s.fell = true;
  s.base_height_min_m = 0.61;
  s.foot_slip_max_m = 0.0021;
  s.com_outside_region_ticks = 5;
  s.wall_time_s = 0.5;
  s.overruns = 11;
  s.region_computations = 12;
  s.tick_p50_us = 94.5;
  s.tick_p99_us = std::numeric_limits<double>::quiet_NaN();
  s.tick_max_us = std::numeric_limits<double>::infinity();
  s.qp_iterations_max = 9;
  s.qp_iterations_mean = 1.25;
  s.log_records_dropped = 1;
  s.log_path = "out/we\"ird\\path\n\t\x01.csv";
  return s;
}

TEST(SummaryJson, KnownValuesRoundTrip) {
  LoopConfig c;
  ASSERT_EQ(load_scenario("force-regulation", c.scenario).status, ScenarioFileStatus::kOk);
  c.backend = Backend::kCan;
  c.realtime = true;
  c.com_admittance = false;
  c.region_mode = RegionMode::kInline;
  const LoopSummary s = known_summary();
  const std::string text = summary_json(s, c);
  const json j = parse_strict(text);
  ASSERT_TRUE(j.is_object());
  for (const std::string& k : kRequiredKeys) EXPECT_TRUE(j.contains(k)) << k;

  EXPECT_EQ(j["scenario"], "force-regulation");
  EXPECT_EQ(j["backend"], "can");
  EXPECT_EQ(j["outcome"], "hal_fault");
  EXPECT_EQ(j["realtime"], true);
  EXPECT_EQ(j["com_admittance"], false);
  EXPECT_EQ(j["region_mode"], "inline");
  EXPECT_EQ(j["fell"], true);
  expect_near_rel(j["box_displacement_m"], 0.15, "box_displacement_m");
  expect_near_rel(j["box_start_x_m"], 0.1, "box_start_x_m");
  expect_near_rel(j["box_end_x_m"], 0.25, "box_end_x_m");
  expect_near_rel(j["force_rms_error_N"]["right_hand"], 3.0, "rms right");
  EXPECT_TRUE(j["force_rms_error_N"]["left_hand"].is_null());  // no regulated tick
  expect_near_rel(j["force_max_error_N"]["right_hand"], 4.5, "max right");
  EXPECT_TRUE(j["force_max_error_N"]["left_hand"].is_null());
  EXPECT_EQ(j["force_regulated_ticks"]["right_hand"], 4);
  EXPECT_EQ(j["force_regulated_ticks"]["left_hand"], 0);
  expect_near_rel(j["min_margin_m"], 0.0123456789012, "min_margin_m");
  EXPECT_EQ(j["ticks_without_region"], 3);
  EXPECT_EQ(j["com_outside_region_ticks"], 5);
  expect_near_rel(j["tick_us"]["p50"], 94.5, "p50");
  EXPECT_TRUE(j["tick_us"]["p99"].is_null());  // NaN
  EXPECT_TRUE(j["tick_us"]["max"].is_null());  // infinity
  EXPECT_EQ(j["qp_failures"], 2);
  EXPECT_EQ(j["qp_held_ticks"], 4);
  EXPECT_EQ(j["estimator_degraded_ticks"], 3);
  expect_near_rel(j["qp_iterations"]["mean"], 1.25, "qp mean");
  EXPECT_EQ(j["qp_iterations"]["max"], 9);
  ASSERT_TRUE(j["ticks"].is_number_integer());
  EXPECT_EQ(j["ticks"].get<uint64_t>(), 1'099'511'627'776ULL);
  EXPECT_EQ(j["overruns"], 11);
  expect_near_rel(j["sim_time_s"], 1.0, "sim_time_s");
  expect_near_rel(j["wall_time_s"], 0.5, "wall_time_s");
  expect_near_rel(j["realtime_ratio"], 2.0, "realtime_ratio");
  expect_near_rel(j["base_height_min_m"], 0.61, "base_height_min_m");
  expect_near_rel(j["foot_slip_max_m"], 0.0021, "foot_slip_max_m");
  EXPECT_EQ(j["region_computations"], 12);
  EXPECT_EQ(j["log_path"], "out/we\"ird\\path\n\t\x01.csv");
  EXPECT_EQ(j["log_records_dropped"], 1);

  const json& f = j["fault"];
  ASSERT_TRUE(f.is_object());
  EXPECT_EQ(f["device"], hal::to_string(hal::Device::kJoint));
  EXPECT_EQ(f["index"], 7);
  EXPECT_EQ(f["reason"], hal::to_string(hal::FaultReason::kDriveFault));
  expect_near_rel(f["time_s"], 1.2345, "fault time_s");
  EXPECT_EQ(f["detail"], 0x3210);
}

TEST(SummaryJson, UnmeasuredValuesAreNullAndNoFault) {
  LoopSummary s;  // as before any tick
  const LoopConfig c;
  const json j = parse_strict(summary_json(s, c));
  for (const std::string& k : kRequiredKeys) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["scenario"], "");  // a default LoopConfig has read no scenario file
  EXPECT_EQ(j["backend"], "sim");
  EXPECT_EQ(j["outcome"], "ok");
  EXPECT_EQ(j["fell"], false);
  EXPECT_TRUE(j["fault"].is_null());
  EXPECT_TRUE(j["force_rms_error_N"]["right_hand"].is_null());
  EXPECT_TRUE(j["force_rms_error_N"]["left_hand"].is_null());
  EXPECT_TRUE(j["min_margin_m"].is_null());       // no region ever used
  EXPECT_TRUE(j["base_height_min_m"].is_null());  // no tick
  EXPECT_TRUE(j["realtime_ratio"].is_null());     // no wall time
  EXPECT_EQ(j["ticks"], 0);
  EXPECT_EQ(j["log_path"], "");

  // A completed run has no fault object either.
  s.outcome = LoopStatus::kDone;
  s.min_margin_m = -0.002;  // negative margins are values, not "unmeasured"
  const json k = parse_strict(summary_json(s, c));
  EXPECT_EQ(k["outcome"], "completed");
  EXPECT_TRUE(k["fault"].is_null());
  expect_near_rel(k["min_margin_m"], -0.002, "min_margin_m");
}

TEST(SummaryJson, ExactRoundTripAndExtremes) {
  LoopSummary s;
  s.time_s = 123.456789012345;
  s.wall_time_s = 1e-300;  // a ratio of 1.2e302: still a finite number
  s.ground_truth = true;
  s.foot_slip_max_m = -std::numeric_limits<double>::infinity();
  s.box_end_x_m = 5e-324;  // the smallest denormal
  const json j = parse_strict(summary_json(s, LoopConfig{}));
  expect_near_rel(j["sim_time_s"], 123.456789012345, "sim_time_s");
  expect_near_rel(j["realtime_ratio"], 123.456789012345e300, "realtime_ratio");
  EXPECT_TRUE(j["foot_slip_max_m"].is_null());
  // Bit-exact through the text: values with 17 significant digits.
  LoopSummary e;
  e.min_margin_m = 0.1 + 0.2;  // 0.30000000000000004
  e.time_s = std::nextafter(1.0, 2.0);
  e.qp_iterations_mean = 1.0 / 3.0;
  const json k = parse_strict(summary_json(e, LoopConfig{}));
  EXPECT_EQ(k["min_margin_m"].get<double>(), e.min_margin_m);
  EXPECT_EQ(k["sim_time_s"].get<double>(), e.time_s);
  EXPECT_EQ(k["qp_iterations"]["mean"].get<double>(), e.qp_iterations_mean);
  ASSERT_TRUE(j["box_end_x_m"].is_number());
  EXPECT_GE(j["box_end_x_m"].get<double>(), 0.0);
}

TEST(SummaryJson, OutcomeTokensAreDistinct) {
  std::set<std::string> tokens;
  for (int i = 0; i <= static_cast<int>(LoopStatus::kInterrupted); ++i) {
    const std::string t = outcome_token(static_cast<LoopStatus>(i));
    EXPECT_NE(t, "unknown") << i;
    EXPECT_EQ(t.find(' '), std::string::npos) << t;
    tokens.insert(t);
  }
  EXPECT_EQ(tokens.size(), static_cast<std::size_t>(LoopStatus::kInterrupted) + 1);
  EXPECT_STREQ(outcome_token(LoopStatus::kDone), "completed");
  EXPECT_STREQ(outcome_token(LoopStatus::kInterrupted), "interrupted");
}

TEST(SummaryJson, WritesTheFile) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("summary_json_" + std::to_string(::getpid()) + ".json");
  const LoopSummary s = known_summary();
  ASSERT_TRUE(write_summary_json(path.string(), s, LoopConfig{}));
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  EXPECT_EQ(buf.str(), summary_json(s, LoopConfig{}));
  EXPECT_EQ(parse_strict(buf.str())["outcome"], "hal_fault");
  std::filesystem::remove(path);
  // A directory that does not exist: false, no crash.
  EXPECT_FALSE(write_summary_json("/nonexistent-dir/s.json", s, LoopConfig{}));
}

// The CAN backend: the simulator is another process, so what only it knows is null here (the
// emulator's summary has it), never a made-up 0.
TEST(SummaryJson, WithoutGroundTruthTheBoxAndSlipAreNull) {
  LoopSummary s;
  s.ground_truth = false;
  s.box_start_x_m = 0.55;
  s.box_end_x_m = 0.70;
  s.foot_slip_max_m = 0.001;
  s.fell = false;
  LoopConfig c;
  c.backend = Backend::kCan;
  const json j = parse_strict(summary_json(s, c));
  EXPECT_EQ(j["ground_truth"], "none");
  EXPECT_EQ(j["backend"], "can");
  EXPECT_TRUE(j["box_displacement_m"].is_null());
  EXPECT_TRUE(j["box_start_x_m"].is_null());
  EXPECT_TRUE(j["box_end_x_m"].is_null());
  EXPECT_TRUE(j["foot_slip_max_m"].is_null());
  EXPECT_EQ(j["fell"], false);
  s.ground_truth = true;
  const json k = parse_strict(summary_json(s, c));
  EXPECT_EQ(k["ground_truth"], "simulator");
  expect_near_rel(k["box_displacement_m"], 0.15, "box_displacement_m");
}

}  // namespace
}  // namespace firmware
