#pragma once
// A command watchdog (thesis §5.1, "DSP Layer": each DSP monitors its CANbus channel; when it is
// disconnected the arms switch into a zero-force mode, and resume when it is plugged back in).
//
// Times are seconds on the DSP clock. The watchdog is expired before the first command, and
// whenever more than `timeout` has passed since the last one; a non-finite time counts as expired.
#include <cmath>
#include <cstddef>

namespace domo::safety {

class CommandWatchdog {
 public:
  explicit CommandWatchdog(double timeout = 0.1) noexcept : timeout_(timeout) {}

  /// A command arrived at time now. Non-finite times are ignored (they cannot restore control).
  void feed(double now) noexcept {
    if (!std::isfinite(now)) return;
    last_ = now;
    fed_ = true;
  }

  /// True when no command arrived within the timeout (or none ever did).
  bool expired(double now) const noexcept {
    if (!fed_ || !std::isfinite(now)) return true;
    return now - last_ > timeout_;
  }

  /// Per-tick update: returns expired(now) and counts the transitions into the expired state.
  bool update(double now) noexcept {
    const bool e = expired(now);
    if (e && !was_expired_ && ever_active_) ++timeouts_;
    if (!e) ever_active_ = true;
    was_expired_ = e;
    return e;
  }

  double timeout() const noexcept { return timeout_; }
  /// Time of the last command [s]; meaningful once a command has arrived.
  double lastCommandTime() const noexcept { return last_; }
  bool everFed() const noexcept { return fed_; }
  /// How many times control was lost after having been established.
  std::size_t timeouts() const noexcept { return timeouts_; }

 private:
  double timeout_;
  double last_ = 0.0;
  bool fed_ = false;
  bool was_expired_ = true;
  bool ever_active_ = false;
  std::size_t timeouts_ = 0;
};

}  // namespace domo::safety
