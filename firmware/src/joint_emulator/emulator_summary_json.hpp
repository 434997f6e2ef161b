#pragma once
// hrp4-joint-emulator's --summary FILE: the simulator's ground truth at exit, one JSON object
// (nlohmann-json; tool flags, own translation unit):
//   {"cycles", "box_present", "box_displacement_m", "base_min_height_m", "foot_slip_max_m",
//    "missed_commands", "corrupt_commands", "faults_raised", "sync_overruns", "physics_fault",
//    "injected": {"dropped", "duplicated", "corrupted", "delayed", "flood_frames"},
//    "cycle_cost_us": {"mean", "max"}}
// Numbers at full precision (the shortest text that reads back to the same double).
#include <string>

#include "sim/can_emulator/emulator.hpp"

namespace sim::canemu {

[[nodiscard]] std::string emulator_summary_json(const EmulatorSummary& s, double cycle_us_mean,
                                                double cycle_us_max);

// false if the file cannot be written.
[[nodiscard]] bool write_emulator_summary(const std::string& path, const EmulatorSummary& s,
                                          double cycle_us_mean, double cycle_us_max);

}  // namespace sim::canemu
