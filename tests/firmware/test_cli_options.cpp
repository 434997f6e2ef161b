// firmware::parse_cli, the hrp4-controller command line: the defaults, every flag and alias
// against the values written out here, and every kind of bad argument giving its status and a
// message that names the flag.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "firmware/cli_options.hpp"

namespace firmware {
namespace {

struct Parsed {
  CliResult result;
  CliOptions options;
};

Parsed parse(const std::vector<std::string>& args) {
  std::vector<const char*> argv = {"hrp4-controller"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  Parsed p;
  p.result = parse_cli(static_cast<int>(argv.size()), argv.data(), p.options);
  return p;
}

CliOptions parse_ok(const std::vector<std::string>& args) {
  Parsed p = parse(args);
  EXPECT_EQ(p.result.status, CliStatus::kOk) << p.result.message;
  EXPECT_TRUE(p.result.message.empty());
  return p.options;
}

TEST(CliOptions, Defaults) {
  const CliOptions o = parse_ok({});
  EXPECT_EQ(o.loop.backend, Backend::kSim);
  EXPECT_STREQ(o.loop.scenario.name.data(), "push-box");
  EXPECT_FALSE(o.loop.realtime);
  EXPECT_TRUE(o.loop.com_admittance);
  EXPECT_EQ(o.loop.region_mode, RegionMode::kWorker);
  EXPECT_EQ(o.loop.duration_cap_s, 0.0);
  EXPECT_EQ(o.loop.servo_stiffness_per_effort, 100.0);
  EXPECT_EQ(o.loop.scenario.settings.admittance_mps_per_N, 5e-4);  // the file's
  EXPECT_EQ(o.log_dir, "out");
  EXPECT_EQ(o.loop.log_path, "out/push-box.csv");
  EXPECT_FALSE(o.plots);
  EXPECT_TRUE(o.summary_path.empty());
}

TEST(CliOptions, Backend) {
  EXPECT_EQ(parse_ok({"--backend", "can"}).loop.backend, Backend::kCan);
  EXPECT_EQ(parse_ok({"--backend", "sim"}).loop.backend, Backend::kSim);
  EXPECT_EQ(parse_ok({"--backend=can"}).loop.backend, Backend::kCan);
  EXPECT_EQ(parse_ok({"--backend", "can", "--backend", "sim"}).loop.backend, Backend::kSim);
}

TEST(CliOptions, RobotFolder) {
  EXPECT_TRUE(parse_ok({}).loop.robot_dir.empty());  // the bundled HRP-4
  EXPECT_EQ(parse_ok({"--robot", "models/jvrc1"}).loop.robot_dir, "models/jvrc1");
  EXPECT_EQ(parse_ok({"--robot=/x/y", "--robot", "z"}).loop.robot_dir, "z");
  EXPECT_EQ(parse({"--robot"}).result.status, CliStatus::kMissingValue);
  EXPECT_EQ(parse({"--robot="}).result.status, CliStatus::kMissingValue);
}

// The shipped scenario files, by name or alias, and by path; the values are the paper's (its
// section V: 50 N on the table alone, 37.5 N with a 12.5 kg or 7.5 kg box).
TEST(CliOptions, ScenarioNamesAndAliases) {
  const struct {
    const char* arg;
    const char* name;
    double box_mass_kg;
    double right_force_N;
    const char* log;
  } cases[] = {
      {"force-regulation", "force-regulation", 12.5, 50.0, "out/force-regulation.csv"},
      {"1", "force-regulation", 12.5, 50.0, "out/force-regulation.csv"},
      {"push-box", "push-box", 12.5, 37.5, "out/push-box.csv"},
      {"2", "push-box", 12.5, 37.5, "out/push-box.csv"},
      {"push-light-box", "push-light-box", 7.5, 37.5, "out/push-light-box.csv"},
      {"3", "push-light-box", 7.5, 37.5, "out/push-light-box.csv"},
  };
  for (const auto& c : cases) {
    const CliOptions o = parse_ok({"--scenario", c.arg});
    EXPECT_STREQ(o.loop.scenario.name.data(), c.name) << c.arg;
    EXPECT_EQ(o.loop.scenario.world.box_mass_kg, c.box_mass_kg) << c.arg;
    EXPECT_EQ(o.loop.scenario.settings.right_hand_force_N, c.right_force_N) << c.arg;
    EXPECT_EQ(o.loop.log_path, c.log) << c.arg;
    EXPECT_STREQ(parse_ok({std::string("--scenario=") + c.arg}).loop.scenario.name.data(), c.name)
        << c.arg;
  }
  // A path to a file works as the shipped name does.
  const CliOptions by_path =
      parse_ok({"--scenario", scenario_file_path("push-light-box"), "--log", "d"});
  EXPECT_STREQ(by_path.loop.scenario.name.data(), "push-light-box");
  EXPECT_EQ(by_path.loop.log_path, "d/push-light-box.csv");
  // The last one given wins.
  EXPECT_EQ(
      parse_ok({"--scenario", "1", "--scenario", "push-light-box"}).loop.scenario.world.box_mass_kg,
      7.5);
  // A file that does not exist: a bad value naming the path.
  const Parsed missing = parse({"--scenario", "/nonexistent/s.json"});
  EXPECT_EQ(missing.result.status, CliStatus::kBadValue);
  EXPECT_NE(missing.result.message.find("/nonexistent/s.json: cannot open"), std::string::npos)
      << missing.result.message;
}

// --perturb: the draw of the seed, its hand-target offsets added to the file's plan.
TEST(CliOptions, Perturb) {
  EXPECT_FALSE(parse_ok({}).loop.perturbation.enabled);
  const CliOptions o = parse_ok({"--perturb", "12", "--scenario", "push-box"});
  const CliOptions nominal = parse_ok({"--scenario", "push-box"});
  const Perturbation& p = o.loop.perturbation;
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.seed, 12u);
  EXPECT_EQ(o.loop.scenario.settings.right_x_m,
            nominal.loop.scenario.settings.right_x_m + p.right_target_dx_m);
  EXPECT_EQ(o.loop.scenario.settings.box_z_m,
            nominal.loop.scenario.settings.box_z_m + p.left_target_dz_m);
  // The table height the scenario believes stays the nominal one.
  EXPECT_EQ(o.loop.scenario.settings.table_height_m, 0.70);
  for (const char* bad : {"-1", "1.5", "x", "9223372036854775808", ""})
    EXPECT_NE(parse({"--perturb", bad}).result.status, CliStatus::kOk) << bad;
}

// --repeat: a whole number of runs, at least 1 (the default), and only on the simulation (the
// emulated drives' world over CAN does not restart between runs).
TEST(CliOptions, Repeat) {
  EXPECT_EQ(parse_ok({}).repeat, 1);
  EXPECT_EQ(parse_ok({"--repeat", "8"}).repeat, 8);
  EXPECT_EQ(parse_ok({"--repeat=3", "--repeat", "5"}).repeat, 5);
  EXPECT_EQ(parse_ok({"--backend", "can", "--repeat", "1"}).repeat, 1);
  for (const char* bad : {"0", "-2", "1.5", "x", "", "1e7"})
    EXPECT_NE(parse({"--repeat", bad}).result.status, CliStatus::kOk) << bad;
  const Parsed over_can = parse({"--backend", "can", "--repeat", "2"});
  EXPECT_EQ(over_can.result.status, CliStatus::kBadValue);
  EXPECT_NE(over_can.result.message.find("--repeat"), std::string::npos) << over_can.result.message;
}

TEST(CliOptions, LogDirectory) {
  // The file name follows the scenario, whichever order the flags come in.
  CliOptions o = parse_ok({"--log", "/tmp/runs", "--scenario", "force-regulation"});
  EXPECT_EQ(o.log_dir, "/tmp/runs");
  EXPECT_EQ(o.loop.log_path, "/tmp/runs/force-regulation.csv");
  o = parse_ok({"--scenario", "3", "--log", "rel/dir/"});
  EXPECT_EQ(o.loop.log_path, "rel/dir/push-light-box.csv");
  o = parse_ok({"--log=d"});
  EXPECT_EQ(o.loop.log_path, "d/push-box.csv");
  // The old form: a .csv file; plots go next to it.
  o = parse_ok({"--log", "out/scenario1.csv", "--scenario", "1"});
  EXPECT_EQ(o.loop.log_path, "out/scenario1.csv");
  EXPECT_EQ(o.log_dir, "out");
  o = parse_ok({"--log", "here.csv"});
  EXPECT_EQ(o.loop.log_path, "here.csv");
  EXPECT_EQ(o.log_dir, ".");
}

TEST(CliOptions, Switches) {
  const CliOptions o = parse_ok({"--plots", "--realtime", "--no-com-admittance"});
  EXPECT_TRUE(o.plots);
  EXPECT_TRUE(o.loop.realtime);
  EXPECT_FALSE(o.loop.com_admittance);
  // Each alone sets only itself.
  EXPECT_TRUE(parse_ok({"--plots"}).plots);
  EXPECT_FALSE(parse_ok({"--plots"}).loop.realtime);
  EXPECT_TRUE(parse_ok({"--realtime"}).loop.realtime);
  EXPECT_TRUE(parse_ok({"--realtime"}).loop.com_admittance);
  EXPECT_FALSE(parse_ok({"--no-com-admittance"}).loop.com_admittance);
  EXPECT_FALSE(parse_ok({"--no-com-admittance"}).plots);
}

TEST(CliOptions, ValueFlags) {
  const CliOptions o = parse_ok({"--summary", "s.json", "--region", "inline", "--duration-s", "1.5",
                                 "--servo-kp-per-effort", "250", "--admittance", "1e-3"});
  EXPECT_EQ(o.summary_path, "s.json");
  EXPECT_EQ(o.loop.region_mode, RegionMode::kInline);
  EXPECT_EQ(o.loop.duration_cap_s, 1.5);
  EXPECT_EQ(o.loop.servo_stiffness_per_effort, 250.0);
  EXPECT_EQ(o.loop.scenario.settings.admittance_mps_per_N, 1e-3);
  // --admittance overrides the file's value whichever order the flags come in.
  EXPECT_EQ(parse_ok({"--admittance", "2e-3", "--scenario", "1"})
                .loop.scenario.settings.admittance_mps_per_N,
            2e-3);
  EXPECT_EQ(parse_ok({"--com-admittance-gain", "3"}).loop.scenario.settings.com_admittance_gain,
            3.0);
  EXPECT_EQ(parse_ok({"--region", "worker"}).loop.region_mode, RegionMode::kWorker);
  EXPECT_EQ(parse_ok({"--region", "auto"}).loop.region_mode, RegionMode::kAuto);
  EXPECT_EQ(parse_ok({"--servo-kp-per-effort", "0"}).loop.servo_stiffness_per_effort, 0.0);
  EXPECT_EQ(parse_ok({"--duration-s=0.25"}).loop.duration_cap_s, 0.25);
  EXPECT_EQ(parse_ok({"--duration-s", "2e-1"}).loop.duration_cap_s, 0.2);
  EXPECT_EQ(parse_ok({}).loop.qp_changes_per_tick, 4);                              // on by default
  EXPECT_EQ(parse_ok({"--qp-changes-per-tick", "0"}).loop.qp_changes_per_tick, 0);  // off
  EXPECT_EQ(parse_ok({"--qp-changes-per-tick", "5"}).loop.qp_changes_per_tick, 5);
  EXPECT_EQ(parse_ok({"--summary=a=b.json"}).summary_path, "a=b.json");  // first '=' splits
}

TEST(CliOptions, Help) {
  EXPECT_EQ(parse({"--help"}).result.status, CliStatus::kHelp);
  EXPECT_EQ(parse({"-h"}).result.status, CliStatus::kHelp);
  EXPECT_EQ(parse({"--scenario", "1", "--help"}).result.status, CliStatus::kHelp);
  const std::string usage = usage_text();
  for (const char* flag :
       {"--backend", "--scenario", "--log", "--plots", "--summary", "--realtime", "--region",
        "--duration-s", "--servo-kp-per-effort", "--admittance", "--no-com-admittance", "--help",
        "--can-ifaces", "--com-admittance-gain", "--bus-budget", "--repeat", "force-regulation",
        "push-box", "push-light-box"})
    EXPECT_NE(usage.find(flag), std::string::npos) << flag;
}

TEST(CliOptions, MissingValues) {
  for (const char* flag :
       {"--backend", "--scenario", "--log", "--summary", "--region", "--duration-s",
        "--servo-kp-per-effort", "--admittance", "--can-ifaces", "--com-admittance-gain"}) {
    Parsed p = parse({flag});
    EXPECT_EQ(p.result.status, CliStatus::kMissingValue) << flag;
    EXPECT_NE(p.result.message.find(flag), std::string::npos) << p.result.message;
    // "--flag=" and an empty argument are missing values too.
    EXPECT_EQ(parse({std::string(flag) + "="}).result.status, CliStatus::kMissingValue) << flag;
    EXPECT_EQ(parse({flag, ""}).result.status, CliStatus::kMissingValue) << flag;
    // A missing value after valid flags.
    EXPECT_EQ(parse({"--plots", "--scenario", "1", flag}).result.status, CliStatus::kMissingValue)
        << flag;
  }
}

TEST(CliOptions, UnknownOptions) {
  for (const char* arg : {"--frobnicate", "-x", "--Backend", "--plot", "--scenario1", "input.json",
                          "--no-com", "-"}) {
    Parsed p = parse({"--scenario", "1", arg});
    EXPECT_EQ(p.result.status, CliStatus::kUnknownOption) << arg;
    EXPECT_NE(p.result.message.find(arg), std::string::npos) << p.result.message;
  }
}

TEST(CliOptions, SwitchesTakeNoValue) {
  for (const char* arg : {"--plots=yes", "--realtime=1", "--no-com-admittance=true", "--plots=true",
                          "--bus-budget=yes", "--help=x", "--version=1"}) {
    Parsed p = parse({arg});
    EXPECT_EQ(p.result.status, CliStatus::kUnexpectedValue) << arg;
    const std::string flag = std::string(arg).substr(0, std::string(arg).find('='));
    EXPECT_NE(p.result.message.find(flag + " takes no value"), std::string::npos)
        << p.result.message;
  }
}

TEST(CliOptions, BadValues) {
  const std::vector<std::vector<std::string>> cases = {
      {"--backend", "ethercat"},
      {"--backend", "SIM"},
      {"--scenario", "0"},
      {"--scenario", "4"},
      {"--scenario", "push"},
      {"--scenario", "Push-Box"},
      {"--scenario", "1.0"},
      {"--region", "both"},
      {"--duration-s", "0"},
      {"--duration-s", "-1"},
      {"--duration-s", "abc"},
      {"--duration-s", "1x"},
      {"--duration-s", " "},
      {"--duration-s", "nan"},
      {"--duration-s", "inf"},
      {"--duration-s", "1e999"},
      {"--servo-kp-per-effort", "-1"},
      {"--servo-kp-per-effort", "nan"},
      {"--servo-kp-per-effort", "100N"},
      {"--admittance", "0"},
      {"--admittance", "-1e-3"},
      {"--admittance", "fast"},
      {"--admittance", "infinity"},
      {"--log-format", "csv"},
      {"--table-top-offset", "1"},
      {"--table-top-offset", "-0.03m"},
      {"--com-admittance-gain", "0"},
      {"--can-ifaces", "a b"},
  };
  for (const auto& c : cases) {
    Parsed p = parse(c);
    EXPECT_EQ(p.result.status, CliStatus::kBadValue) << c[0] << " " << c[1];
    // The message names the flag and the value.
    EXPECT_NE(p.result.message.find(c[0]), std::string::npos) << p.result.message;
    EXPECT_NE(p.result.message.find("'" + c[1] + "'"), std::string::npos) << p.result.message;
  }
  // With two errors, one of them is reported (CLI11 checks the values before the unknown
  // flags, whatever their order).
  EXPECT_EQ(parse({"--duration-s", "0", "--frobnicate"}).result.status, CliStatus::kBadValue);
  EXPECT_EQ(parse({"--frobnicate", "--duration-s", "0"}).result.status, CliStatus::kBadValue);
  EXPECT_EQ(parse({"--frobnicate", "--duration-s", "1"}).result.status, CliStatus::kUnknownOption);
}

TEST(CliOptions, CanInterfaces) {
  const std::array<std::string, 4> expected = {"can0", "can1", "can2", "can3"};
  EXPECT_EQ(parse_ok({"--can-ifaces", "can0 can1 can2 can3"}).loop.can_interfaces, expected);
  EXPECT_EQ(parse_ok({"--can-ifaces=can0,can1,can2,can3"}).loop.can_interfaces, expected);
  EXPECT_EQ(parse_ok({"--can-ifaces", " can0, can1  can2,can3 "}).loop.can_interfaces, expected);
  EXPECT_EQ(parse_ok({}).loop.can_interfaces,
            (std::array<std::string, 4>{"vcan0", "vcan1", "vcan2", "vcan3"}));
  for (const char* bad : {"can0 can1 can2", "a b c d e", "a b c interface-name-16", " , "}) {
    Parsed p = parse({"--can-ifaces", bad});
    EXPECT_EQ(p.result.status, CliStatus::kBadValue) << bad;
    EXPECT_NE(p.result.message.find(std::string("--can-ifaces '") + bad + "'"), std::string::npos)
        << p.result.message;
  }
  EXPECT_EQ(parse({"--can-ifaces", ""}).result.status, CliStatus::kMissingValue);
}

// Every value flag in both spellings ("--flag value" and "--flag=value"), and the last of two
// values wins, for each of them.
TEST(CliOptions, EveryFlagBothSpellings) {
  const struct {
    const char* flag;
    const char* first;
    const char* second;
  } flags[] = {
      {"--backend", "can", "sim"},
      {"--can-ifaces", "a b c d", "e f g h"},
      {"--scenario", "1", "push-light-box"},
      {"--log", "x", "y"},
      {"--summary", "a.json", "b.json"},
      {"--region", "inline", "worker"},
      {"--duration-s", "3", "0.5"},
      {"--servo-kp-per-effort", "0", "7.25"},
      {"--admittance", "1e-3", "2e-4"},
      {"--com-admittance-gain", "2", "0.5"},
      {"--log-format", "annotated", "plotjuggler"},
      {"--table-top-offset", "0.1", "-0.03"},
      {"--perturb", "1", "2"},
  };
  for (const auto& f : flags) {
    const CliOptions a = parse_ok({f.flag, f.second});
    const CliOptions b = parse_ok({std::string(f.flag) + "=" + f.second});
    const CliOptions c = parse_ok({f.flag, f.first, f.flag, f.second});
    for (const CliOptions* o : {&b, &c}) {
      EXPECT_EQ(o->loop.backend, a.loop.backend) << f.flag;
      EXPECT_EQ(o->loop.can_interfaces, a.loop.can_interfaces) << f.flag;
      EXPECT_EQ(o->loop.scenario.name, a.loop.scenario.name) << f.flag;
      EXPECT_EQ(o->loop.perturbation.seed, a.loop.perturbation.seed) << f.flag;
      EXPECT_EQ(o->loop.log_path, a.loop.log_path) << f.flag;
      EXPECT_EQ(o->summary_path, a.summary_path) << f.flag;
      EXPECT_EQ(o->loop.region_mode, a.loop.region_mode) << f.flag;
      EXPECT_EQ(o->loop.duration_cap_s, a.loop.duration_cap_s) << f.flag;
      EXPECT_EQ(o->loop.servo_stiffness_per_effort, a.loop.servo_stiffness_per_effort) << f.flag;
      EXPECT_EQ(o->loop.scenario.settings.admittance_mps_per_N,
                a.loop.scenario.settings.admittance_mps_per_N)
          << f.flag;
      EXPECT_EQ(o->loop.scenario.settings.com_admittance_gain,
                a.loop.scenario.settings.com_admittance_gain)
          << f.flag;
      EXPECT_EQ(o->loop.log_format, a.loop.log_format) << f.flag;
      EXPECT_EQ(o->loop.table_top_offset_m, a.loop.table_top_offset_m) << f.flag;
    }
  }
  // The values written out: what each flag sets.
  EXPECT_EQ(parse_ok({"--com-admittance-gain", "0.5"}).loop.scenario.settings.com_admittance_gain,
            0.5);
  EXPECT_EQ(parse_ok({"--servo-kp-per-effort=7.25"}).loop.servo_stiffness_per_effort, 7.25);
  EXPECT_EQ(parse_ok({"--log=y"}).loop.log_path, "y/push-box.csv");
  EXPECT_EQ(parse_ok({}).loop.log_format, LogFormat::kAnnotated);
  EXPECT_EQ(parse_ok({"--log-format", "plotjuggler"}).loop.log_format, LogFormat::kPlotJuggler);
  EXPECT_EQ(parse_ok({"--table-top-offset=-0.03"}).loop.table_top_offset_m, -0.03);
  // --plots reads the annotated log's metadata.
  EXPECT_EQ(parse({"--plots", "--log-format", "plotjuggler"}).result.status, CliStatus::kBadValue);
}

TEST(CliOptions, Version) {
  EXPECT_EQ(parse({"--version"}).result.status, CliStatus::kVersion);
  EXPECT_EQ(parse({"--scenario", "1", "--version"}).result.status, CliStatus::kVersion);
  // The CMake project version (passed as HRP4_BALANCE_VERSION), "MAJOR.MINOR.PATCH".
  EXPECT_EQ(version_text(), std::string("hrp4-controller ") + HRP4_BALANCE_VERSION);
  EXPECT_NE(usage_text().find("--version"), std::string::npos);
}

TEST(CliOptions, HelpDocumentsExitCodesAndSignals) {
  const std::string usage = usage_text();
  for (const char* text : {"Exit codes:", "0 the scenario completed", "1 a fault",
                           "2 bad arguments", "130", "SIGINT", "143", "SIGTERM"})
    EXPECT_NE(usage.find(text), std::string::npos) << text;
}

TEST(CliOptions, BusBudgetIsAnAction) {
  EXPECT_EQ(parse({"--bus-budget"}).result.status, CliStatus::kBusBudget);
  EXPECT_EQ(parse({"--scenario", "2", "--bus-budget"}).result.status, CliStatus::kBusBudget);
  EXPECT_EQ(parse({"--bus-budget=yes"}).result.status, CliStatus::kUnexpectedValue);
  EXPECT_NE(usage_text().find("--bus-budget"), std::string::npos);
}

TEST(CliOptions, StatusNames) {
  for (CliStatus s : {CliStatus::kOk, CliStatus::kHelp, CliStatus::kVersion, CliStatus::kBusBudget,
                      CliStatus::kUnknownOption, CliStatus::kMissingValue, CliStatus::kBadValue,
                      CliStatus::kUnexpectedValue})
    EXPECT_STRNE(to_string(s), "unknown");
  EXPECT_STREQ(backend_name(Backend::kSim), "sim");
  EXPECT_STREQ(backend_name(Backend::kCan), "can");
}

}  // namespace
}  // namespace firmware
