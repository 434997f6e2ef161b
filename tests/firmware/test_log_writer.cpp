// LogWriter: records and region snapshots written through the writer thread are read back by an
// independent CSV parser (test_log_csv.hpp: string splitting + strtod) and compared field by
// field with what was pushed, by column name from a hand-written column list. 17 digits must
// round-trip exactly; 9 digits within the decimal rounding bound 5e-9 |x|.
#include <gtest/gtest.h>
#include <unistd.h>

#include <alloc_counter.hpp>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "firmware/log_writer.hpp"
#include "test_log_csv.hpp"

namespace {

using firmware::LogRecord;
using firmware::RegionSnapshot;
using firmware::test::Csv;
using firmware::test::parse_double;
using firmware::test::parse_u64;
using firmware::test::read_csv;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("firmware_log_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Removes a test's directory unless the test failed (then it is kept for inspection).
void remove_if_passed(const std::string& dir) {
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

// The columns the log must have, in order, each with how to read it from a record. Written
// from the LogRecord definition, not from the writer.
struct Column {
  std::string name;
  std::function<double(const LogRecord&)> real;     // set for double columns
  std::function<uint64_t(const LogRecord&)> whole;  // set for integer columns
};

std::vector<Column> expected_columns() {
  std::vector<Column> c;
  auto d = [&](std::string n, std::function<double(const LogRecord&)> f) {
    c.push_back({std::move(n), std::move(f), nullptr});
  };
  auto u = [&](std::string n, std::function<uint64_t(const LogRecord&)> f) {
    c.push_back({std::move(n), nullptr, std::move(f)});
  };
  u("tick", [](const LogRecord& r) { return r.tick; });
  d("time_s", [](const LogRecord& r) { return r.time_s; });
  u("phase", [](const LogRecord& r) { return r.phase; });
  u("fsm_state", [](const LogRecord& r) { return r.fsm_state; });
  const char* slots[] = {"rf", "lf", "rh", "lh"};
  for (int k = 0; k < 4; ++k) {
    const std::string p = slots[k];
    u(p + "_active", [k](const LogRecord& r) { return r.contacts[k].active; });
    d(p + "_target_fn_N", [k](const LogRecord& r) { return r.contacts[k].target_normal_force_N; });
    d(p + "_meas_fn_N", [k](const LogRecord& r) { return r.contacts[k].measured_normal_force_N; });
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a) {
      d(p + "_meas_f" + axes[a] + "_N",
        [k, a](const LogRecord& r) { return r.contacts[k].measured_force_N[a]; });
    }
    for (int a = 0; a < 3; ++a) {
      d(p + "_qp_f" + axes[a] + "_N",
        [k, a](const LogRecord& r) { return r.contacts[k].qp_force_N[a]; });
    }
    for (int a = 0; a < 3; ++a) {
      d(p + "_" + axes[a] + "_m",
        [k, a](const LogRecord& r) { return r.contacts[k].position_m[a]; });
    }
  }
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    d(std::string("com_") + axes[a] + "_m", [a](const LogRecord& r) { return r.com_m[a]; });
  }
  for (int a = 0; a < 3; ++a) {
    d(std::string("com_cmd_") + axes[a] + "_m",
      [a](const LogRecord& r) { return r.command_com_m[a]; });
  }
  for (int a = 0; a < 3; ++a) {
    d(std::string("com_v") + axes[a] + "_mps",
      [a](const LogRecord& r) { return r.com_velocity_mps[a]; });
  }
  for (int a = 0; a < 3; ++a) {
    d(std::string("com_target_v") + axes[a] + "_mps",
      [a](const LogRecord& r) { return r.com_target_velocity_mps[a]; });
  }
  u("region_faces", [](const LogRecord& r) { return r.region_faces; });
  u("region_vertices", [](const LogRecord& r) { return r.region_vertices; });
  u("region_seq", [](const LogRecord& r) { return r.region_sequence; });
  d("region_margin_m", [](const LogRecord& r) { return r.region_margin_m; });
  u("qp_status", [](const LogRecord& r) { return r.qp_status; });
  u("qp_iterations", [](const LogRecord& r) { return r.qp_iterations; });
  u("qp_active_set", [](const LogRecord& r) { return r.qp_active_set; });
  u("controller_status", [](const LogRecord& r) { return r.controller_status; });
  u("estimator_status", [](const LogRecord& r) { return r.estimator_status; });
  d("t_estimate_us", [](const LogRecord& r) { return r.estimate_us; });
  d("t_region_us", [](const LogRecord& r) { return r.region_us; });
  d("t_qp_us", [](const LogRecord& r) { return r.qp_us; });
  d("t_total_us", [](const LogRecord& r) { return r.total_us; });
  u("overrun", [](const LogRecord& r) { return r.overrun; });
  u("detected_fault", [](const LogRecord& r) { return r.detected_fault; });
  d("box_x_m", [](const LogRecord& r) { return r.box_x_m; });
  d("base_error_m", [](const LogRecord& r) { return r.base_position_error_m; });
  d("base_z_m", [](const LogRecord& r) { return r.base_height_m; });
  d("foot_slip_m", [](const LogRecord& r) { return r.foot_slip_m; });
  return c;
}

// Doubles over many magnitudes and signs, with the awkward ones mixed in.
double random_double(std::mt19937_64& rng) {
  static const double kSpecial[] = {0.0,
                                    -0.0,
                                    1.0,
                                    0.1,
                                    1.0 / 3.0,
                                    0.005,
                                    1e-300,
                                    5e-324,
                                    1.7976931348623157e308,
                                    2.2250738585072014e-308,
                                    kNaN,
                                    kInf,
                                    -kInf};
  std::uniform_int_distribution<int> pick(0, 39);
  const int p = pick(rng);
  if (p < 13) return kSpecial[p];
  std::uniform_real_distribution<double> mantissa(1.0, 10.0), exponent(-9.0, 7.0);
  const double v = mantissa(rng) * std::pow(10.0, std::floor(exponent(rng)));
  return (rng() & 1) != 0 ? v : -v;
}

LogRecord random_record(std::mt19937_64& rng, uint64_t tick) {
  LogRecord r;
  firmware::reset(r);
  r.tick = tick;
  r.time_s = 0.005 * static_cast<double>(tick);
  r.phase = static_cast<uint8_t>(rng() % 7);
  r.fsm_state = static_cast<uint8_t>(rng() % 256);
  for (auto& c : r.contacts) {
    c.active = static_cast<uint8_t>(rng() % 2);
    c.target_normal_force_N = random_double(rng);
    c.measured_normal_force_N = random_double(rng);
    for (double& v : c.measured_force_N) v = random_double(rng);
    for (double& v : c.qp_force_N) v = random_double(rng);
  }
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 3; ++a) r.contacts[k].position_m[a] = random_double(rng);
  for (int a = 0; a < 3; ++a) {
    r.command_com_m[a] = random_double(rng);
    r.com_m[a] = random_double(rng);
    r.com_velocity_mps[a] = random_double(rng);
    r.com_target_velocity_mps[a] = random_double(rng);
  }
  r.region_faces = static_cast<uint16_t>(rng());
  r.region_vertices = static_cast<uint16_t>(rng());
  r.region_sequence = static_cast<uint32_t>(rng());
  r.region_margin_m = random_double(rng);
  r.qp_status = static_cast<uint8_t>(rng());
  r.qp_iterations = static_cast<uint16_t>(rng());
  r.qp_active_set = static_cast<uint16_t>(rng());
  r.controller_status = static_cast<uint8_t>(rng());
  r.estimator_status = static_cast<uint8_t>(rng());
  r.estimate_us = random_double(rng);
  r.region_us = random_double(rng);
  r.qp_us = random_double(rng);
  r.total_us = random_double(rng);
  r.overrun = static_cast<uint8_t>(rng() % 2);
  if (rng() % 4 != 0) r.box_x_m = random_double(rng);  // else stays NaN (no ground truth)
  if (rng() % 4 != 0) r.base_position_error_m = random_double(rng);
  if (rng() % 4 != 0) r.base_height_m = random_double(rng);
  if (rng() % 4 != 0) r.foot_slip_m = random_double(rng);
  r.detected_fault = static_cast<uint8_t>(rng() % 13);
  return r;
}

