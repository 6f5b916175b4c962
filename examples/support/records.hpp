#pragma once
// Per-trial JSON records (trials.hpp) as JSON values in trial order, for the reports made from them.
#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace domo::examples {

/// Parses each record line and sorts them by their "trial" field (nlohmann::json::parse_error names
/// the bad line's problem; a record without "trial" throws nlohmann's out_of_range).
inline std::vector<nlohmann::json> parseRecords(const std::vector<std::string>& lines) {
  std::vector<nlohmann::json> recs;
  recs.reserve(lines.size());
  for (const std::string& l : lines) recs.push_back(nlohmann::json::parse(l));
  std::sort(recs.begin(), recs.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.at("trial").get<int>() < b.at("trial").get<int>();
  });
  return recs;
}

}  // namespace domo::examples
