// The scenario file reader (firmware/scenario_file.hpp): the shipped files parse to the
// paper's values, and every kind of bad file is refused with a message naming the field.
// The files are edited with nlohmann-json (the reader's library, used here only to write).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "firmware/scenario_file.hpp"

namespace {

using firmware::Phase;
using firmware::ScenarioFileStatus;
using firmware::ScenarioScript;
using Json = nlohmann::json;

Json shipped(const char* name) {
  std::ifstream in(firmware::scenario_file_path(name));
  EXPECT_TRUE(in.good()) << firmware::scenario_file_path(name);
  std::stringstream text;
  text << in.rdbuf();
  return Json::parse(text.str());
}

firmware::ScenarioFileResult parse(const Json& j, ScenarioScript& out) {
  return firmware::parse_scenario(j.dump(), out);
}

// The message of a refused file starts with the field's path.
void expect_bad_field(const Json& j, const std::string& field) {
  ScenarioScript s;
  const firmware::ScenarioFileResult r = parse(j, s);
  EXPECT_EQ(r.status, ScenarioFileStatus::kBadField) << field;
  EXPECT_EQ(r.message.rfind(field + ":", 0), 0u) << r.message;
  EXPECT_EQ(s.steps.size(), 0) << "a refused file leaves the script empty";
}

TEST(ScenarioFile, ShippedFilesHaveThePapersValues) {
  ScenarioScript hand, box, light;
  ASSERT_EQ(firmware::load_scenario("force-regulation", hand).status, ScenarioFileStatus::kOk);
  ASSERT_EQ(firmware::load_scenario("push-box", box).status, ScenarioFileStatus::kOk);
  ASSERT_EQ(firmware::load_scenario("push-light-box", light).status, ScenarioFileStatus::kOk);
  // Section V: 50 N alone, cosine down to 17 N; 37.5 N and 26 N with the box (15.6 N
  // on the light one, below); 12.5 / 7.5 kg.
  EXPECT_EQ(hand.settings.right_hand_force_N, 50.0);
  EXPECT_EQ(hand.settings.cosine_min_force_N, 17.0);
  EXPECT_EQ(box.settings.right_hand_force_N, 37.5);
  EXPECT_EQ(box.settings.box_force_N, 26.0);
  EXPECT_EQ(box.world.box_mass_kg, 12.5);
  EXPECT_EQ(light.world.box_mass_kg, 7.5);
  EXPECT_EQ(box.settings.push_distance_m, 0.15);
  EXPECT_EQ(box.settings.table_height_m, 0.70);
  // The reader appends kDone; 9 and 16 scripted phases.
  ASSERT_EQ(hand.steps.size(), 10);
  ASSERT_EQ(box.steps.size(), 17);
  EXPECT_EQ(hand.steps.back().phase, Phase::kDone);
  EXPECT_EQ(hand.steps[5].phase, Phase::kRightCosine);
  EXPECT_EQ(box.steps[9].phase, Phase::kPush);
  EXPECT_EQ(box.steps[9].duration_s, 3.0);
  EXPECT_STREQ(box.name.data(), "push-box");
  // The light box's left target: 26 N scaled by the box weight (7.5 / 12.5), below its sliding
  // friction (scenario.hpp, box_force_N).
  EXPECT_EQ(light.settings.box_force_N, 26.0 * 7.5 / 12.5);
  // Otherwise the two box scenarios differ only in the box's mass.
  light.settings.box_force_N = box.settings.box_force_N;
  EXPECT_EQ(std::memcmp(&light.settings, &box.settings, sizeof box.settings), 0);
}

TEST(ScenarioFile, EverySettingIsRequiredAndUsed) {
  const Json base = shipped("push-box");
  ScenarioScript reference;
  ASSERT_EQ(parse(base, reference).status, ScenarioFileStatus::kOk);
  ASSERT_EQ(base["settings"].size(), 41u);
  for (auto it = base["settings"].begin(); it != base["settings"].end(); ++it) {
    Json j = base;
    j["settings"].erase(it.key());
    expect_bad_field(j, "settings." + it.key());
    // A changed value changes the settings (each key lands in a field).
    j = base;
    j["settings"][it.key()] = it.value().get<double>() + 0.125;
    ScenarioScript changed;
    ASSERT_EQ(parse(j, changed).status, ScenarioFileStatus::kOk) << it.key();
    EXPECT_NE(std::memcmp(&changed.settings, &reference.settings, sizeof reference.settings), 0)
        << it.key();
  }
}

TEST(ScenarioFile, BadFilesNameTheField) {
  const Json base = shipped("force-regulation");
  Json j = base;
  j.erase("world");
  expect_bad_field(j, "world");
  j = base;
  j["extra"] = 1;
  expect_bad_field(j, "extra");
  j = base;
  j["world"]["box_mass_kg"] = -1.0;
  expect_bad_field(j, "world.box_mass_kg");
  j = base;
  j["world"]["box_mass_kg"] = "heavy";
  expect_bad_field(j, "world.box_mass_kg");
  j = base;
  j["settings"]["friction"] = 0.0;
  expect_bad_field(j, "settings.friction");
  j = base;
  j["settings"]["gain"] = 1.0;
  expect_bad_field(j, "settings.gain");
  j = base;
  j["settings"]["cosine_min_force_N"] = 60.0;  // above the 50 N target
  expect_bad_field(j, "settings.cosine_min_force_N");
  j = base;
  j["phases"][2]["phase"] = "jump";
  expect_bad_field(j, "phases[2].phase");
  j = base;
  j["phases"][2]["phase"] = "done";  // appended by the reader, not scriptable
  expect_bad_field(j, "phases[2].phase");
  j = base;
  j["phases"][3]["phase"] = "safe_hold";
  expect_bad_field(j, "phases[3].phase");
  j = base;
  j["phases"][1]["duration_s"] = 0.5;  // an approach must outlast its 0.5 s settle
  expect_bad_field(j, "phases[1].duration_s");
  j = base;
  j["phases"][0]["duration_s"] = 0.0;
  expect_bad_field(j, "phases[0].duration_s");
  j = base;
  j["phases"][0]["speed"] = 1.0;
  expect_bad_field(j, "phases[0].speed");
  j = base;
  j["phases"] = Json::array();
  expect_bad_field(j, "phases");
  j = base;
  for (int i = 0; i < 23; ++i) j["phases"].push_back(base["phases"][0]);  // 32: no room for done
  expect_bad_field(j, "phases");
  j = base;
  j["name"] = "../escape";
  expect_bad_field(j, "name");
  j = base;
  j["name"] = std::string(48, 'a');
  expect_bad_field(j, "name");
  j = base;
  j["title"] = "tab\there";
  expect_bad_field(j, "title");

  ScenarioScript s;
  EXPECT_EQ(firmware::parse_scenario("{\"name\": ", s).status, ScenarioFileStatus::kBadJson);
  EXPECT_EQ(firmware::parse_scenario("[]", s).status, ScenarioFileStatus::kBadField);
  const firmware::ScenarioFileResult missing =
      firmware::read_scenario_file("/nonexistent/scenario.json", s);
  EXPECT_EQ(missing.status, ScenarioFileStatus::kUnreadable);
  EXPECT_EQ(missing.message.rfind("/nonexistent/scenario.json:", 0), 0u);
}

TEST(ScenarioFile, NamesAndPaths) {
  EXPECT_NE(firmware::scenario_file_path("push-box").find("/scenarios/push-box.json"),
            std::string::npos);
  EXPECT_EQ(firmware::scenario_file_path("my/file"), "my/file");
  EXPECT_EQ(firmware::scenario_file_path("local.json"), "local.json");
}

}  // namespace
