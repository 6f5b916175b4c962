#pragma once
// Internal to domo::learning: reads a model file written by one of the learners' save() — opens it,
// parses the JSON and checks the format tag and the version, naming the file, the key and the problem
// (ModelError) when any of that fails. guardJson() runs a loader's reading of the parsed document so
// that an nlohmann exception it missed still leaves as a ModelError.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "../common/json_input.hpp"
#include "domo/learning/support_vector_regressor.hpp"

namespace domo::learning::detail {

/// Model files larger than this are refused before reading (the shipped ones are below 1 MB).
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{64} << 20;

inline nlohmann::json readModelFile(const std::string& path, const std::string& format, int version = 1) {
  using json = nlohmann::json;
  std::ifstream in(path);
  if (!in) throw ModelError(path, "<file>", "cannot open file");
  std::error_code ec;
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxModelFileBytes) {
    throw ModelError(path, "<file>",
                     std::to_string(bytes) + " bytes is more than the limit of " + std::to_string(kMaxModelFileBytes));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = domo::detail::parseJson(ss.str());
  } catch (const domo::detail::JsonInputError& e) {
    throw ModelError(path, e.key.empty() ? "<json>" : e.key, "malformed JSON: " + e.problem);
  }
  if (!j.is_object()) throw ModelError(path, "<json>", "must be a JSON object");
  if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != format) {
    throw ModelError(path, "format", "must be \"" + format + "\"");
  }
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<std::int64_t>() != version) {
    throw ModelError(path, "version", "must be " + std::to_string(version));
  }
  return j;
}

/// f(), with any nlohmann::json exception turned into ModelError(path, "<json>", ...).
template <typename F>
auto guardJson(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(path, "<json>", std::string("unexpected JSON content: ") + e.what());
  }
}

}  // namespace domo::learning::detail
