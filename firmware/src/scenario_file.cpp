#include "firmware/scenario_file.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hrp4/data_dir.hpp"

namespace firmware {
namespace {

using Json = nlohmann::json;

// What a settings value must satisfy besides being finite.
enum class Range : uint8_t { kAny, kNonNegative, kPositive };

struct SettingField {
  const char* key;
  double ScenarioSettings::*member;
  Range range;
};

// The file's "settings" keys: ScenarioSettings' fields under their own names.
constexpr SettingField kSettingFields[] = {
    {"table_height_m", &ScenarioSettings::table_height_m, Range::kPositive},
    {"right_x_m", &ScenarioSettings::right_x_m, Range::kAny},
    {"right_y_m", &ScenarioSettings::right_y_m, Range::kAny},
    {"box_side_x_m", &ScenarioSettings::box_side_x_m, Range::kAny},
    {"box_y_m", &ScenarioSettings::box_y_m, Range::kAny},
    {"box_z_m", &ScenarioSettings::box_z_m, Range::kPositive},
    {"approach_offset_m", &ScenarioSettings::approach_offset_m, Range::kNonNegative},
    {"box_standoff_m", &ScenarioSettings::box_standoff_m, Range::kNonNegative},
    {"descend_speed_mps", &ScenarioSettings::descend_speed_mps, Range::kPositive},
    {"descend_contact_speed_mps", &ScenarioSettings::descend_contact_speed_mps, Range::kPositive},
    {"descend_slow_band_m", &ScenarioSettings::descend_slow_band_m, Range::kNonNegative},
    {"descend_overtravel_m", &ScenarioSettings::descend_overtravel_m, Range::kNonNegative},
    {"contact_detect_N", &ScenarioSettings::contact_detect_N, Range::kPositive},
    {"right_hand_force_N", &ScenarioSettings::right_hand_force_N, Range::kPositive},
    {"cosine_min_force_N", &ScenarioSettings::cosine_min_force_N, Range::kNonNegative},
    {"cosine_period_s", &ScenarioSettings::cosine_period_s, Range::kPositive},
    {"box_force_N", &ScenarioSettings::box_force_N, Range::kPositive},
    {"push_distance_m", &ScenarioSettings::push_distance_m, Range::kNonNegative},
    {"push_duration_s", &ScenarioSettings::push_duration_s, Range::kPositive},
    {"bound_factor", &ScenarioSettings::bound_factor, Range::kPositive},
    {"friction", &ScenarioSettings::friction, Range::kPositive},
    {"foot_friction", &ScenarioSettings::foot_friction, Range::kPositive},
    {"admittance_mps_per_N", &ScenarioSettings::admittance_mps_per_N, Range::kPositive},
    {"com_admittance_gain", &ScenarioSettings::com_admittance_gain, Range::kPositive},
    {"push_feedback_per_s", &ScenarioSettings::push_feedback_per_s, Range::kNonNegative},
    {"push_max_velocity_mps", &ScenarioSettings::push_max_velocity_mps, Range::kPositive},
    {"ramp_out_region_lead_s", &ScenarioSettings::ramp_out_region_lead_s, Range::kNonNegative},
    {"recentre_duration_s", &ScenarioSettings::recentre_duration_s, Range::kPositive},
    {"recentre_forward_offset_m", &ScenarioSettings::recentre_forward_offset_m, Range::kAny},
    {"recentre_stiffness", &ScenarioSettings::recentre_stiffness, Range::kNonNegative},
    {"recentre_damping", &ScenarioSettings::recentre_damping, Range::kNonNegative},
    {"recentre_weight", &ScenarioSettings::recentre_weight, Range::kPositive},
    {"safe_recentre_s", &ScenarioSettings::safe_recentre_s, Range::kPositive},
    {"safe_release_s", &ScenarioSettings::safe_release_s, Range::kPositive},
    {"safe_retreat_m", &ScenarioSettings::safe_retreat_m, Range::kNonNegative},
    {"safe_hold_s", &ScenarioSettings::safe_hold_s, Range::kNonNegative},
    {"com_damping_per_s", &ScenarioSettings::com_damping_per_s, Range::kNonNegative},
    {"com_damping_weight", &ScenarioSettings::com_damping_weight, Range::kPositive},
    {"frame_stiffness", &ScenarioSettings::frame_stiffness, Range::kNonNegative},
    {"frame_damping", &ScenarioSettings::frame_damping, Range::kNonNegative},
    {"leave_distance_m", &ScenarioSettings::leave_distance_m, Range::kNonNegative},
};

ScenarioFileResult bad(std::string field, const char* what) {
  return {ScenarioFileStatus::kBadField, field + ": " + what};
}

// The keys of `object` must be exactly `keys`.
template <std::size_t N>
ScenarioFileResult check_keys(const Json& object, const std::string& where,
                              const char* const (&keys)[N]) {
  for (const char* key : keys)
    if (object.find(key) == object.end()) return bad(where + key, "missing");
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const char* key : keys) known = known || it.key() == key;
    if (!known) return bad(where + it.key(), "unknown key");
  }
  return {};
}

