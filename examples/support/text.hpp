#pragma once
// Numbers and strings as the example programs' reports and logs write them.
#include <string>

namespace domo::examples {

/// `v` in fixed notation with `digits` decimals ("3.14").
std::string fixed(double v, int digits = 1);

/// `s` as a JSON string literal, quotes and backslashes escaped.
std::string jsonString(const std::string& s);

}  // namespace domo::examples
