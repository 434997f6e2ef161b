#include "firmware/cli_options.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace firmware {
namespace {

// The paper's experiment numbers as aliases of the shipped scenario files.
struct ScenarioAlias {
  std::string_view alias;
  std::string_view name;
};
constexpr ScenarioAlias kScenarioAliases[] = {
    {"1", "force-regulation"}, {"2", "push-box"}, {"3", "push-light-box"}};

// The whole string is one finite number (strtod alone accepts "1x", "nan", "inf").
bool parse_number(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

CliResult error(CliStatus status, std::string message) { return {status, std::move(message)}; }

}  // namespace

const char* to_string(CliStatus status) {
  switch (status) {
    case CliStatus::kOk:
      return "ok";
    case CliStatus::kHelp:
      return "help";
    case CliStatus::kBusBudget:
      return "bus budget";
    case CliStatus::kUnknownOption:
      return "unknown option";
    case CliStatus::kMissingValue:
      return "missing value";
    case CliStatus::kBadValue:
      return "bad value";
    case CliStatus::kUnexpectedValue:
      return "unexpected value";
  }
  return "unknown";
}

std::string_view resolve_scenario_alias(std::string_view name_or_path) {
  for (const ScenarioAlias& a : kScenarioAliases)
    if (name_or_path == a.alias) return a.name;
  return name_or_path;
}

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::kSim:
      return "sim";
    case Backend::kCan:
      return "can";
  }
  return "unknown";
}

std::string usage_text() {
  return "Usage: hrp4-controller [options]\n"
         "Runs one of the paper's experiments through the 5 ms control loop and prints a "
         "summary.\n"
         "  --backend sim|can        HAL backend: the ODE simulation in this process (default)\n"
         "                           or the SocketCAN master (hal/can) on four buses\n"
         "  --can-ifaces \"A B C D\"  the CAN backend's interfaces (default vcan0 .. vcan3)\n"
         "  --scenario NAME|FILE     a shipped scenario: force-regulation (1), push-box (2,\n"
         "                           default: 12.5 kg box), push-light-box (3: 7.5 kg box);\n"
         "                           or a scenario file (a path with '/' or ending in .json)\n"
         "  --log DIR                log to DIR/<scenario>.csv, region snapshots next to it\n"
         "                           (default out/; a value ending in .csv is the file itself)\n"
         "  --plots                  after the run, plot the log into DIR "
         "(scripts/plot-log.py, matplotlib)\n"
         "  --summary FILE           write the summary as JSON to FILE\n"
         "  --realtime               pace the loop to the wall clock (5 ms deadlines)\n"
         "  --region worker|inline   balance region on a worker thread (default) or in the tick\n"
         "  --duration-s S           stop after S s of controller time (S > 0)\n"
         "  --servo-kp-per-effort K  sim servo Kp_j = K x effort_j (K >= 0, 0: rigid; default "
         "100)\n"
         "  --admittance A           force admittance in m/s/N (A > 0, default 5e-4)\n"
         "  --no-com-admittance      without the CoM admittance task (paper, section IV-B)\n"
         "  --com-admittance-gain K  its k_ad (K > 0, default 1)\n"
         "  --perturb SEED           a randomized world and hand targets drawn from SEED\n"
         "                           (0 .. 2^63-1; ranges: firmware/perturbation.hpp)\n"
         "  --bus-budget             print the CAN buses' worst-case load per 5 ms cycle and exit\n"
         "  --help                   this text\n"
         "Exit code: 0 completed, 1 fault or failure, 2 bad arguments.\n";
}

