#pragma once
// The hrp4-controller command line, parsed into a LoopConfig plus the options only the program
// uses (plots, summary file). No printing; the one file it reads is the scenario file
// (scenario_file.hpp); the caller reports.
//
//   hrp4-controller [--backend sim|can] [--can-ifaces "A B C D"] [--robot DIR]
//                   [--scenario NAME|FILE] [--perturb SEED]
//                   [--log DIR] [--log-format annotated|plotjuggler] [--plots]
//                   [--summary FILE] [--realtime] [--region worker|inline|auto]
//                   [--duration-s S] [--servo-kp-per-effort K] [--admittance A]
//                   [--no-com-admittance] [--com-admittance-gain K] [--table-top-offset M]
//                   [--repeat N] [--bus-budget] [--help] [--version]
//
// On CLI11 with the conventions of all three programs (cli/program_cli.hpp): values follow the
// flag as the next argument or after '=' (--scenario=push-box), a flag given twice keeps the
// last value. The flags are the table in declare() (cli_options.cpp), one line each.
// --scenario: a shipped scenario's name (force-regulation, push-box, push-light-box; aliases
// 1, 2, 3, the paper's experiment numbers) or a scenario file's path; it is read after all
// flags, then --admittance and --com-admittance-gain override its settings and --perturb's
// hand-target offsets are added. A file that cannot be read or is bad is kBadValue naming its
// field.
// --log DIR puts the log in DIR/<scenario>.csv (the region snapshots next to it, see
// log_writer.hpp); a value ending in ".csv" is taken as the log file itself (the old form).
#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/loop_config.hpp"
#include "firmware/scenario_file.hpp"

namespace firmware {

enum class CliStatus : uint8_t {
  kOk,
  kHelp,             // --help / -h: print usage_text(), exit 0
  kVersion,          // --version: print version_text(), exit 0
  kBusBudget,        // --bus-budget: print the CAN buses' worst-case load table, exit 0
  kUnknownOption,    // not a flag of this program (or a stray positional argument)
  kMissingValue,     // a flag that needs a value was the last argument, or got "--flag="
  kBadValue,         // a value that does not parse or is out of range
  kUnexpectedValue,  // "--plots=yes": a switch takes no value
};
[[nodiscard]] const char* to_string(CliStatus status);

struct CliOptions {
  LoopConfig loop;  // log_path is filled from log_dir and the scenario
  std::string log_dir = "out";
  bool plots = false;        // run scripts/plot-log.py into log_dir after the run
  std::string summary_path;  // empty: no JSON summary
  // --repeat N: the scenario N times back to back in one process (sim backend only), each from
  // a fresh start (a new simulated world and loop); run k logs to DIR/<scenario>.run<k>.csv, the
  // summary and its JSON are the last run's, and the program prints one line per run. For soak
  // runs (scripts/soak.py).
  int repeat = 1;
};

struct CliResult {
  CliStatus status = CliStatus::kOk;
  std::string message;  // for anything but kOk / kHelp: names the flag and the value
};

// options starts at the defaults (push-box, sim, out/) and is updated flag by flag.
[[nodiscard]] CliResult parse_cli(int argc, const char* const* argv, CliOptions& options);

[[nodiscard]] std::string usage_text();
// "hrp4-controller 0.1.0" (the CMake project version).
[[nodiscard]] std::string version_text();

// "1", "2", "3" -> "force-regulation", "push-box", "push-light-box"; anything else unchanged.
[[nodiscard]] std::string_view resolve_scenario_alias(std::string_view name_or_path);
[[nodiscard]] const char* backend_name(Backend backend);

}  // namespace firmware
