// Model files that are not models (docs/reliability.md "Bad input"): numbers no double holds,
// nesting, integer versions that wrap, sizes that would allocate more than the file holds. Each
// edit of a shipped model must fail as learning::ModelError naming the file and the key — never as
// an nlohmann exception or std::bad_alloc.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "domo/core/data_path.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/support_vector_regressor.hpp"

namespace domo::learning {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

template <typename Load>
void expectModelError(const std::string& name, const std::string& content, Load load, const std::string& key,
                      const std::string& problem_part) {
  const std::string path = (std::filesystem::temp_directory_path() / ("domo_bad_model_" + name)).string();
  { std::ofstream(path) << content; }
  try {
    load(path);
    ADD_FAILURE() << name << ": loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file(), path) << name;
    EXPECT_EQ(e.key(), key) << name << ": " << e.what();
    EXPECT_NE(e.problem().find(problem_part), std::string::npos) << name << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": escaped as another type: " << e.what();
  }
  std::remove(path.c_str());
}

const auto loadSvr = [](const std::string& p) { SupportVectorRegressor::load(p); };
const auto loadForce = [](const std::string& p) { ContactForceModel::load(p); };

TEST(BadModelInput, SvrNumbersTooLargeForADoubleNameTheirKey) {
  const std::string svr = readText(dataPath("learning/contact_gv.json"));
  // 1e400 used to escape as nlohmann::json::out_of_range (406, number overflow)
  expectModelError("gamma.json", replaced(svr, "\"gamma\": 0.1", "\"gamma\": 1e400"), loadSvr, "gamma",
                   "number overflow");
  expectModelError("sv.json", replaced(svr, "-1.2355254888534546", "-1e400"), loadSvr, "support_vectors[0][0]",
                   "number overflow");
  expectModelError("coef.json", replaced(svr, "\"coefficients\": [\n  1.0", "\"coefficients\": [\n  1.0e999"), loadSvr,
                   "coefficients[0]", "number overflow");
  expectModelError("prov.json", replaced(svr, "\"train_rmse\": ", "\"train_rmse\": 1e400, \"x\": "), loadSvr,
                   "provenance.train_rmse", "number overflow");
}

TEST(BadModelInput, ContactModelNumbersTooLargeForADoubleNameTheirKey) {
  const std::string force = readText(dataPath("learning/contact_force.json"));
  expectModelError("threshold.json", replaced(force, "0.4702977511761838", "4e308"), loadForce, "threshold[2]",
                   "number overflow");
  expectModelError("counts.json", replaced(force, "\"counts\": [\n    0.0", "\"counts\": [\n    -1e400"), loadForce,
                   "contact[0].counts[0]", "number overflow");
}

TEST(BadModelInput, MalformedAndDeeplyNestedJson) {
  expectModelError("truncated.json", "{\"format\": ", loadSvr, "format", "malformed JSON");
  expectModelError("garbage.json", "\x01\x02", loadSvr, "<json>", "malformed JSON");
  expectModelError("deep.json", "{\"format\": " + std::string(1000, '[') + std::string(1000, ']') + "}", loadSvr,
                   "<json>", "nested more than 128 deep");
}

TEST(BadModelInput, AVersionThatWrapsInAnIntIsNotVersion1) {
  // 2^32 + 1 is 1 when cast to a 32-bit int
  const std::string svr = readText(dataPath("learning/contact_gv.json"));
  expectModelError("version.json", replaced(svr, "\"version\": 1", "\"version\": 4294967297"), loadSvr, "version",
                   "must be 1");
}

TEST(BadModelInput, SizesAreCheckedBeforeAllocating) {
  // 200 000 inputs and 200 000 empty support vectors (1.2 MB of text) asked for a 200 000 × 200 000
  // matrix (320 GB, std::bad_alloc) before the rows were checked.
  std::string t = R"({"format": "domo-svr", "version": 1, "kernel": "rbf", "gamma": 1, "rho": 0, "input_mean": [)";
  const int n = 200000;
  for (int i = 0; i < n; ++i) t += i ? ",0" : "0";
  t += R"(], "input_scale": [)";
  for (int i = 0; i < n; ++i) t += i ? ",1" : "1";
  t += R"(], "coefficients": [)";
  for (int i = 0; i < n; ++i) t += i ? ",1" : "1";
  t += R"(], "support_vectors": [)";
  for (int i = 0; i < n; ++i) t += i ? ",[]" : "[]";
  t += "]}";
  expectModelError("huge.json", t, loadSvr, "support_vectors[0]", "has 0 entries, expected 200000");
}

TEST(BadModelInput, OversizedFileIsRefusedBeforeReading) {
  const std::string path = (std::filesystem::temp_directory_path() / "domo_bad_model_sparse.json").string();
  {
    std::ofstream out(path, std::ios::binary);
    out.seekp(std::streamoff{64} << 20);  // sparse: 64 MiB + 1 byte
    out.put(' ');
  }
  try {
    SupportVectorRegressor::load(path);
    ADD_FAILURE() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.key(), "<file>");
    EXPECT_NE(e.problem().find("67108865 bytes is more than the limit of 67108864"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace domo::learning
