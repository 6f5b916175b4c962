// Scenario files: parsing, defaults and validation errors that name the file, the key and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "domo/core/data_path.hpp"
#include "domo/sim/scenario.hpp"

using namespace domo;
using namespace domo::sim;

namespace {

/// Expects parseScenario(text) to throw a ScenarioError for `key` whose reason contains `reason`.
void expectError(const std::string& text, const std::string& key, const std::string& reason) {
  try {
    parseScenario(text, "bad.json");
    ADD_FAILURE() << "no error for " << text;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json: " + key), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Scenario, MinimalFileTakesTheDefaults) {
  const Scenario s = parseScenario("{}", "min.json");
  EXPECT_EQ(s.source, "min.json");
  EXPECT_TRUE(s.table.enabled);
  EXPECT_TRUE(s.shelf.enabled);
  EXPECT_FALSE(s.person.enabled);  // no "person" key: nobody there
  EXPECT_TRUE(s.objects.empty());
  EXPECT_DOUBLE_EQ(s.robot.base_height, 0.9);
  EXPECT_EQ(s.lighting.preset, LightingPreset::day);
}

TEST(Scenario, ParsesObjectsWithKindDefaults) {
  const Scenario s = parseScenario(R"({
    "objects": [
      {"name": "b1", "kind": "bottle", "diameter": 0.045, "length": 0.12, "position": [0.5, 0.1, -0.06]},
      {"name": "mug", "kind": "mug"},
      {"name": "crackers", "kind": "cracker_box", "size": [0.15, 0.05, 0.2], "mass": 0.2}
    ]})");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_DOUBLE_EQ(s.objects[0].diameter, 0.045);
  EXPECT_DOUBLE_EQ(s.objects[0].length, 0.12);
  EXPECT_DOUBLE_EQ(s.objects[0].position.z(), -0.06);
  const ObjectSpec mug = objectDefaults(ObjectKind::mug);
  EXPECT_DOUBLE_EQ(s.objects[1].diameter, mug.diameter);
  EXPECT_DOUBLE_EQ(s.objects[1].mass, mug.mass);
  EXPECT_EQ(s.objects[2].kind, ObjectKind::cracker_box);
  EXPECT_DOUBLE_EQ(s.objects[2].size.y(), 0.05);
  EXPECT_DOUBLE_EQ(s.objects[2].mass, 0.2);
  EXPECT_TRUE(isContainer(ObjectKind::mug));
  EXPECT_FALSE(isContainer(ObjectKind::bottle));
}

TEST(Scenario, EveryKindRoundTripsByName) {
  for (ObjectKind k : {ObjectKind::bottle, ObjectKind::paper_cup, ObjectKind::bowl, ObjectKind::mug, ObjectKind::jar,
                       ObjectKind::mixing_spoon, ObjectKind::small_spoon, ObjectKind::paint_brush,
                       ObjectKind::paint_roller, ObjectKind::hose, ObjectKind::box, ObjectKind::cracker_box}) {
    const auto back = objectKindFromString(toString(k));
    ASSERT_TRUE(back.has_value()) << toString(k);
    EXPECT_EQ(*back, k);
    const ObjectSpec d = objectDefaults(k);
    EXPECT_GT(d.mass, 0.0) << toString(k);
  }
  EXPECT_FALSE(objectKindFromString("teapot").has_value());
}

TEST(Scenario, ThesisBottleRangeIsTheDefault) {
  // §7.3, §8.3: bottles 40-75 mm in diameter, 100-200 mm long.
  const ObjectSpec b = objectDefaults(ObjectKind::bottle);
  EXPECT_GE(b.diameter, 0.04);
  EXPECT_LE(b.diameter, 0.075);
  EXPECT_GE(b.length, 0.10);
  EXPECT_LE(b.length, 0.20);
}

TEST(Scenario, PersonScriptParses) {
  const Scenario s = parseScenario(R"({
    "objects": [{"name": "bottle", "kind": "bottle", "held_by": "person_right"}],
    "person": {"position": [1.1, 0.2, 0], "script": [
      {"action": "say", "text": "domo take", "at": 1.5},
      {"action": "hand_over", "object": "bottle", "orientation_error_deg": 12, "press_force": [3, 5],
       "press_time": [0.25, 0.5], "presentation_error_deg": 15},
      {"action": "wave", "hand": "left", "duration": 3, "frequency": 2},
      {"action": "wander", "area_min": [0.9, -0.5, 0], "area_max": [1.4, 0.5, 0], "duration": 5}
    ]}})");
  ASSERT_TRUE(s.person.enabled);
  ASSERT_EQ(s.person.script.size(), 4u);
  EXPECT_EQ(s.person.script[0].type, PersonAction::Type::say);
  ASSERT_TRUE(s.person.script[0].at.has_value());
  EXPECT_DOUBLE_EQ(*s.person.script[0].at, 1.5);
  EXPECT_EQ(s.person.script[1].type, PersonAction::Type::hand_over);
  EXPECT_DOUBLE_EQ(s.person.script[1].orientation_error_deg, 12.0);
  EXPECT_DOUBLE_EQ(s.person.script[1].press_force[0], 3.0);
  EXPECT_DOUBLE_EQ(s.person.script[1].press_force[1], 5.0);
  EXPECT_DOUBLE_EQ(s.person.script[1].press_time[1], 0.5);
  ASSERT_TRUE(s.person.script[1].presentation_error_deg.has_value());
  EXPECT_DOUBLE_EQ(*s.person.script[1].presentation_error_deg, 15.0);
  EXPECT_FALSE(s.person.script[0].presentation_error_deg.has_value());
  EXPECT_DOUBLE_EQ(s.person.script[0].pull_force[0], 3.0);  // the default range
  EXPECT_DOUBLE_EQ(s.person.script[2].frequency, 2.0);
  EXPECT_EQ(s.person.script[2].hand, "left");
  EXPECT_EQ(s.objects[0].held_by, "person_right");
}

