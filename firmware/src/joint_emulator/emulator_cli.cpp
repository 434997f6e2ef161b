#include "emulator_cli.hpp"

#include <program_cli.hpp>

#include "hrp4/data_dir.hpp"
#include "sim/can_emulator/fault_injection.hpp"

namespace sim::canemu {
namespace {

constexpr const char* kFooter =
    "Fault specs: BUS:NODE@CYCLE (once) or BUS:NODE%RATE (a seeded random rate); BUS and NODE\n"
    "may be '*'. Each fault flag may be given several times.\n"
    "Deprecated spellings, still accepted: --ifaces (--can-ifaces), --iface0..3\n"
    "(--can-iface0..3), --servo-stiffness (--servo-kp-per-effort), --scene with box-12.5kg /\n"
    "box-7.5kg (--scenario push-box / push-light-box).\n"
    "Exit codes: 0 served until every node was stopped, --cycles, SIGINT or SIGTERM; 2 bad\n"
    "arguments; 3 the robot description or the physics world; 4 a bus cannot be opened;\n"
    "5 waiting on the buses failed; 6 the summary cannot be written.";

// "A B C D" or "A,B,C,D".
void parse_ifaces(const std::string& flag, const std::string& v,
                  std::array<std::string, hal::can::kBusCount>& out) {
  std::array<std::string, hal::can::kBusCount> names;
  std::size_t n = 0, pos = 0;
  while (pos < v.size()) {
    const std::size_t start = v.find_first_not_of(" ,", pos);
    if (start == std::string::npos) break;
    const std::size_t end = v.find_first_of(" ,", start);
    if (n == names.size()) throw program_cli::bad_value(flag, v, "four interface names");
    names[n++] = v.substr(start, end == std::string::npos ? end : end - start);
    pos = end == std::string::npos ? v.size() : end;
  }
  if (n != names.size()) throw program_cli::bad_value(flag, v, "four interface names");
  for (const std::string& name : names)
    if (name.size() >= 16)
      throw program_cli::bad_value(flag, v, "interface names shorter than 16 characters");
  out = names;
}

// A fault flag's spec through its fault_injection.hpp parser.
template <class Parse>
auto fault_rule(EmulatorOptions& o, Parse parse, std::string expected) {
  return [&o, parse, expected](const std::string& flag, const std::string& v) {
    if (!parse(flag, v, o.config.faults)) throw program_cli::bad_value(flag, v, expected);
  };
}

void declare(CLI::App& app, EmulatorOptions& o) {
  using program_cli::add_choice;
  using program_cli::add_number;
  using program_cli::add_repeated;
  using program_cli::add_switch;
  using program_cli::add_text;
  program_cli::configure(app, "hrp4-joint-emulator", kFooter);
  app.description(
      "HRP-4's 34 joint drives, four force-torque sensors and the IMU as CANopen / CiA 402 "
      "nodes on four SocketCAN buses, with the ODE physics behind them.");
  app.add_option_function<std::string>(
         "--can-ifaces,--ifaces",
         [&o](const std::string& v) {
           program_cli::require_value("--can-ifaces", v);
           parse_ifaces("--can-ifaces", v, o.ifaces);
         },
         "the four interfaces (default \"vcan0 vcan1 vcan2 vcan3\")")
      ->type_name("\"A B C D\"");
  for (int b = 0; b < hal::can::kBusCount; ++b) {
    const std::string n = std::to_string(b);
    add_text(app, "--can-iface" + n + ",--iface" + n, o.ifaces[static_cast<std::size_t>(b)],
             "bus " + n + "'s interface alone", "NAME");
  }
  add_choice(app, "--plant", o.kinematic, {{"ode", false}, {"kinematic", true}},
             "ode (default): the ODE simulation of the robot and its scene. kinematic: a "
             "bus-timing bench mode, NOT a simulation: no robot and no physics; the drives are "
             "on a test stand, each position follows its servo target with a first-order lag "
             "(--lag-ms), velocity its derivative, torque 0; the ankle FT sensors read half the "
             "URDF's weight each, the wrists zero, the IMU upright and still");
  add_number(app, "--lag-ms", o.lag_ms, "kinematic plant: the lag's time constant (default 20)",
             program_cli::Bounds{0.0, 10'000.0, true, true})
      ->type_name("T");
  add_choice(app, "--scenario,--scene", o.scene,
             {{"force-regulation", EmulatorScene::kBox12_5kg},
              {"push-box", EmulatorScene::kBox12_5kg},
              {"push-light-box", EmulatorScene::kBox7_5kg},
              {"1", EmulatorScene::kBox12_5kg},
              {"2", EmulatorScene::kBox12_5kg},
              {"3", EmulatorScene::kBox7_5kg},
              {"table-only", EmulatorScene::kTableOnly},
              {"box-12.5kg", EmulatorScene::kBox12_5kg},
              {"box-7.5kg", EmulatorScene::kBox7_5kg}},
             "the scene of hrp4-controller's scenario (the table and its box: 12.5 kg, 7.5 kg "
             "for push-light-box; default push-box), or the table alone",
             {"force-regulation", "push-box", "push-light-box", "1", "2", "3", "table-only"});
  add_text(app, "--urdf", o.urdf, "robot description (default the bundled HRP-4)", "FILE");
  add_number(app, "--servo-kp-per-effort,--servo-stiffness", o.stiffness,
             "servo Kp_j = K x effort_j in 1/rad (default 100, as the firmware; 0: rigid)",
             program_cli::non_negative())
      ->type_name("K");
  add_number(app, "--table-top-offset", o.table_offset_m, "table height change (m)",
             program_cli::closed(-0.5, 0.5))
      ->type_name("M");
  add_number(app, "--response-delay-us", o.response_delay_us,
             "wait N us after the physics step before the TPDO1s",
             program_cli::closed(0.0, 999'999.0));
  add_number(app, "--cycles", o.max_cycles,
             "stop after N SYNC cycles (default 0: until every node is NMT-stopped, or SIGTERM "
             "/ SIGINT)",
             program_cli::non_negative());
  add_text(app, "--summary", o.summary_path, "JSON ground truth at exit", "FILE");
  add_number(app, "--seed", o.config.faults.seed, "fault injection RNG seed (default 1)",
             program_cli::non_negative());
  const auto frame_rule = [](const std::string& flag, const std::string& v, FaultPlan& plan) {
    const std::string spec = flag.substr(2) + ":" + v;
    return parse_frame_rule(spec.c_str(), plan);
  };
  for (const char* flag : {"--drop", "--duplicate", "--corrupt", "--delay"})
    add_repeated(app, flag, fault_rule(o, frame_rule, "BUS:NODE@CYCLE or BUS:NODE%RATE"),
                 std::string("TPDO1 faults: ") + (flag + 2) + " the frames");
  add_repeated(app, "--kill",
               fault_rule(
                   o,
                   [](const std::string&, const std::string& v, FaultPlan& p) {
                     return parse_kill(v.c_str(), p);
                   },
                   "BUS:NODE@CYCLE"),
               "the node goes silent from that cycle on", "BUS:NODE@CYCLE");
  add_repeated(app, "--drive-fault",
               fault_rule(
                   o,
                   [](const std::string&, const std::string& v, FaultPlan& p) {
                     return parse_drive_fault(v.c_str(), p);
                   },
                   "BUS:NODE@CYCLE[:CODE]"),
               "raise a drive fault (EMCY CODE, hex)", "BUS:NODE@CYCLE[:CODE]");
  add_repeated(app, "--flood",
               fault_rule(
                   o,
                   [](const std::string&, const std::string& v, FaultPlan& p) {
                     return parse_flood(v.c_str(), p);
                   },
                   "BUS:FRAMES@CYCLE[+CYCLES]"),
               "high-priority frames (id 0x001) per cycle", "BUS:FRAMES@CYCLE[+CYCLES]");
  add_switch(app, "--verbose", o.verbose, "per-run statistics on stderr");
}

}  // namespace

const char* scene_label(EmulatorScene scene) {
  switch (scene) {
    case EmulatorScene::kBox12_5kg:
      return "box 12.5 kg";
    case EmulatorScene::kBox7_5kg:
      return "box 7.5 kg";
    case EmulatorScene::kTableOnly:
      return "table only";
  }
  return "unknown";
}

int parse_emulator_cli(int argc, const char* const* argv, EmulatorOptions& o) {
  CLI::App app;
  declare(app, o);
  const int code = program_cli::report(app, program_cli::parse(app, argc, argv));
  if (code < 0 && o.urdf.empty()) o.urdf = hrp4::data_path("models/hrp4/hrp4.urdf");
  return code;
}

}  // namespace sim::canemu
