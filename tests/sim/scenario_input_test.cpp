// Scenario texts that are not JSON a double can hold (docs/reliability.md "Bad input"): numbers
// beyond the double range, deep nesting, oversized texts. Only ScenarioError may leave
// parseScenario/loadScenario, naming the key where the problem is.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "domo/sim/scenario.hpp"

using namespace domo::sim;

namespace {

void expectScenarioError(const std::string& text, const std::string& key, const std::string& reason) {
  try {
    parseScenario(text, "bad.json");
    ADD_FAILURE() << "no error for " << text.substr(0, 200);
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "escaped as another type: " << e.what();
  }
}

TEST(ScenarioInput, NumbersBeyondTheDoubleRangeNameTheirKey) {
  // 1e400 used to escape as nlohmann::json::out_of_range (406) instead of ScenarioError.
  expectScenarioError(R"({"seed": 1e400})", "seed", "number overflow parsing '1e400'");
  expectScenarioError(R"({"objects": [{"name": "b", "kind": "bottle", "diameter": 1e400}]})", "objects[0].diameter",
                      "number overflow");
  expectScenarioError(
      R"({"objects": [{"name": "a", "kind": "mug"}, {"name": "b", "kind": "bottle", "position": [0.5, 0, -1e999]}]})",
      "objects[1].position[2]", "number overflow");
  expectScenarioError(R"({"person": {"script": [{"action": "wait"}, {"action": "wave", "duration": -2e308}]}})",
                      "person.script[1].duration", "number overflow");
  // within the double range the reader's own range checks apply
  expectScenarioError(R"({"objects": [{"name": "b", "kind": "bottle", "diameter": 1e308}]})", "objects[0].diameter",
                      "must be in");
}

TEST(ScenarioInput, MalformedNestedAndOversizedTexts) {
  expectScenarioError(R"({"table": {"position": [0.8, 0,)", "table.position[2]", "invalid JSON");
  expectScenarioError("{\"table\": " + std::string(100000, '[') + std::string(100000, ']') + "}", "",
                      "nested more than 128 deep");
  std::string big = R"({"name": ")" + std::string(kMaxScenarioBytes, 'x') + R"("})";
  expectScenarioError(big, "", "is more than the limit of 16777216");
}

TEST(ScenarioInput, OversizedFileIsRefusedBeforeReading) {
  const std::string path = (std::filesystem::temp_directory_path() / "domo_scenario_sparse.json").string();
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp(static_cast<std::streamoff>(kMaxScenarioBytes));
    out.put(' ');
  }
  try {
    loadScenario(path);
    ADD_FAILURE() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.reason().find("16777217 bytes is more than the limit"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