CliResult parse_cli(int argc, const char* const* argv, CliOptions& options) {
  bool log_is_file = false;
  std::string log_value;
  std::string scenario_value = "push-box";
  double admittance_mps_per_N = 0.0, com_admittance_gain = 0.0;  // 0: the scenario file's
  bool perturb = false;
  uint64_t perturb_seed = 0;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    std::string value;
    bool inline_value = false;
    if (flag.rfind("--", 0) == 0) {
      if (const std::size_t eq = flag.find('='); eq != std::string::npos) {
        value = flag.substr(eq + 1);
        flag.resize(eq);
        inline_value = true;
      }
    }

    if (flag == "--help" || flag == "-h") {
      if (inline_value) return error(CliStatus::kUnexpectedValue, flag + " takes no value");
      return {CliStatus::kHelp, {}};
    }
    if (flag == "--bus-budget") {
      if (inline_value) return error(CliStatus::kUnexpectedValue, flag + " takes no value");
      return {CliStatus::kBusBudget, {}};
    }
    // Switches.
    if (flag == "--plots" || flag == "--realtime" || flag == "--no-com-admittance") {
      if (inline_value) return error(CliStatus::kUnexpectedValue, flag + " takes no value");
      if (flag == "--plots") options.plots = true;
      if (flag == "--realtime") options.loop.realtime = true;
      if (flag == "--no-com-admittance") options.loop.com_admittance = false;
      continue;
    }

    const bool takes_value = flag == "--backend" || flag == "--can-ifaces" ||
                             flag == "--scenario" || flag == "--log" || flag == "--summary" ||
                             flag == "--region" || flag == "--duration-s" ||
                             flag == "--servo-kp-per-effort" || flag == "--admittance" ||
                             flag == "--com-admittance-gain" || flag == "--perturb";
    if (!takes_value) {
      if (flag.rfind('-', 0) == 0)
        return error(CliStatus::kUnknownOption, "unknown option " + flag);
      return error(CliStatus::kUnknownOption, "unexpected argument '" + flag + "'");
    }
    if (!inline_value) {
      if (i + 1 >= argc) return error(CliStatus::kMissingValue, flag + " needs a value");
      value = argv[++i];
    }
    if (value.empty()) return error(CliStatus::kMissingValue, flag + " needs a value");
    const auto bad = [&](const char* what) {
      return error(CliStatus::kBadValue, flag + " '" + value + "': " + what);
    };

    if (flag == "--backend") {
      if (value == "sim") {
        options.loop.backend = Backend::kSim;
      } else if (value == "can") {
        options.loop.backend = Backend::kCan;
      } else {
        return bad("expected sim or can");
      }
    } else if (flag == "--can-ifaces") {
      std::array<std::string, 4> names;
      std::size_t n = 0, pos = 0;
      while (pos < value.size()) {
        const std::size_t start = value.find_first_not_of(" ,", pos);
        if (start == std::string::npos) break;
        const std::size_t end = value.find_first_of(" ,", start);
        if (n == names.size()) return bad("expected four interface names");
        names[n++] = value.substr(start, end == std::string::npos ? end : end - start);
        pos = end == std::string::npos ? value.size() : end;
      }
      if (n != names.size()) return bad("expected four interface names");
      for (const std::string& name : names)
        if (name.size() >= 16) return bad("an interface name is longer than IFNAMSIZ - 1");
      options.loop.can_interfaces = names;
    } else if (flag == "--scenario") {
      scenario_value = value;  // read after the flags (load_scenario)
    } else if (flag == "--log") {
      log_value = value;
      log_is_file = ends_with(value, ".csv");
    } else if (flag == "--summary") {
      options.summary_path = value;
    } else if (flag == "--region") {
      if (value == "worker") {
        options.loop.region_mode = RegionMode::kWorker;
      } else if (value == "inline") {
        options.loop.region_mode = RegionMode::kInline;
      } else {
        return bad("expected worker or inline");
      }
    } else if (flag == "--duration-s") {
      double v = 0.0;
      if (!parse_number(value, &v) || !(v > 0.0)) return bad("expected a number of seconds > 0");
      options.loop.duration_cap_s = v;
    } else if (flag == "--servo-kp-per-effort") {
      double v = 0.0;
      if (!parse_number(value, &v) || !(v >= 0.0)) return bad("expected a number >= 0");
      options.loop.servo_stiffness_per_effort = v;
    } else if (flag == "--perturb") {
      char* end = nullptr;
      errno = 0;
      const unsigned long long seed = std::strtoull(value.c_str(), &end, 10);
      if (value.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE ||
          end != value.c_str() + value.size() || seed > 9223372036854775807ULL)
        return bad("expected an integer seed >= 0");
      perturb = true;
      perturb_seed = seed;
    } else if (flag == "--com-admittance-gain") {
      double v = 0.0;
      if (!parse_number(value, &v) || !(v > 0.0)) return bad("expected a number > 0");
      com_admittance_gain = v;
    } else {  // --admittance
      double v = 0.0;
      if (!parse_number(value, &v) || !(v > 0.0)) return bad("expected a number > 0 (m/s/N)");
      admittance_mps_per_N = v;
    }
  }

  // The scenario file, then the flags that override its settings.
  if (const ScenarioFileResult r =
          load_scenario(resolve_scenario_alias(scenario_value), options.loop.scenario);
      r.status != ScenarioFileStatus::kOk)
    return error(CliStatus::kBadValue, "--scenario '" + scenario_value + "': " + r.message);
  if (admittance_mps_per_N > 0.0)
    options.loop.scenario.settings.admittance_mps_per_N = admittance_mps_per_N;
  if (com_admittance_gain > 0.0)
    options.loop.scenario.settings.com_admittance_gain = com_admittance_gain;
  if (perturb) {
    // The world part goes to the backend; the hand targets move in the scenario's plan.
    Perturbation& p = options.loop.perturbation;
    p = draw_perturbation(perturb_seed, scenario_duration_s(options.loop.scenario));
    ScenarioSettings& s = options.loop.scenario.settings;
    s.right_x_m += p.right_target_dx_m;
    s.right_y_m += p.right_target_dy_m;
    s.box_y_m += p.left_target_dy_m;
    s.box_z_m += p.left_target_dz_m;
  }

  // The log's name depends on the scenario, which may come after --log.
  if (log_is_file) {
    const std::filesystem::path file(log_value);
    options.log_dir = file.has_parent_path() ? file.parent_path().string() : std::string(".");
    options.loop.log_path = log_value;
  } else {
    if (!log_value.empty()) options.log_dir = log_value;
    options.loop.log_path = (std::filesystem::path(options.log_dir) /
                             (std::string(options.loop.scenario.name.data()) + ".csv"))
                                .string();
  }
  return {CliStatus::kOk, {}};
}

}  // namespace firmware
