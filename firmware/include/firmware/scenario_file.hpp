#pragma once
// Scenario files: the JSON form of a ScenarioScript (scenario.hpp), read at configure time
// (allocates; nlohmann-json, the project's one JSON library). The shipped scenarios are
// share/hrp4_balance/scenarios/<name>.json (source: firmware/scenarios/), found at run time
// through hrp4::data_path (models/include/hrp4/data_dir.hpp).
//
//   {
//     "name": "push-box",            // [A-Za-z0-9._-], 1..47 characters: the log's file name
//     "title": "box-push-12.5kg",    // printable, 1..47 characters: log header, summary
//     "world": {"box_mass_kg": 12.5},  // the simulated scene (simulation backend only)
//     "phases": [{"phase": "stand", "duration_s": 1.0}, ...],
//     "settings": {"table_height_m": 0.70, ...}   // every ScenarioSettings field but
//   }                                              // com_admittance (LoopConfig's)
//
// Every key is required and no other key is allowed. Phases: the names of kPhaseNames up to
// "right_leave" ("done" is appended by the reader; the safe phases are not scriptable), at
// most kScenarioStepCapacity - 1 of them, each with a finite duration_s > 0, and > kMoveSettle_s
// for the palm moves (approach, descend, leave). Settings: finite numbers, the ones documented
// as durations, gains, stiffnesses, frictions or forces > 0 (or >= 0, see the table in
// scenario_file.cpp). A bad file is refused with a message that names the file's field.
#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/scenario.hpp"

namespace firmware {

enum class ScenarioFileStatus : uint8_t {
  kOk,
  kUnreadable,  // the file cannot be opened or read
  kBadJson,     // not JSON
  kBadField,    // a key missing, unknown, of the wrong type or out of range (the message names it)
};
[[nodiscard]] const char* to_string(ScenarioFileStatus status);

struct ScenarioFileResult {
  ScenarioFileStatus status = ScenarioFileStatus::kOk;
  std::string message;  // empty when kOk
};

// Parses one scenario from JSON text into `out` (left default-constructed on failure).
[[nodiscard]] ScenarioFileResult parse_scenario(std::string_view json_text, ScenarioScript& out);

// Reads the file at `path` (messages start with the path).
[[nodiscard]] ScenarioFileResult read_scenario_file(const std::string& path, ScenarioScript& out);

// A shipped name (no '/', not ending in ".json": data_path("scenarios/<name>.json")) or a path.
[[nodiscard]] std::string scenario_file_path(std::string_view name_or_path);

// read_scenario_file(scenario_file_path(name_or_path), out).
[[nodiscard]] ScenarioFileResult load_scenario(std::string_view name_or_path, ScenarioScript& out);

}  // namespace firmware