// |parsed - x| within what `digits` significant decimal digits can represent.
bool within_printed_precision(double x, double parsed, int digits) {
  if (std::isnan(x)) return std::isnan(parsed);
  if (std::isinf(x)) return parsed == x;
  if (digits >= 17) return parsed == x && std::signbit(parsed) == std::signbit(x);
  const double bound =
      0.5 * std::pow(10.0, 1 - digits) * std::fabs(x) + std::numeric_limits<double>::denorm_min();
  return std::fabs(parsed - x) <= bound;
}

const std::string_view kPhases[] = {"idle", "rh approach", "rh, ramp", "push box"};
const std::string_view kStates[] = {"standing", "adding", "holding"};
const std::string_view kLabels[] = {"contact added", "ramp", "contact removed"};

firmware::LogHeader test_header() {
  firmware::LogHeader h;
  h.scenario = "unit-test";
  h.backend = "none";
  h.period_s = 0.005;
  h.phase_names = kPhases;
  h.fsm_state_names = kStates;
  h.snapshot_labels = kLabels;
  return h;
}

// Writes `records` through a LogWriter with `digits` and checks every field read back.
void round_trip(int digits, int count, uint64_t seed) {
  const std::string dir = temp_dir("rt" + std::to_string(digits));
  const std::string path = dir + "/log.csv";
  std::mt19937_64 rng(seed);
  std::vector<LogRecord> records;
  for (int k = 0; k < count; ++k) records.push_back(random_record(rng, static_cast<uint64_t>(k)));

  firmware::LogWriter writer;
  firmware::LogWriterConfig config;
  config.double_digits = digits;
  ASSERT_EQ(writer.start(path, test_header(), config), firmware::LogStatus::kOk);
  EXPECT_TRUE(writer.running());
  for (const LogRecord& r : records) {
    // Wait for room rather than drop: this test is about content, not back-pressure.
    while (!writer.push(r)) std::this_thread::yield();
  }
  ASSERT_EQ(writer.stop(), firmware::LogStatus::kOk);
  const firmware::LogStats stats = writer.stats();
  EXPECT_EQ(stats.records_written, static_cast<uint64_t>(count));

  const Csv csv = read_csv(path);
  ASSERT_TRUE(csv.ok);
  const auto columns = expected_columns();
  // The header names every column, exactly those, in the documented order, no duplicates.
  ASSERT_EQ(csv.columns.size(), columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) EXPECT_EQ(csv.columns[k], columns[k].name);
  EXPECT_EQ(std::set<std::string>(csv.columns.begin(), csv.columns.end()).size(),
            csv.columns.size());
  EXPECT_EQ(csv.meta.at("scenario"), "unit-test");
  EXPECT_EQ(csv.meta.at("phases"), "idle;rh approach;rh_ ramp;push box");
  EXPECT_EQ(csv.meta.at("fsm_states"), "standing;adding;holding");
  EXPECT_EQ(csv.meta.at("records_written"), std::to_string(count));
  EXPECT_EQ(csv.meta.at("records_dropped"), std::to_string(stats.records_dropped));
  double period = 0;
  ASSERT_TRUE(parse_double(csv.meta.at("period_s"), period));
  EXPECT_EQ(period, 0.005);

  ASSERT_EQ(csv.rows.size(), records.size());
  int mismatches = 0;
  for (std::size_t row = 0; row < records.size(); ++row) {
    ASSERT_EQ(csv.rows[row].size(), columns.size()) << "row " << row;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::string& field = csv.rows[row][k];
      if (columns[k].whole) {
        unsigned long long v = 0;
        const bool ok = parse_u64(field, v) && v == columns[k].whole(records[row]);
        if (!ok && mismatches++ < 10) {
          ADD_FAILURE() << "row " << row << " " << columns[k].name << ": '" << field << "'";
        }
      } else {
        double v = 0;
        const double x = columns[k].real(records[row]);
        const bool ok = parse_double(field, v) && within_printed_precision(x, v, digits);
        if (!ok && mismatches++ < 10) {
          ADD_FAILURE() << "row " << row << " " << columns[k].name << ": '" << field << "' for "
                        << x;
        }
        // '.' decimal point, no thousands separators, no spaces.
        EXPECT_EQ(field.find_first_of(" ;"), std::string::npos);
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  remove_if_passed(dir);
}

TEST(LogWriter, RoundTripsEveryFieldExactlyAt17Digits) { round_trip(17, 3000, 7); }

TEST(LogWriter, RoundTripsEveryFieldWithinPrintedPrecisionAt9Digits) { round_trip(9, 3000, 8); }

TEST(LogWriter, FullRingDropsAreCountedAndTheRestIsWrittenInOrder) {
  const std::string dir = temp_dir("drops");
  const std::string path = dir + "/log.csv";
  firmware::LogWriter writer;
  firmware::LogWriterConfig config;
  config.idle_sleep_us = 300000;  // a lazy writer: the ring fills
  ASSERT_EQ(writer.start(path, test_header(), config), firmware::LogStatus::kOk);
  constexpr uint64_t kCount = 3 * firmware::kLogRingCapacity;
  std::vector<uint64_t> accepted;
  uint64_t rejected = 0;
  LogRecord r;
  firmware::reset(r);
  for (uint64_t k = 0; k < kCount; ++k) {
    r.tick = k;
    if (writer.push(r)) {
      accepted.push_back(k);
    } else {
      ++rejected;
    }
  }
  ASSERT_EQ(writer.stop(), firmware::LogStatus::kOk);
  const firmware::LogStats stats = writer.stats();
  EXPECT_GT(rejected, 0u);
  EXPECT_EQ(stats.records_dropped, rejected);
  EXPECT_EQ(stats.records_written, accepted.size());
  const Csv csv = read_csv(path);
  ASSERT_TRUE(csv.ok);
  EXPECT_EQ(csv.meta.at("records_dropped"), std::to_string(rejected));
  ASSERT_EQ(csv.rows.size(), accepted.size());
  for (std::size_t k = 0; k < accepted.size(); ++k) {
    ASSERT_EQ(csv.rows[k][0], std::to_string(accepted[k])) << k;
  }
  EXPECT_FALSE(writer.push(r));  // stopped: rejected, not counted as a drop
  EXPECT_EQ(writer.stats().records_dropped, rejected);
  remove_if_passed(dir);
}

// LogFormat::kPlotJuggler: no "#" line in either file, one header line with the documented
// columns, the enum columns as the header's names (a comma in a name replaced, as in the
// annotated metadata), the number where there is no name.
TEST(LogWriter, PlotJugglerFormatHasOneHeaderLineAndEnumNames) {
  const std::string dir = temp_dir("plotjuggler");
  const std::string path = dir + "/log.csv";
  const std::string_view qp_names[] = {"optimal", "infeasible"};
  firmware::LogHeader header = test_header();
  header.qp_status_names = qp_names;
  firmware::LogWriter writer;
  firmware::LogWriterConfig config;
  config.format = firmware::LogFormat::kPlotJuggler;
  ASSERT_EQ(writer.start(path, header, config), firmware::LogStatus::kOk);
  std::mt19937_64 rng(11);
  std::vector<LogRecord> records;
  for (int k = 0; k < 50; ++k) {
    LogRecord r = random_record(rng, static_cast<uint64_t>(k));
    r.phase = static_cast<uint8_t>(k % 5);      // 4: no name
    r.fsm_state = static_cast<uint8_t>(k % 3);  // all named
    r.qp_status = static_cast<uint8_t>(k % 3);  // 2: no name
    r.controller_status = 1;                    // no names given at all
    records.push_back(r);
    while (!writer.push(r)) std::this_thread::yield();
  }
  RegionSnapshot snap;
  firmware::reset(snap);
  snap.label = 1;
  snap.vertex_count = 2;
  ASSERT_TRUE(writer.push_snapshot(snap));
  ASSERT_EQ(writer.stop(), firmware::LogStatus::kOk);

  const auto lines_of = [](const std::string& file) {
    std::vector<std::string> lines;
    std::FILE* f = std::fopen(file.c_str(), "r");
    EXPECT_NE(f, nullptr) << file;
    if (f == nullptr) return lines;
    std::string line;
    for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) {
      if (c == '\n') {
        lines.push_back(line);
        line.clear();
      } else {
        line.push_back(static_cast<char>(c));
      }
    }
    EXPECT_TRUE(line.empty()) << "last line without a newline";
    std::fclose(f);
    return lines;
  };
  const auto split = [](const std::string& line) {
    std::vector<std::string> fields(1);
    for (const char c : line) {
      if (c == ',') {
        fields.emplace_back();
      } else {
        fields.back().push_back(c);
      }
    }
    return fields;
  };
  const std::vector<std::string> lines = lines_of(path);
  ASSERT_EQ(lines.size(), records.size() + 1);
  for (const std::string& line : lines) EXPECT_NE(line.rfind('#', 0), 0u) << line;
  const auto columns = expected_columns();
  const std::vector<std::string> head = split(lines[0]);
  ASSERT_EQ(head.size(), columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) EXPECT_EQ(head[k], columns[k].name);
  const auto col = [&](const char* name) {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const char* phase_text[] = {"idle", "rh approach", "rh_ ramp", "push box", "4"};
  const char* state_text[] = {"standing", "adding", "holding"};
  const char* qp_text[] = {"optimal", "infeasible", "2"};
  for (std::size_t row = 0; row < records.size(); ++row) {
    const std::vector<std::string> f = split(lines[row + 1]);
    ASSERT_EQ(f.size(), columns.size()) << "row " << row;
    EXPECT_EQ(f[col("tick")], std::to_string(row));
    EXPECT_EQ(f[col("phase")], phase_text[row % 5]) << row;
    EXPECT_EQ(f[col("fsm_state")], state_text[row % 3]) << row;
    EXPECT_EQ(f[col("qp_status")], qp_text[row % 3]) << row;
    EXPECT_EQ(f[col("controller_status")], "1") << row;
  }
  // The snapshots' file: the same, its label as a name.
  const std::vector<std::string> snap_lines = lines_of(firmware::snapshot_path_for(path));
  ASSERT_EQ(snap_lines.size(), 3u);  // header + one line per vertex
  for (const std::string& line : snap_lines) EXPECT_NE(line.rfind('#', 0), 0u) << line;
  EXPECT_EQ(split(snap_lines[0])[3], "label");
  EXPECT_EQ(split(snap_lines[1])[3], "ramp");
  remove_if_passed(dir);
}

TEST(LogWriter, PushAndFormattingDoNotAllocate) {
  const std::string dir = temp_dir("alloc");
  const std::string path = dir + "/log.csv";
  firmware::LogWriter writer;
  ASSERT_EQ(writer.start(path, test_header()), firmware::LogStatus::kOk);
  std::mt19937_64 rng(3);
  const LogRecord rec = random_record(rng, 1);
  RegionSnapshot snap;
  firmware::reset(snap);
  snap.vertex_count = 3;
  char line[firmware::kMaxLogLineChars];
  std::size_t total = 0;
  firmware::LogEnumNames names;
  names.phase = kPhases;
  names.fsm_state = kStates;
  balance::test::AllocationGuard guard;
  for (int k = 0; k < 2000; ++k) {
    (void)writer.push(rec);
    if (k % 100 == 0) (void)writer.push_snapshot(snap);
    total += firmware::format_log_record(rec, 17, line, sizeof(line));
    total += firmware::format_snapshot_vertex(snap, 0, 0, 17, line, sizeof(line));
    total += firmware::format_log_record(rec, 9, &names, line, sizeof(line));  // plotjuggler
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_GT(total, 0u);
  EXPECT_EQ(writer.stop(), firmware::LogStatus::kOk);
  remove_if_passed(dir);
}

TEST(LogWriter, FormattingReportsATooSmallBuffer) {
  LogRecord r;
  firmware::reset(r);
  char small[32];
  EXPECT_EQ(firmware::format_log_record(r, 9, small, sizeof(small)), 0u);
  EXPECT_EQ(firmware::format_log_header(small, sizeof(small)), 0u);
  char big[firmware::kMaxLogLineChars];
  // Worst case: every double at 17 digits with sign and exponent still fits the line buffer.
  for (auto& c : r.contacts) {
    c.target_normal_force_N = c.measured_normal_force_N = -1.2345678901234567e-300;
    for (int a = 0; a < 3; ++a) c.measured_force_N[a] = c.qp_force_N[a] = -1.2345678901234567e-300;
  }
  EXPECT_GT(firmware::format_log_record(r, 17, big, sizeof(big)), 0u);
}

TEST(LogWriter, StartStopErrors) {
  firmware::LogWriter writer;
  LogRecord r;
  firmware::reset(r);
  EXPECT_FALSE(writer.push(r));  // not started
  EXPECT_EQ(writer.stop(), firmware::LogStatus::kNotStarted);
  firmware::LogWriterConfig bad;
  bad.double_digits = 0;
  const std::string dir = temp_dir("errors");
  EXPECT_EQ(writer.start(dir + "/log.csv", test_header(), bad), firmware::LogStatus::kBadConfig);
  EXPECT_EQ(writer.start(dir + "/no/such/dir/log.csv", test_header()),
            firmware::LogStatus::kOpenFailed);
  EXPECT_EQ(writer.start(dir + "/log.csv", test_header()), firmware::LogStatus::kOk);
  EXPECT_EQ(writer.start(dir + "/log2.csv", test_header()), firmware::LogStatus::kAlreadyStarted);
  EXPECT_TRUE(writer.push(r));
  EXPECT_EQ(writer.stop(), firmware::LogStatus::kOk);
  EXPECT_EQ(writer.stop(), firmware::LogStatus::kNotStarted);
  // Restartable: a second run writes a fresh file.
  EXPECT_EQ(writer.start(dir + "/log3.csv", test_header()), firmware::LogStatus::kOk);
  EXPECT_EQ(writer.stop(), firmware::LogStatus::kOk);
  EXPECT_EQ(read_csv(dir + "/log3.csv").rows.size(), 0u);
  EXPECT_EQ(read_csv(dir + "/log.csv").rows.size(), 1u);
  remove_if_passed(dir);
}

TEST(LogWriter, SnapshotPathSitsNextToTheLog) {
  EXPECT_EQ(firmware::snapshot_path_for("out/log.csv"), "out/log.regions.csv");
  EXPECT_EQ(firmware::snapshot_path_for("/tmp/run7"), "/tmp/run7.regions.csv");
}

TEST(LogWriter, SnapshotsRoundTripOneLinePerVertex) {
  const std::string dir = temp_dir("snap");
  const std::string path = dir + "/log.csv";
  std::mt19937_64 rng(11);
  std::vector<RegionSnapshot> snaps(40);
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    RegionSnapshot& s = snaps[k];
    firmware::reset(s);
    s.tick = 1000 + 37 * k;
    s.time_s = 0.005 * static_cast<double>(s.tick);
    s.label = static_cast<uint8_t>(k % 3);
    s.region_sequence = static_cast<uint32_t>(rng());
    const int count = k == 0 ? 0 : k == 1 ? 1 : k == 2 ? 256 : static_cast<int>(rng() % 257);
    s.vertex_count = static_cast<uint16_t>(count);
    for (int a = 0; a < 3; ++a) s.com_m[a] = random_double(rng);
    for (auto& b : s.force_bounds_N) {
      b[0] = random_double(rng);
      b[1] = random_double(rng);
    }
    for (int v = 0; v < count; ++v) {
      s.vertices_xy_m[v][0] = random_double(rng);
      s.vertices_xy_m[v][1] = random_double(rng);
    }
  }
  firmware::LogWriter writer;
  firmware::LogWriterConfig config;
  config.double_digits = 17;
  ASSERT_EQ(writer.start(path, test_header(), config), firmware::LogStatus::kOk);
  EXPECT_EQ(writer.snapshot_path(), dir + "/log.regions.csv");
  for (const auto& s : snaps) {
    while (!writer.push_snapshot(s)) std::this_thread::yield();
  }
  ASSERT_EQ(writer.stop(), firmware::LogStatus::kOk);
  EXPECT_EQ(writer.stats().snapshots_written, snaps.size());

  const Csv csv = read_csv(dir + "/log.regions.csv");
  ASSERT_TRUE(csv.ok);
  const std::vector<std::string> expected = {
      "snapshot",  "tick",      "time_s",    "label",     "region_seq", "vertex_count", "com_x_m",
      "com_y_m",   "com_z_m",   "rf_fmin_N", "rf_fmax_N", "lf_fmin_N",  "lf_fmax_N",    "rh_fmin_N",
      "rh_fmax_N", "lh_fmin_N", "lh_fmax_N", "vertex",    "x_m",        "y_m"};
  ASSERT_EQ(csv.columns, expected);
  EXPECT_EQ(csv.meta.at("snapshot_labels"), "contact added;ramp;contact removed");
  EXPECT_EQ(csv.meta.at("snapshots_written"), std::to_string(snaps.size()));

  std::size_t row = 0;
  int bad = 0;
  auto num = [&](int col) {
    double v = 0;
    if (!parse_double(csv.rows[row][col], v)) ++bad;
    return v;
  };
  auto same = [&](double x, double y) {
    if (!within_printed_precision(x, y, 17)) ++bad;
  };
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const RegionSnapshot& s = snaps[k];
    const int lines = s.vertex_count > 0 ? s.vertex_count : 1;
    for (int v = 0; v < lines; ++v, ++row) {
      ASSERT_LT(row, csv.rows.size());
      ASSERT_EQ(csv.rows[row].size(), expected.size());
      EXPECT_EQ(csv.rows[row][0], std::to_string(k));
      EXPECT_EQ(csv.rows[row][1], std::to_string(s.tick));
      same(s.time_s, num(2));
      EXPECT_EQ(csv.rows[row][3], std::to_string(s.label));
      EXPECT_EQ(csv.rows[row][4], std::to_string(s.region_sequence));
      EXPECT_EQ(csv.rows[row][5], std::to_string(s.vertex_count));
      for (int a = 0; a < 3; ++a) same(s.com_m[a], num(6 + a));
      for (int b = 0; b < 4; ++b) {
        same(s.force_bounds_N[b][0], num(9 + 2 * b));
        same(s.force_bounds_N[b][1], num(10 + 2 * b));
      }
      if (s.vertex_count == 0) {
        EXPECT_EQ(csv.rows[row][17], "-1");
        EXPECT_TRUE(std::isnan(num(18)) && std::isnan(num(19)));
      } else {
        EXPECT_EQ(csv.rows[row][17], std::to_string(v));
        same(s.vertices_xy_m[v][0], num(18));
        same(s.vertices_xy_m[v][1], num(19));
      }
    }
  }
  EXPECT_EQ(row, csv.rows.size());
  EXPECT_EQ(bad, 0);
  remove_if_passed(dir);
}

}  // namespace
