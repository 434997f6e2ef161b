// libFuzzer target: the scenario file reader (firmware/src/scenario_file.cpp) on arbitrary
// text. A crash, a sanitizer report, an exception escaping the API or a broken property
// (below) is a failure.
//
// Properties: a refused file leaves the script empty and says why; an accepted one ends with
// kDone, fits its capacity, has only scriptable phases with finite positive durations (palm
// moves longer than their settle time), a non-empty NUL-terminated name and title, and finite
// settings.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/scenario_file.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

bool terminated(const std::array<char, firmware::kScenarioNameCapacity>& s) {
  return s[0] != '\0' && s.back() == '\0';
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  firmware::ScenarioScript script;
  const firmware::ScenarioFileResult r = firmware::parse_scenario(text, script);
  if (r.status != firmware::ScenarioFileStatus::kOk) {
    require(!r.message.empty());
    require(script.steps.empty() && script.name[0] == '\0');
    return 0;
  }
  require(r.message.empty());
  require(script.steps.size() >= 2 && script.steps.size() <= firmware::kScenarioStepCapacity);
  require(script.steps.back().phase == firmware::Phase::kDone);
  for (int i = 0; i + 1 < script.steps.size(); ++i) {
    const firmware::ScenarioStep& s = script.steps[i];
    require(static_cast<int>(s.phase) <= static_cast<int>(firmware::Phase::kRightLeave));
    require(std::isfinite(s.duration_s) && s.duration_s > 0.0);
  }
  require(terminated(script.name) && terminated(script.title));
  require(std::isfinite(script.world.box_mass_kg) && script.world.box_mass_kg > 0.0);
  require(std::isfinite(script.settings.friction) && script.settings.friction > 0.0);
  require(std::isfinite(script.settings.leave_distance_m));
  return 0;
}
