#pragma once
// Internal to domo::learning: reads a model file written by one of the learners' save() — opens it,
// parses the JSON and checks the format tag and the version, naming the file, the key and the problem
// (ModelError) when any of that fails.
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "domo/learning/support_vector_regressor.hpp"

namespace domo::learning::detail {

inline nlohmann::json readModelFile(const std::string& path, const std::string& format, int version = 1) {
  using json = nlohmann::json;
  std::ifstream in(path);
  if (!in) throw ModelError(path, "<file>", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw ModelError(path, "<json>", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw ModelError(path, "<json>", "must be a JSON object");
  if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != format) {
    throw ModelError(path, "format", "must be \"" + format + "\"");
  }
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != version) {
    throw ModelError(path, "version", "must be " + std::to_string(version));
  }
  return j;
}

}  // namespace domo::learning::detail
