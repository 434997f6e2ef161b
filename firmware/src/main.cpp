// hrp4-controller: runs one of the paper's experiments (section V) on the ODE simulation
// through the HAL, at 5 ms, and prints a one-screen summary.
//   hrp4-controller [--scenario 1|2|3] [--log PATH] [--region worker|inline] [--duration-s S]
// Exit code: 0 completed, 1 fault (or a configure / activate failure), 2 bad arguments.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "firmware/control_loop.hpp"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: hrp4-controller [--scenario 1|2|3] [--log PATH] [--region worker|inline] "
               "[--duration-s S]\n"
               "  1 right-hand force regulation, 2 box pushing 12.5 kg (default), 3 box 7.5 kg\n"
               "  --log default: out/scenario<N>.csv\n"
               "  tuning: --servo-kp-per-effort K (sim servo Kp_j = K x effort_j, 0: rigid, "
               "default 100), --admittance A (m/s/N, default 5e-4)\n");
}

bool parse_double(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  firmware::LoopConfig config;
  int scenario = 2;
  std::string log_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--scenario" && has_value) {
      const std::string v = argv[++i];
      if (v != "1" && v != "2" && v != "3") {
        usage();
        return 2;
      }
      scenario = v[0] - '0';
    } else if (a == "--log" && has_value) {
      log_path = argv[++i];
    } else if (a == "--region" && has_value) {
      const std::string v = argv[++i];
      if (v == "worker") {
        config.region_mode = firmware::RegionMode::kWorker;
      } else if (v == "inline") {
        config.region_mode = firmware::RegionMode::kInline;
      } else {
        usage();
        return 2;
      }
    } else if (a == "--duration-s" && has_value) {
      if (!parse_double(argv[++i], &config.duration_cap_s) || !(config.duration_cap_s > 0.0)) {
        usage();
        return 2;
      }
    } else if (a == "--servo-kp-per-effort" && has_value) {
      if (!parse_double(argv[++i], &config.servo_stiffness_per_effort) ||
          !(config.servo_stiffness_per_effort >= 0.0)) {
        usage();
        return 2;
      }
    } else if (a == "--admittance" && has_value) {
      if (!parse_double(argv[++i], &config.scenario_settings.admittance_mps_per_N) ||
          !(config.scenario_settings.admittance_mps_per_N > 0.0)) {
        usage();
        return 2;
      }
    } else {
      usage();
      return 2;
    }
  }
  config.scenario = static_cast<firmware::ScenarioId>(scenario);
  config.log_path =
      log_path.empty() ? "out/scenario" + std::to_string(scenario) + ".csv" : log_path;
  const std::filesystem::path parent = std::filesystem::path(config.log_path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);

  // The loop's workspace is large (controller, regions): on the heap.
  auto loop = std::make_unique<firmware::ControlLoop>();
  const firmware::LoopStatus st = loop->run(config);
  if (st != firmware::LoopStatus::kDone && st != firmware::LoopStatus::kHalFault) {
    std::fprintf(stderr, "hrp4-controller: %s\n", firmware::to_string(st));
    return 1;
  }
  firmware::print_summary(loop->summary(), config);
  return st == firmware::LoopStatus::kDone ? 0 : 1;
}
