// scripts/plot-log.py on a synthetic log written by LogWriter (a right-hand force regulation
// like the paper's first experiment, with region snapshots during the ramp): the script exits
// with status 0 and writes every promised PNG (valid PNG signature, non-trivial size). Skipped
// when python3 or matplotlib is not importable. Also: without matplotlib the script fails with
// a clear message instead of a traceback.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "firmware/log_writer.hpp"

namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / ("firmware_plot_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

const std::string kScript = std::string(BALANCE_SOURCE_DIR) + "/scripts/plot-log.py";

// The first interpreter that can import matplotlib: $BALANCE_PYTHON, then python3 on PATH
// (may be a pyenv or venv one without it), then Debian's. Empty if none.
std::string python_with_matplotlib() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("BALANCE_PYTHON"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  for (const std::string& py : candidates) {
    const std::string cmd = "'" + py + "' -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return {};
}

// Right-hand target: ramp to 50 N, cosine down to 17 N and back, ramp to 0 (paper, Sec. V-A).
double rh_target_N(double t) {
  if (t < 2.0) return 0.0;
  if (t < 5.0) return 50.0 * (t - 2.0) / 3.0;
  if (t < 11.0) return 33.5 + 16.5 * std::cos(2.0 * std::numbers::pi * (t - 5.0) / 6.0);
  if (t < 14.0) return 50.0 * (14.0 - t) / 3.0;
  return 0.0;
}

void write_synthetic_log(const std::string& path) {
  static const std::string_view phases[] = {"stand", "rh ramp up", "rh cosine", "rh ramp down",
                                            "stand"};
  static const std::string_view states[] = {"idle", "regulate"};
  static const std::string_view labels[] = {"contact added", "ramp", "contact removed"};
  firmware::LogHeader header;
  header.scenario = "synthetic-rh-regulation";
  header.backend = "test";
  header.phase_names = phases;
  header.fsm_state_names = states;
  header.snapshot_labels = labels;
  firmware::LogWriter writer;
  ASSERT_EQ(writer.start(path, header), firmware::LogStatus::kOk);

  firmware::LogRecord r;
  firmware::SnapshotScheduler scheduler;
  double measured = 0.0, com_x = 0.0, com_y = 0.0;
  bool was_active = false;
  const int ticks = 3200;  // 16 s
  for (int k = 0; k < ticks; ++k) {
    const double t = 0.005 * k;
    firmware::reset(r);
    r.tick = static_cast<uint64_t>(k);
    r.time_s = t;
    r.phase = static_cast<uint8_t>(t < 2 ? 0 : t < 5 ? 1 : t < 11 ? 2 : t < 14 ? 3 : 4);
    r.fsm_state = static_cast<uint8_t>(t >= 2 && t < 14);
    const double target = rh_target_N(t);
    const bool active = t >= 2.0 && t < 14.0;
    measured += 0.05 * (target - measured);  // first-order force response
    // Admittance: the CoM moves toward the hand when the target exceeds the measurement.
    const double v_target_x = active ? 2e-4 * (target - measured) * 20.0 : 0.0;
    const double v_target_y = -0.75 * v_target_x;
    com_x += 0.005 * v_target_x;
    com_y += 0.005 * v_target_y;
    for (auto& c : r.contacts) c.active = 0;
    r.contacts[0].active = r.contacts[1].active = 1;
    r.contacts[0].measured_normal_force_N = r.contacts[1].measured_normal_force_N =
        0.5 * (9.81 * 40.0 - measured);
    r.contacts[2].active = static_cast<uint8_t>(active);
    r.contacts[2].target_normal_force_N = target;
    r.contacts[2].measured_normal_force_N = measured;
    r.contacts[2].measured_force_N[2] = measured;
    r.contacts[2].qp_force_N[2] = target;
    r.com_m[0] = com_x;
    r.com_m[1] = com_y;
    r.com_m[2] = 0.78;
    r.com_velocity_mps[0] = v_target_x + 1e-4 * std::sin(40.0 * t);
    r.com_velocity_mps[1] = v_target_y;
    r.com_target_velocity_mps[0] = v_target_x;
    r.com_target_velocity_mps[1] = v_target_y;
    r.region_faces = static_cast<uint16_t>(active ? 12 : 6);
    r.region_vertices = static_cast<uint16_t>(active ? 12 : 6);
    r.region_sequence = static_cast<uint32_t>(k / 20);
    r.region_margin_m = 0.05 + (active ? 0.1 * target / 50.0 : 0.0) - std::fabs(com_x);
    r.qp_iterations = static_cast<uint16_t>(8 + (k % 5));
    r.qp_active_set = static_cast<uint16_t>(20 + (k % 3));
    r.estimate_us = 60.0;
    r.region_us = 15.0;
    r.qp_us = 900.0 + 50.0 * std::sin(t);
    r.total_us = r.estimate_us + r.region_us + r.qp_us + 30.0;
    r.overrun = static_cast<uint8_t>(k == 1500);
    r.box_x_m = 0.4 + 0.001 * t;
    r.base_position_error_m = 1e-3 * std::fabs(std::sin(t));
    while (!writer.push(r)) std::this_thread::yield();

    const bool ramping = (t >= 2.0 && t < 5.0) || (t >= 11.0 && t < 14.0);
    if (scheduler.due(r.tick, active != was_active, ramping)) {
      firmware::RegionSnapshot s;
      firmware::reset(s);
      s.tick = r.tick;
      s.time_s = t;
      s.label = static_cast<uint8_t>(active != was_active ? (active ? 0 : 2) : 1);
      s.region_sequence = r.region_sequence;
      s.com_m[0] = com_x;
      s.com_m[1] = com_y;
      s.com_m[2] = 0.78;
      s.force_bounds_N[2][0] = active ? 0.5 * target : 0.0;
      s.force_bounds_N[2][1] = active ? 1.5 * target : 0.0;
      // Feet region grown toward the hand (x+, y-) as its force bound rises.
      const double grow = active ? 0.3 * target / 50.0 : 0.0;
      const int n = 40;
      double pts[n][2];
      for (int v = 0; v < n; ++v) {
        const double a = 2.0 * std::numbers::pi * v / n;
        pts[v][0] = 0.08 * std::cos(a) + (std::cos(a) > 0 ? grow * std::cos(a) : 0.0);
        pts[v][1] = 0.12 * std::sin(a) - (std::sin(a) < 0 ? grow * 0.5 * -std::sin(a) : 0.0);
      }
      struct View {
        const double (*p)[2];
        int n;
        [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(n); }
        const double* operator[](long i) const { return p[i]; }
      };
      (void)firmware::set_polygon(s, View{pts, n});
      while (!writer.push_snapshot(s)) std::this_thread::yield();
    }
    was_active = active;
  }
  ASSERT_EQ(writer.stop(), firmware::LogStatus::kOk);
  EXPECT_GT(writer.stats().snapshots_written, 5u);
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && sig[0] == '\x89' && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G';
}

TEST(PlotLog, WritesEveryFigureForASyntheticLog) {
  const std::string python = python_with_matplotlib();
  if (python.empty()) {
    GTEST_SKIP() << "no python3 that can import matplotlib (apt-get install "
                    "python3-matplotlib, or set BALANCE_PYTHON)";
  }
  const std::string dir = temp_dir("figs");
  const std::string log = dir + "/log.csv";
  write_synthetic_log(log);
  ASSERT_TRUE(fs::exists(dir + "/log.regions.csv"));
  const std::string out = dir + "/png";
  const std::string cmd = "'" + python + "' '" + kScript + "' '" + log + "' --out '" + out +
                          "' > '" + dir + "/stdout.txt' 2> '" + dir + "/stderr.txt'";
  const int status = std::system(cmd.c_str());
  std::ifstream err(dir + "/stderr.txt");
  const std::string err_text((std::istreambuf_iterator<char>(err)),
                             std::istreambuf_iterator<char>());
  ASSERT_EQ(status, 0) << err_text;
  for (const char* name :
       {"force_tracking.png", "com_trajectory.png", "com_velocity.png", "margin_qp_timing.png",
        "region_evolution.png", "region_snapshots.png", "box_estimate.png"}) {
    const std::string png = out + "/" + name;
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 5000u) << png;  // a real figure, not an empty canvas
    EXPECT_TRUE(is_png(png)) << png;
  }
  if (!HasFailure()) fs::remove_all(dir);  // kept for inspection when something failed
}

TEST(PlotLog, MissingMatplotlibGivesAClearMessage) {
  if (std::system("python3 -c 'pass' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  // A fake matplotlib package that fails to import shadows the real one.
  const std::string dir = temp_dir("nompl");
  fs::create_directories(dir + "/fake/matplotlib");
  std::ofstream(dir + "/fake/matplotlib/__init__.py") << "raise ImportError('hidden by test')\n";
  std::ofstream(dir + "/log.csv") << "tick,time_s\n0,0\n";
  const std::string cmd = "PYTHONPATH='" + dir + "/fake' python3 '" + kScript + "' '" + dir +
                          "/log.csv' --out '" + dir + "/png' > /dev/null 2> '" + dir +
                          "/stderr.txt'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream err(dir + "/stderr.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("matplotlib is missing"), std::string::npos) << text;
  EXPECT_EQ(text.find("Traceback"), std::string::npos) << text;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
