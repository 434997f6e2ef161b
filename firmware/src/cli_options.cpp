#include "firmware/cli_options.hpp"

#include <array>
#include <filesystem>
#include <program_cli.hpp>
#include <utility>
#include <vector>

namespace firmware {
namespace {

// The paper's experiment numbers as aliases of the shipped scenario files.
struct ScenarioAlias {
  std::string_view alias;
  std::string_view name;
};
constexpr ScenarioAlias kScenarioAliases[] = {
    {"1", "force-regulation"}, {"2", "push-box"}, {"3", "push-light-box"}};

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// "A B C D" or "A,B,C,D": four names shorter than IFNAMSIZ.
void parse_interfaces(const std::string& value, std::array<std::string, 4>& out) {
  const std::string flag = "--can-ifaces";
  program_cli::require_value(flag, value);
  std::array<std::string, 4> names;
  std::size_t n = 0, pos = 0;
  while (pos < value.size()) {
    const std::size_t start = value.find_first_not_of(" ,", pos);
    if (start == std::string::npos) break;
    const std::size_t end = value.find_first_of(" ,", start);
    if (n == names.size()) throw program_cli::bad_value(flag, value, "four interface names");
    names[n++] = value.substr(start, end == std::string::npos ? end : end - start);
    pos = end == std::string::npos ? value.size() : end;
  }
  if (n != names.size()) throw program_cli::bad_value(flag, value, "four interface names");
  for (const std::string& name : names)
    if (name.size() >= 16)
      throw program_cli::bad_value(flag, value, "interface names shorter than 16 characters");
  out = names;
}

constexpr const char* kFooter =
    "A value follows its flag or comes after '=' (--scenario=push-box); a flag given twice\n"
    "keeps the last value. --log DIR puts the log in DIR/<scenario>.csv (region snapshots\n"
    "next to it); a value ending in .csv is the log file itself.\n"
    "Ctrl-C (SIGINT) or SIGTERM ends a run early: the log is flushed, the summary printed and\n"
    "written (outcome \"interrupted\").\n"
    "Exit codes: 0 the scenario completed; 1 a fault or failure (a detected fault ends after\n"
    "the safe behaviour, the summary is still written); 2 bad arguments (also an output place\n"
    "that cannot be created); 130 interrupted by SIGINT, 143 by SIGTERM.";

// What the flags write besides `options`: the scenario is read after all flags (the log's name
// depends on it, and --admittance, --com-admittance-gain and --perturb apply on top of it).
struct Pending {
  std::string log_value;
  bool bus_budget = false;
  std::string scenario = "push-box";
  double admittance_mps_per_N = 0.0;  // 0: the scenario file's
  double com_admittance_gain = 0.0;   // 0: the scenario file's
  long long perturb_seed = -1;        // < 0: no --perturb
};

// The option table: one line per flag.
void declare(CLI::App& app, CliOptions& o, Pending& p) {
  using program_cli::add_choice;
  using program_cli::add_number;
  using program_cli::add_switch;
  using program_cli::add_text;
  using program_cli::non_negative;
  using program_cli::positive;
  LoopConfig& l = o.loop;
  program_cli::configure(app, "hrp4-controller", kFooter);
  app.description(
      "Runs one of the paper's experiments through the 5 ms control loop and prints a summary.");
  add_choice(app, "--backend", l.backend, {{"sim", Backend::kSim}, {"can", Backend::kCan}},
             "HAL backend: the ODE simulation in this process (default) or the SocketCAN "
             "master (hal/can) on four buses");
  app.add_option_function<std::string>(
         "--can-ifaces", [&l](const std::string& v) { parse_interfaces(v, l.can_interfaces); },
         "the CAN backend's four interfaces (default \"vcan0 vcan1 vcan2 vcan3\")")
      ->type_name("\"A B C D\"");
  add_text(app, "--robot", l.robot_dir,
           "the robot folder DIR/<name>.urdf, .rsdf, .robot.xml with <name> the folder's name "
           "(default the bundled models/hrp4; also found under the data directory: jvrc1)",
           "DIR");
  add_text(app, "--scenario", p.scenario,
           "a shipped scenario (share/hrp4_balance/scenarios): force-regulation (1), push-box "
           "(2, default: 12.5 kg box), push-light-box (3: 7.5 kg box); or a scenario file "
           "(scenario_file.hpp)",
           "NAME|FILE");
  add_number(app, "--perturb", p.perturb_seed,
             "a randomized world and hand targets drawn from SEED (ranges: "
             "firmware/perturbation.hpp)",
             non_negative())
      ->type_name("SEED");
  add_text(app, "--log", p.log_value,
           "log to DIR/<scenario>.csv, region snapshots next to it (default out/)", "DIR");
  add_choice(app, "--log-format", l.log_format,
             {{"annotated", LogFormat::kAnnotated}, {"plotjuggler", LogFormat::kPlotJuggler}},
             "annotated (default: \"#\" metadata lines, enums as numbers; what --plots reads) "
             "or plotjuggler (one header line, no comment line, enums as names)");
  add_switch(app, "--plots", o.plots,
             "after the run, plot the log into DIR (scripts/plot-log.py, matplotlib)");
  add_text(app, "--summary", o.summary_path, "write the summary as JSON to FILE", "FILE");
  add_switch(app, "--realtime", l.realtime, "pace the loop to the wall clock (5 ms deadlines)");
  add_choice(app, "--region", l.region_mode,
             {{"worker", RegionMode::kWorker},
              {"inline", RegionMode::kInline},
              {"auto", RegionMode::kAuto}},
             "balance region on a worker thread (default), in the tick, or in the tick when its "
             "declared worst case fits (region_inline_bound.hpp) and on the worker otherwise");
  add_number(app, "--qp-changes-per-tick", l.qp_changes_per_tick,
             "per-tick budget of QP active-set changes; at it the tick holds and the next "
             "continues from the working set; 4 held ticks in a row are a QP fault (0: off; "
             "default 4)",
             non_negative())
      ->type_name("N");
  add_number(app, "--duration-s", l.duration_cap_s, "stop after S s of controller time", positive())
      ->type_name("S");
  add_number(app, "--servo-kp-per-effort", l.servo_stiffness_per_effort,
             "sim servo Kp_j = K x effort_j in 1/rad (0: rigid; default 100)", non_negative())
      ->type_name("K");
  add_number(app, "--admittance", p.admittance_mps_per_N,
             "force admittance in m/s/N (default: the scenario file's, 5e-4)", positive())
      ->type_name("A");
  add_switch(app, "--no-com-admittance", l.com_admittance,
             "without the CoM admittance task (paper, section IV-B)", false);
  add_number(app, "--com-admittance-gain", p.com_admittance_gain,
             "its k_ad (default: the scenario file's, 1)", positive())
      ->type_name("K");
  add_number(app, "--table-top-offset", l.table_top_offset_m,
             "sim fault injection: the table top M m above its scripted height (a contact the "
             "script expects where there is none)",
             program_cli::closed(-0.5, 0.5))
      ->type_name("M");
  add_number(
      app, "--repeat", o.repeat,
      "run the scenario N times back to back in this process, each from a fresh start "
      "(sim backend; one line per run, the summary of the last; logs DIR/<scenario>.run<k>.csv)",
      program_cli::closed(1, 1e6));
  add_switch(app, "--bus-budget", p.bus_budget,
             "print the CAN buses' worst-case load per 5 ms cycle and exit");
}

CliStatus status_of(program_cli::ErrorKind kind) {
  switch (kind) {
    case program_cli::ErrorKind::kUnknownOption:
      return CliStatus::kUnknownOption;
    case program_cli::ErrorKind::kMissingValue:
      return CliStatus::kMissingValue;
    case program_cli::ErrorKind::kUnexpectedValue:
      return CliStatus::kUnexpectedValue;
    case program_cli::ErrorKind::kBadValue:
      break;
  }
  return CliStatus::kBadValue;
}

}  // namespace

const char* to_string(CliStatus status) {
  switch (status) {
    case CliStatus::kOk:
      return "ok";
    case CliStatus::kHelp:
      return "help";
    case CliStatus::kVersion:
      return "version";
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
  CliOptions o;
  Pending p;
  CLI::App app;
  declare(app, o, p);
  return app.help();
}

std::string version_text() {
  return std::string("hrp4-controller ") + program_cli::kProjectVersion;
}

CliResult parse_cli(int argc, const char* const* argv, CliOptions& options) {
  Pending p;
  CLI::App app;
  declare(app, options, p);
  const program_cli::Parsed parsed = program_cli::parse(app, argc, argv);
  switch (parsed.action) {
    case program_cli::Parsed::Action::kHelp:
      return {CliStatus::kHelp, {}};
    case program_cli::Parsed::Action::kVersion:
      return {CliStatus::kVersion, {}};
    case program_cli::Parsed::Action::kError:
      return {status_of(parsed.error), parsed.message};
    case program_cli::Parsed::Action::kRun:
      break;
  }
  if (p.bus_budget) return {CliStatus::kBusBudget, {}};
  if (options.plots && options.loop.log_format != LogFormat::kAnnotated)
    return {CliStatus::kBadValue,
            "--log-format 'plotjuggler': --plots reads the annotated log (its metadata)"};

  if (options.repeat > 1 && options.loop.backend != Backend::kSim)
    return {CliStatus::kBadValue,
            "--repeat " + std::to_string(options.repeat) +
                ": only with --backend sim (the emulated drives' world does not restart)"};

  // The scenario file, then the flags that override its settings.
  LoopConfig& l = options.loop;
  if (const ScenarioFileResult r = load_scenario(resolve_scenario_alias(p.scenario), l.scenario);
      r.status != ScenarioFileStatus::kOk)
    return {CliStatus::kBadValue, "--scenario '" + p.scenario + "': " + r.message};
  if (p.admittance_mps_per_N > 0.0)
    l.scenario.settings.admittance_mps_per_N = p.admittance_mps_per_N;
  if (p.com_admittance_gain > 0.0) l.scenario.settings.com_admittance_gain = p.com_admittance_gain;
  if (p.perturb_seed >= 0) {
    // The world part goes to the backend; the hand targets move in the scenario's plan.
    l.perturbation =
        draw_perturbation(static_cast<uint64_t>(p.perturb_seed), scenario_duration_s(l.scenario));
    apply_perturbation_targets(l.perturbation, l.scenario.settings);
  }

  if (ends_with(p.log_value, ".csv")) {
    const std::filesystem::path file(p.log_value);
    options.log_dir = file.has_parent_path() ? file.parent_path().string() : std::string(".");
    options.loop.log_path = p.log_value;
  } else {
    if (!p.log_value.empty()) options.log_dir = p.log_value;
    options.loop.log_path = (std::filesystem::path(options.log_dir) /
                             (std::string(options.loop.scenario.name.data()) + ".csv"))
                                .string();
  }
  return {CliStatus::kOk, {}};
}

}  // namespace firmware
