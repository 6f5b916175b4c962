#pragma once
// Perception results are values with a stamp and a status, never sentinel numbers (docs/contributing.md).
#include <optional>
#include <string_view>

namespace domo {

enum class Status {
  ok,             // the value is a valid estimate
  no_estimate,    // nothing to estimate from (no edges, no detections, no frame)
  stale,          // the last estimate is older than its timeout
  indeterminate,  // the data cannot determine the value (e.g. degenerate views)
  invalid_input,  // the input was rejected (NaN, wrong size or type)
};

inline std::string_view toString(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::no_estimate: return "no_estimate";
    case Status::stale: return "stale";
    case Status::indeterminate: return "indeterminate";
    case Status::invalid_input: return "invalid_input";
  }
  return "unknown";
}

/// A value with its time stamp (seconds on the process clock) and status. The value is meaningful
/// only when status == Status::ok.
template <typename T>
struct Stamped {
  double stamp = 0.0;
  Status status = Status::no_estimate;
  T value{};

  bool ok() const noexcept { return status == Status::ok; }
  static Stamped make(double stamp, T v) { return Stamped{stamp, Status::ok, std::move(v)}; }
  static Stamped fail(double stamp, Status s) { return Stamped{stamp, s, T{}}; }
};

}  // namespace domo