ScenarioFileResult read_number(const Json& value, const std::string& field, Range range,
                               double* out) {
  if (!value.is_number()) return bad(field, "expected a number");
  const double v = value.get<double>();
  if (!std::isfinite(v)) return bad(field, "expected a finite number");
  if (range == Range::kNonNegative && !(v >= 0.0)) return bad(field, "expected a number >= 0");
  if (range == Range::kPositive && !(v > 0.0)) return bad(field, "expected a number > 0");
  *out = v;
  return {};
}

// Into a NUL-terminated fixed array; `file_name`: only [A-Za-z0-9._-] (it names the log file).
ScenarioFileResult read_text(const Json& value, const std::string& field, bool file_name,
                             std::array<char, kScenarioNameCapacity>& out) {
  if (!value.is_string()) return bad(field, "expected a string");
  const std::string& s = value.get_ref<const std::string&>();
  if (s.empty() || s.size() >= out.size()) return bad(field, "expected 1 to 47 characters");
  for (const char c : s) {
    const bool ok = file_name ? (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' ||
                                 c == '_' || c == '-')
                              : (c >= 0x20 && c < 0x7f);
    if (!ok)
      return bad(field, file_name ? "expected only letters, digits, '.', '_' and '-'"
                                  : "expected printable ASCII");
  }
  if (file_name && (s == "." || s == "..")) return bad(field, "not a file name");
  out.fill('\0');
  s.copy(out.data(), s.size());
  return {};
}

bool is_move(Phase p) {
  return p == Phase::kRightApproach || p == Phase::kRightDescend || p == Phase::kRightLeave ||
         p == Phase::kLeftApproach || p == Phase::kLeftDescend || p == Phase::kLeftLeave;
}

ScenarioFileResult read_phases(const Json& phases, ScenarioScript& out) {
  if (!phases.is_array()) return bad("phases", "expected an array");
  if (phases.empty()) return bad("phases", "expected at least one phase");
  if (phases.size() >= static_cast<std::size_t>(kScenarioStepCapacity))
    return bad("phases", "more than 31 phases");
  constexpr auto kLastScriptable = static_cast<std::size_t>(Phase::kRightLeave);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string where = "phases[" + std::to_string(i) + "].";
    const Json& item = phases[i];
    if (!item.is_object()) return bad("phases[" + std::to_string(i) + "]", "expected an object");
    static constexpr const char* kKeys[] = {"phase", "duration_s"};
    if (ScenarioFileResult r = check_keys(item, where, kKeys); r.status != ScenarioFileStatus::kOk)
      return r;
    const Json& name = item["phase"];
    if (!name.is_string()) return bad(where + "phase", "expected a string");
    std::size_t p = 0;
    while (p <= kLastScriptable && kPhaseNames[p] != name.get_ref<const std::string&>()) ++p;
    if (p > kLastScriptable)
      return bad(where + "phase", "expected a scriptable phase name (stand ... right_leave)");
    ScenarioStep step;
    step.phase = static_cast<Phase>(p);
    if (ScenarioFileResult r = read_number(item["duration_s"], where + "duration_s",
                                           Range::kPositive, &step.duration_s);
        r.status != ScenarioFileStatus::kOk)
      return r;
    if (is_move(step.phase) && !(step.duration_s > kMoveSettle_s))
      return bad(where + "duration_s", "a palm move lasts more than 0.5 s");
    (void)out.steps.push_back(step);
  }
  (void)out.steps.push_back(ScenarioStep{Phase::kDone, 0.0});
  return {};
}

