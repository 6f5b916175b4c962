#pragma once
// Internal to libdomo's JSON loaders (scenarios, SVR and contact models; not installed): parsing a
// document so that every nlohmann::json failure — malformed text, a number too large for a double
// (1e400 is nlohmann's out_of_range 406), a depth or type problem — comes out as a JsonInputError
// carrying the key path where it happened ("objects[2].diameter"), which each loader turns into
// its own documented error type (ScenarioError, learning::ModelError). docs/reliability.md.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace domo::detail {

/// A JSON document that could not be read: key is the path of the value ("" for the document).
struct JsonInputError {
  std::string key;
  std::string problem;
};

/// Follows the key path of a SAX parse; on the first error it records where it was.
class JsonKeyPathTracker : public nlohmann::json_sax<nlohmann::json> {
 public:
  using json = nlohmann::json;
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(json::number_integer_t) override { return value(); }
  bool number_unsigned(json::number_unsigned_t) override { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) override { return value(); }
  bool string(json::string_t&) override { return value(); }
  bool binary(json::binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(json::string_t& k) override {
    if (!stack_.empty()) stack_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const json::exception& e) override {
    error.key = path();
    error.problem = e.what();
    return false;
  }

  JsonInputError error;

 private:
  struct Frame {
    bool array = false;
    std::size_t started = 0;  // elements of an array begun so far
    std::string key;          // current key of an object
  };
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().started;
    return true;
  }
  bool open(bool array) {
    value();
    if (stack_.size() >= kMaxDepth) {
      too_deep_ = true;  // sax_parse stops; parseJson() reports it
      return false;
    }
    stack_.push_back(Frame{array, 0, {}});
    return true;
  }
  bool close() {
    if (!stack_.empty()) stack_.pop_back();
    return true;
  }
  // The path of the value being read: array frames name the element being read (the innermost
  // one the next element, the outer ones the element that is open); "" when the root is not an
  // object (every libdomo document is one).
  std::string path() const {
    std::string p;
    if (!stack_.empty() && stack_.front().array) return p;  // keys are relative to a root object
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (f.array) {
        const std::size_t idx = i + 1 == stack_.size() ? f.started : (f.started > 0 ? f.started - 1 : 0);
        p += "[" + std::to_string(idx) + "]";
      } else if (!f.key.empty()) {
        p += (p.empty() ? "" : ".") + f.key;
      }
    }
    return p;
  }
  std::vector<Frame> stack_;
  bool too_deep_ = false;

 public:
  static constexpr std::size_t kMaxDepth = 128;  // objects/arrays nested deeper are refused
  bool tooDeep() const noexcept { return too_deep_; }
};

/// Parses text into a json value; throws JsonInputError (never an nlohmann exception).
inline nlohmann::json parseJson(const std::string& text) {
  using json = nlohmann::json;
  // A first SAX pass bounds the nesting depth and finds the key path of any error; only a text
  // that passes it is built into a json value.
  JsonKeyPathTracker tracker;
  bool ok = false;
  try {
    ok = json::sax_parse(text, &tracker);
  } catch (const json::exception& e) {
    throw JsonInputError{"", e.what()};
  }
  if (!ok) {
    if (tracker.tooDeep()) {
      throw JsonInputError{
          "", "objects and arrays are nested more than " + std::to_string(JsonKeyPathTracker::kMaxDepth) + " deep"};
    }
    throw JsonInputError{tracker.error.key, tracker.error.problem.empty() ? "malformed JSON" : tracker.error.problem};
  }
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw JsonInputError{"", e.what()};
  }
}

}  // namespace domo::detail
