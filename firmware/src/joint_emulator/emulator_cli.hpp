#pragma once
// The hrp4-joint-emulator command line (CLI11 through cli/program_cli.hpp, the conventions of
// all three programs). Its own translation unit, built with the tool flags (CLI11 throws), so
// that main.cpp, which runs the bus loop, keeps the real-time flags (-fno-exceptions).
#include <array>
#include <string>

#include "hal/can/bus_layout.hpp"
#include "sim/can_emulator/emulator.hpp"

namespace sim::canemu {

// The world behind the nodes: the scene of a firmware scenario (the same table and box as
// hrp4-controller's simulation backend builds for it), or the table alone.
enum class EmulatorScene : uint8_t { kBox12_5kg, kBox7_5kg, kTableOnly };

struct EmulatorOptions {
  std::array<std::string, hal::can::kBusCount> ifaces = {"vcan0", "vcan1", "vcan2", "vcan3"};
  EmulatorScene scene = EmulatorScene::kBox12_5kg;
  std::string urdf;  // empty: the bundled HRP-4
  std::string summary_path;
  double stiffness = 100.0, table_offset_m = 0.0;
  long long response_delay_us = 0, max_cycles = 0;
  bool verbose = false;
  bool kinematic = false;
  double lag_ms = 20.0;
  EmulatorConfig config;
};

// "box 12.5 kg", "box 7.5 kg", "table only".
[[nodiscard]] const char* scene_label(EmulatorScene scene);

// Parses the command line into `o`; prints the help, the version or the error. -1: run;
// otherwise the exit code (0 after --help / --version, 2 bad arguments).
[[nodiscard]] int parse_emulator_cli(int argc, const char* const* argv, EmulatorOptions& o);

}  // namespace sim::canemu