TEST(Scenario, ErrorsNameTheKeyAndTheReason) {
  expectError("{\"tabel\": {}}", "tabel", "unknown key");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"teapot\"}]}", "objects[0].kind", "unknown object kind");
  expectError("{\"objects\": [{\"kind\": \"bottle\"}]}", "objects[0].name", "is required");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\", \"diameter\": 0.5}]}", "objects[0].diameter",
              "must be in");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\", \"position\": [1, 2]}]}", "objects[0].position",
              "array of 3 numbers");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"box\", \"diameter\": 0.1}]}", "objects[0].diameter",
              "not used by a box");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\", \"bend\": 30}]}", "objects[0].bend",
              "only a hose");
  expectError("{\"objects\": [{\"name\": \"h\", \"kind\": \"hose\", \"bend\": 150}]}", "objects[0].bend", "must be in");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\"}, {\"name\": \"b\", \"kind\": \"mug\"}]}",
              "objects[1].name", "duplicate");
  expectError("{\"objects\": [{\"name\": \"right_palm\", \"kind\": \"bottle\"}]}", "objects[0].name", "reserved");
  expectError("{\"person\": {\"script\": [{\"action\": \"dance\"}]}}", "person.script[0].action",
              "unknown person action");
  expectError("{\"person\": {\"script\": [{\"action\": \"hand_over\", \"object\": \"ghost\"}]}}",
              "person.script[0].object", "no object named");
  expectError("{\"person\": {\"script\": [{\"action\": \"say\"}]}}", "person.script[0].text", "is required");
  expectError("{\"person\": {\"script\": [{\"action\": \"wait_held\"}]}}", "person.script[0].object", "is required");
  expectError("{\"person\": {\"script\": [{\"action\": \"wait_released\", \"object\": \"ghost\"}]}}",
              "person.script[0].object", "no object named");
  expectError(
      "{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\"}], \"person\": {\"script\": [{\"action\": "
      "\"hand_over\", \"object\": \"b\", \"press_force\": [5, 2]}]}}",
      "person.script[0].press_force", "min <= max");
  expectError(
      "{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\"}], \"person\": {\"script\": [{\"action\": "
      "\"hand_over\", \"object\": \"b\", \"press_time\": [0.2]}]}}",
      "person.script[0].press_time", "array of 2 numbers");
  expectError("{\"person\": {\"script\": [{\"action\": \"wave\", \"hand\": \"middle\"}]}}", "person.script[0].hand",
              "must be one of");
  expectError("{\"robot\": {\"initial_posture\": {\"right_knee\": 0.1}}}", "robot.initial_posture.right_knee",
              "unknown joint");
  expectError("{\"robot\": {\"script\": [{\"action\": \"posture\"}]}}", "robot.script[0].joints", "is required");
  expectError("{\"lighting\": \"dusk\"}", "lighting", "must be");
  expectError(
      "{\"shelf\": {\"moves\": [{\"time\": 2, \"position\": [0.5, 0.5, 0]}, {\"time\": 1, \"position\": [0.5, 0.5, "
      "0]}]}}",
      "shelf.moves[1].time", "sorted");
  expectError("{\"table\": {\"position\": [0.8, 0, -1.2]}}", "table.position", "below the floor");
  expectError("{\"seed\": -3}", "seed", "non-negative integer");
  expectError("{\"external_view\": {\"position\": [1, 1, 1], \"target\": [1, 1, 1]}}", "external_view.target",
              "must differ");
  expectError("{\"objects\": [{\"name\": \"b\", \"kind\": \"bottle\", \"held_by\": \"person_right\"}]}",
              "objects[0].held_by", "no person");
}

TEST(Scenario, InvalidJsonNamesTheFile) {
  try {
    parseScenario("{\"objects\": [", "broken.json");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "broken.json");
    EXPECT_NE(e.reason().find("invalid JSON"), std::string::npos);
  }
}

TEST(Scenario, MissingFileIsAClearError) {
  try {
    loadScenario("/nonexistent/scenario.json");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scenario.json");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

TEST(Scenario, ShippedScenariosLoad) {
  const std::filesystem::path dir = dataPath("sim/scenarios");
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW(loadScenario(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}
