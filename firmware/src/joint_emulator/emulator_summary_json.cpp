#include "emulator_summary_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace sim::canemu {

std::string emulator_summary_json(const EmulatorSummary& s, double cycle_us_mean,
                                  double cycle_us_max) {
  using Json = nlohmann::ordered_json;  // keys in the order written here
  Json j;
  j["cycles"] = s.cycles;
  j["box_present"] = s.box_present;
  j["box_displacement_m"] = s.box_present ? s.box_end_x_m - s.box_start_x_m : 0.0;
  j["base_min_height_m"] = std::isfinite(s.base_min_height_m) ? s.base_min_height_m : 0.0;
  j["foot_slip_max_m"] = s.foot_slip_max_m;
  j["missed_commands"] = s.missed_commands;
  j["corrupt_commands"] = s.corrupt_commands;
  j["faults_raised"] = s.faults_raised;
  j["sync_overruns"] = s.sync_overruns;
  j["physics_fault"] = s.physics_fault;
  j["injected"] = {{"dropped", s.injected.dropped},
                   {"duplicated", s.injected.duplicated},
                   {"corrupted", s.injected.corrupted},
                   {"delayed", s.injected.delayed},
                   {"flood_frames", s.injected.flood_frames}};
  j["cycle_cost_us"] = {{"mean", cycle_us_mean}, {"max", cycle_us_max}};
  return j.dump(2) + '\n';  // NaN / infinity: null
}

bool write_emulator_summary(const std::string& path, const EmulatorSummary& s, double cycle_us_mean,
                            double cycle_us_max) {
  const std::string text = emulator_summary_json(s, cycle_us_mean, cycle_us_max);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && written;
}

}  // namespace sim::canemu
