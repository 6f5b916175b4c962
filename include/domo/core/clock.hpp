#pragma once
// Time for a Slate process (docs/architecture.md "Time", docs/robot-interface.md "The time model"). One
// clock drives a process. On hardware it is the wall clock: the scheduler sleeps to keep its
// 10 ms quantum. In simulation it is a SteppedClock: "sleeping" until the next quantum advances
// simulated time, and every Steppable attached to the clock (the simulated robot) is stepped over
// that interval, so runs are deterministic and can go faster than real time.
//
// Times are integer nanoseconds so that quanta add up exactly (10 ms * 100 is exactly 1 s).
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

namespace domo {

inline constexpr std::int64_t kNanosecondsPerMillisecond = 1000000;
inline constexpr std::int64_t kNanosecondsPerSecond = 1000000000;

inline constexpr double nsToSeconds(std::int64_t ns) noexcept { return 1e-9 * static_cast<double>(ns); }
inline constexpr double nsToMilliseconds(std::int64_t ns) noexcept { return 1e-6 * static_cast<double>(ns); }
inline constexpr std::int64_t msToNs(std::int64_t ms) noexcept { return ms * kNanosecondsPerMillisecond; }

/// The time source of a Slate process.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in nanoseconds since the clock's epoch.
  virtual std::int64_t nowNs() const noexcept = 0;
  /// Block (wall clock) or advance simulated time (stepped clock) until nowNs() >= t_ns. Returns at
  /// once if that time has passed.
  virtual void sleepUntilNs(std::int64_t t_ns) noexcept = 0;
  /// True when time is simulated (advanced by sleepUntilNs), false for real time.
  virtual bool simulated() const noexcept = 0;

  /// Current time in seconds.
  double now() const noexcept { return nsToSeconds(nowNs()); }
};

/// Real time from std::chrono::steady_clock; the epoch is the moment of construction.
class WallClock final : public Clock {
 public:
  WallClock() noexcept : epoch_(std::chrono::steady_clock::now()) {}

  std::int64_t nowNs() const noexcept override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - epoch_).count();
  }
  void sleepUntilNs(std::int64_t t_ns) noexcept override {
    std::this_thread::sleep_until(epoch_ + std::chrono::nanoseconds(t_ns));
  }
  bool simulated() const noexcept override { return false; }

 private:
  std::chrono::steady_clock::time_point epoch_;
};

/// Something that simulated time moves forward: the simulated robot (ten 1 kHz physics + DSP steps
/// per 10 ms quantum), a scripted world, a test double. This is the hook through which a Slate
/// process's scheduler steps the simulation (docs/robot-interface.md).
class Steppable {
 public:
  virtual ~Steppable() = default;
  /// Advance the model from time t_ns over dt_ns > 0 (the commands last written apply throughout).
  virtual void advance(std::int64_t t_ns, std::int64_t dt_ns) noexcept = 0;
};

/// Simulated time. sleepUntilNs(t) and advanceNs(dt) step every attached Steppable, in attach
/// order, over the interval and then set the time to its end. Not thread-safe: one process uses it.
class SteppedClock final : public Clock {
 public:
  explicit SteppedClock(std::int64_t start_ns = 0) noexcept : now_(start_ns) {}

  std::int64_t nowNs() const noexcept override { return now_; }
  void sleepUntilNs(std::int64_t t_ns) noexcept override {
    if (t_ns > now_) advanceNs(t_ns - now_);
  }
  bool simulated() const noexcept override { return true; }

  /// Advance by dt_ns (ignored unless > 0), stepping the attached models. Called by a thread that
  /// wants to simulate computation time, this also makes the world move on while it "computes".
  void advanceNs(std::int64_t dt_ns) noexcept {
    if (dt_ns <= 0) return;
    for (Steppable* s : steppables_) s->advance(now_, dt_ns);
    now_ += dt_ns;
  }

  /// Attach a model to be stepped with the clock (setup time; allocates). The model must outlive
  /// the clock's use. Throws std::invalid_argument if it is already attached.
  void attach(Steppable& s) {
    for (const Steppable* p : steppables_) {
      if (p == &s) throw std::invalid_argument("SteppedClock::attach: this model is already attached");
    }
    steppables_.push_back(&s);
  }
  void detach(Steppable& s) noexcept {
    for (auto it = steppables_.begin(); it != steppables_.end(); ++it) {
      if (*it == &s) {
        steppables_.erase(it);
        return;
      }
    }
  }
  std::size_t attachedCount() const noexcept { return steppables_.size(); }

 private:
  std::int64_t now_;
  std::vector<Steppable*> steppables_;
};

}  // namespace domo
