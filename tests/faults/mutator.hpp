#pragma once
// Seeded mutations of a text file for the loader campaign (loader_mutation_test.cpp): numbers
// replaced by extremes (1e400, NaN, 2^64, ...), bytes flipped to structural characters, spans
// deleted, duplicated or truncated, deep nesting inserted. Deterministic for a seed.
#include <array>
#include <cctype>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "domo/core/random.hpp"

namespace domo::faults {

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  /// One to three mutations of `text`.
  std::string mutate(const std::string& text) {
    std::string s = text;
    const int n = rng_.uniformInt(1, 3);
    for (int i = 0; i < n && !s.empty(); ++i) once(s);
    return s;
  }

 private:
  std::size_t pos(const std::string& s) { return static_cast<std::size_t>(rng_.uniformInt(0, int(s.size()) - 1)); }

  // [begin, end) of every number token ("-1.5e-3", "42").
  static std::vector<std::pair<std::size_t, std::size_t>> numbers(const std::string& s) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < s.size();) {
      const bool start =
          std::isdigit(static_cast<unsigned char>(s[i])) ||
          ((s[i] == '-' || s[i] == '.') && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])));
      if (!start || (i > 0 && (std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '_'))) {
        ++i;
        continue;
      }
      std::size_t j = i + 1;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == 'e' ||
                              s[j] == 'E' || ((s[j] == '-' || s[j] == '+') && (s[j - 1] == 'e' || s[j - 1] == 'E'))))
        ++j;
      out.emplace_back(i, j);
      i = j;
    }
    return out;
  }

  void once(std::string& s) {
    static const std::array<const char*, 22> extremes = {"1e400",
                                                         "-1e400",
                                                         "1e308",
                                                         "-1.7976931348623157e308",
                                                         "nan",
                                                         "NaN",
                                                         "inf",
                                                         "-inf",
                                                         "0",
                                                         "-0",
                                                         "1e-320",
                                                         "4294967297",
                                                         "18446744073709551616",
                                                         "-9223372036854775809",
                                                         "-1",
                                                         "1e9",
                                                         "1e200",
                                                         "-1e200",
                                                         "1.5.3",
                                                         "",
                                                         "0x10",
                                                         "1e"};
    static const char structural[] = "{}[]<>\"',:/= \n-.e0123456789";
    switch (rng_.uniformInt(0, 6)) {
      case 0:
      case 1: {  // a number becomes an extreme (twice as likely: numbers are what loaders check)
        const auto nums = numbers(s);
        if (nums.empty()) break;
        const auto& [b, e] = nums[static_cast<std::size_t>(rng_.uniformInt(0, int(nums.size()) - 1))];
        s.replace(b, e - b, extremes[static_cast<std::size_t>(rng_.uniformInt(0, int(extremes.size()) - 1))]);
        break;
      }
      case 2:  // a byte becomes a structural character
        s[pos(s)] = structural[rng_.uniformInt(0, int(sizeof structural) - 2)];
        break;
      case 3: {  // a span is deleted
        const std::size_t b = pos(s);
        s.erase(b, static_cast<std::size_t>(rng_.uniformInt(1, 64)));
        break;
      }
      case 4: {  // a span is duplicated elsewhere
        const std::size_t b = pos(s);
        const std::string span = s.substr(b, static_cast<std::size_t>(rng_.uniformInt(1, 256)));
        s.insert(pos(s), span);
        break;
      }
      case 5:  // truncated
        s.resize(pos(s));
        break;
      default: {  // deep nesting of the document's own kind
        const bool xml = s.find('<') != std::string::npos;
        const int depth = rng_.uniformInt(10, 50000);
        std::string open, close;
        for (int i = 0; i < depth; ++i) {
          open += xml ? "<a>" : "[";
          close += xml ? "</a>" : "]";
        }
        s.insert(pos(s), open + (rng_.uniform() < 0.5 ? close : std::string()));
        break;
      }
    }
  }

  Rng rng_;
};

}  // namespace domo::faults
