#pragma once
// Reading a scenario file (internal to domo::sim): a view of one JSON object at a path that checks
// types, ranges and unknown keys, and fails with ScenarioError naming the file, the key and the
// problem (docs/sim.md "The world and the scenario format").
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "domo/body/joints.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"

namespace domo::sim::detail {

using json = nlohmann::json;

/// A view of one JSON object at a path, which checks types, ranges and unknown keys.
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail("", "must be a JSON object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ScenarioError(file_, join(key), reason);
  }
  std::string join(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  const json& raw(const std::string& key) const {
    used_.insert(key);
    return j_.at(key);
  }

  /// Fails for a key that is not in `allowed`.
  void onlyKeys(std::initializer_list<const char*> allowed) const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) fail(it.key(), "unknown key");
    }
  }

  double number(const std::string& key, double def, double lo, double hi) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_number()) fail(key, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "], got " << x;
      fail(key, os.str());
    }
    return x;
  }
  std::optional<double> optNumber(const std::string& key, double lo, double hi) const {
    if (!has(key)) return std::nullopt;
    return number(key, 0.0, lo, hi);
  }
  std::uint64_t seed(const std::string& key, std::uint64_t def) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_number_integer() || v.get<long long>() < 0) fail(key, "must be a non-negative integer");
    return v.get<std::uint64_t>();
  }
  bool boolean(const std::string& key, bool def) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_boolean()) fail(key, "must be true or false");
    return v.get<bool>();
  }
  std::string string(const std::string& key, const std::string& def) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_string()) fail(key, "must be a string");
    return v.get<std::string>();
  }
  std::string oneOf(const std::string& key, const std::string& def, std::initializer_list<const char*> options) const {
    const std::string s = string(key, def);
    for (const char* o : options) {
      if (s == o) return s;
    }
    std::string list;
    for (const char* o : options) list += std::string(list.empty() ? "" : ", ") + "\"" + o + "\"";
    fail(key, "must be one of " + list + ", got \"" + s + "\"");
  }
  Vec3 vec3(const std::string& key, const Vec3& def, double lo = -10.0, double hi = 10.0) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_array() || v.size() != 3) fail(key, "must be an array of 3 numbers");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      if (!v[static_cast<std::size_t>(i)].is_number()) fail(key, "must be an array of 3 numbers");
      out[i] = v[static_cast<std::size_t>(i)].get<double>();
      if (!std::isfinite(out[i]) || out[i] < lo || out[i] > hi) {
        std::ostringstream os;
        os << "element " << i << " must be in [" << lo << ", " << hi << "], got " << out[i];
        fail(key, os.str());
      }
    }
    return out;
  }
  Vec2 vec2(const std::string& key, const Vec2& def, double lo, double hi) const {
    if (!has(key)) return def;
    const json& v = raw(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      fail(key, "must be an array of 2 numbers");
    }
    const Vec2 out(v[0].get<double>(), v[1].get<double>());
    for (int i = 0; i < 2; ++i) {
      if (!std::isfinite(out[i]) || out[i] < lo || out[i] > hi) {
        std::ostringstream os;
        os << "element " << i << " must be in [" << lo << ", " << hi << "]";
        fail(key, os.str());
      }
    }
    return out;
  }
  /// [lo_value, hi_value] with lo <= lo_value <= hi_value <= hi.
  std::array<double, 2> range(const std::string& key, const std::array<double, 2>& def, double lo, double hi) const {
    if (!has(key)) return def;
    const Vec2 v = vec2(key, Vec2(def[0], def[1]), lo, hi);
    if (v[0] > v[1]) fail(key, "must be [min, max] with min <= max");
    return {{v[0], v[1]}};
  }
  Vec3 color(const std::string& key, const Vec3& def) const { return vec3(key, def, 0.0, 1.0); }
  std::map<std::string, double> jointMap(const std::string& key) const {
    std::map<std::string, double> out;
    if (!has(key)) return out;
    const json& v = raw(key);
    if (!v.is_object()) fail(key, "must be an object of joint name → angle");
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!body::jointFromName(it.key())) {
        fail(key + "." + it.key(), "unknown joint (see include/domo/body/joints.hpp)");
      }
      if (!it.value().is_number() || !std::isfinite(it.value().get<double>()) ||
          std::abs(it.value().get<double>()) > 3.2) {
        fail(key + "." + it.key(), "must be an angle in radians within [-3.2, 3.2]");
      }
      out[it.key()] = it.value().get<double>();
    }
    return out;
  }
  const std::string& path() const noexcept { return path_; }
  const std::string& file() const noexcept { return file_; }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
  mutable std::set<std::string> used_;
};

inline Reader child(const Reader& r, const std::string& key) { return Reader(r.raw(key), r.join(key), r.file()); }

template <typename F>
void forEachInArray(const Reader& r, const std::string& key, F f) {
  if (!r.has(key)) return;
  const json& a = r.raw(key);
  if (!a.is_array()) r.fail(key, "must be an array");
  for (std::size_t i = 0; i < a.size(); ++i) {
    f(Reader(a[i], r.join(key) + "[" + std::to_string(i) + "]", r.file()));
  }
}

}  // namespace domo::sim::detail