ScenarioFileResult parse_into(const Json& root, ScenarioScript& out) {
  if (!root.is_object()) return bad("(top level)", "expected an object");
  static constexpr const char* kKeys[] = {"name", "title", "world", "phases", "settings"};
  if (ScenarioFileResult r = check_keys(root, "", kKeys); r.status != ScenarioFileStatus::kOk)
    return r;
  if (ScenarioFileResult r = read_text(root["name"], "name", true, out.name);
      r.status != ScenarioFileStatus::kOk)
    return r;
  if (ScenarioFileResult r = read_text(root["title"], "title", false, out.title);
      r.status != ScenarioFileStatus::kOk)
    return r;

  const Json& world = root["world"];
  if (!world.is_object()) return bad("world", "expected an object");
  static constexpr const char* kWorldKeys[] = {"box_mass_kg"};
  if (ScenarioFileResult r = check_keys(world, "world.", kWorldKeys);
      r.status != ScenarioFileStatus::kOk)
    return r;
  if (ScenarioFileResult r = read_number(world["box_mass_kg"], "world.box_mass_kg",
                                         Range::kPositive, &out.world.box_mass_kg);
      r.status != ScenarioFileStatus::kOk)
    return r;

  if (ScenarioFileResult r = read_phases(root["phases"], out); r.status != ScenarioFileStatus::kOk)
    return r;

  const Json& settings = root["settings"];
  if (!settings.is_object()) return bad("settings", "expected an object");
  for (const SettingField& f : kSettingFields) {
    const auto it = settings.find(f.key);
    if (it == settings.end()) return bad(std::string("settings.") + f.key, "missing");
    if (ScenarioFileResult r =
            read_number(*it, std::string("settings.") + f.key, f.range, &(out.settings.*f.member));
        r.status != ScenarioFileStatus::kOk)
      return r;
  }
  for (auto it = settings.begin(); it != settings.end(); ++it) {
    bool known = false;
    for (const SettingField& f : kSettingFields) known = known || it.key() == f.key;
    if (!known) return bad("settings." + it.key(), "unknown key");
  }
  if (out.settings.cosine_min_force_N > out.settings.right_hand_force_N)
    return bad("settings.cosine_min_force_N", "expected at most right_hand_force_N");
  return {};
}

}  // namespace

const char* to_string(ScenarioFileStatus status) {
  switch (status) {
    case ScenarioFileStatus::kOk:
      return "ok";
    case ScenarioFileStatus::kUnreadable:
      return "unreadable";
    case ScenarioFileStatus::kBadJson:
      return "not JSON";
    case ScenarioFileStatus::kBadField:
      return "bad field";
  }
  return "unknown";
}

ScenarioFileResult parse_scenario(std::string_view json_text, ScenarioScript& out) {
  out = ScenarioScript{};
  // No exceptions: a syntax error gives a discarded value.
  const Json root = Json::parse(json_text.begin(), json_text.end(), nullptr,
                                /*allow_exceptions=*/false);
  if (root.is_discarded()) return {ScenarioFileStatus::kBadJson, "not valid JSON"};
  ScenarioFileResult r = parse_into(root, out);
  if (r.status != ScenarioFileStatus::kOk) out = ScenarioScript{};
  return r;
}

ScenarioFileResult read_scenario_file(const std::string& path, ScenarioScript& out) {
  out = ScenarioScript{};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {ScenarioFileStatus::kUnreadable, path + ": cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return {ScenarioFileStatus::kUnreadable, path + ": read error"};
  ScenarioFileResult r = parse_scenario(text.str(), out);
  if (r.status != ScenarioFileStatus::kOk) r.message = path + ": " + r.message;
  return r;
}

std::string scenario_file_path(std::string_view name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string_view::npos ||
      (name_or_path.size() >= 5 && name_or_path.substr(name_or_path.size() - 5) == ".json");
  if (is_path) return std::string(name_or_path);
  return hrp4::data_path("scenarios/" + std::string(name_or_path) + ".json");
}

ScenarioFileResult load_scenario(std::string_view name_or_path, ScenarioScript& out) {
  return read_scenario_file(scenario_file_path(name_or_path), out);
}

}  // namespace firmware
