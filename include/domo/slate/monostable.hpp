#pragma once
// Monostable: "a simple timing element with a defined time value, in milliseconds. When a thread
// triggers a monostable, it is reset to the time value. On every cycle the scheduler decrements the
// value by the time quanta until the value is zero. Monostables are globally accessible to all
// modules within a Slate process" (thesis §5.2.1). Triggered in cycle k with a time value of
// T ms, it is active in cycles k .. k + T/quantum - 1, i.e. for T ms.
#include <cstdint>
#include <string>
#include <utility>

#include "domo/core/clock.hpp"

namespace domo::slate {

class Monostable {
 public:
  Monostable(const Monostable&) = delete;
  Monostable& operator=(const Monostable&) = delete;

  const std::string& name() const noexcept { return name_; }
  int durationMs() const noexcept { return duration_ms_; }

  /// Reset to the time value.
  void trigger() noexcept {
    remaining_ns_ = duration_ns_;
    ++triggers_;
  }
  /// Force to zero.
  void clear() noexcept { remaining_ns_ = 0; }
  bool active() const noexcept { return remaining_ns_ > 0; }
  std::int64_t remainingNs() const noexcept { return remaining_ns_; }
  double remainingMs() const noexcept { return nsToMilliseconds(remaining_ns_); }
  std::uint64_t triggers() const noexcept { return triggers_; }

 private:
  friend class Process;
  Monostable(std::string name, int duration_ms)
      : name_(std::move(name)), duration_ms_(duration_ms), duration_ns_(msToNs(duration_ms)) {}
  void decrement(std::int64_t ns) noexcept { remaining_ns_ = remaining_ns_ > ns ? remaining_ns_ - ns : 0; }

  std::string name_;
  int duration_ms_;
  std::int64_t duration_ns_;
  std::int64_t remaining_ns_ = 0;
  std::uint64_t triggers_ = 0;
};

}  // namespace domo::slate
