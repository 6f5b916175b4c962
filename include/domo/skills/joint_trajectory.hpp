#pragma once
// A minimum-jerk joint-space move for the arm primitives (PersonReach, RetractArm): from the
// posture the arm is in when a module takes it to a goal posture, each joint following
// q(s) = q0 + (q1 − q0)(10 s³ − 15 s⁴ + 6 s⁵), s = t / T, with T chosen so that no joint exceeds
// its speed limit (the peak speed of the profile is 1.875 Δq / T). The DSP's own speed limit
// (§4.6.1) still applies. Fixed-size, noexcept, allocation-free.
#include <algorithm>
#include <cmath>

#include "domo/body/arm_model.hpp"

namespace domo::skills {

using ArmVec = body::ArmModel::ArmVec;

class JointTrajectory {
 public:
  /// Starts a move at time t0 (s) from q0 to q1 with joint speeds at most max_speed (rad/s) and a
  /// duration of at least min_duration (s).
  void start(const ArmVec& q0, const ArmVec& q1, double t0, double max_speed, double min_duration) noexcept {
    q0_ = q0;
    q1_ = q1;
    t0_ = t0;
    const double largest = (q1 - q0).cwiseAbs().maxCoeff();
    duration_ = std::max(min_duration, max_speed > 0.0 ? 1.875 * largest / max_speed : min_duration);
    active_ = true;
  }
  /// The posture at time t (the goal after the end).
  ArmVec at(double t) const noexcept {
    if (!active_ || !(duration_ > 0.0)) return q1_;
    const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
    const double h = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    return q0_ + h * (q1_ - q0_);
  }
  bool finished(double t) const noexcept { return !active_ || t >= t0_ + duration_; }
  bool active() const noexcept { return active_; }
  void stop() noexcept { active_ = false; }
  const ArmVec& goal() const noexcept { return q1_; }
  double duration() const noexcept { return duration_; }

 private:
  ArmVec q0_ = ArmVec::Zero(), q1_ = ArmVec::Zero();
  double t0_ = 0.0, duration_ = 0.0;
  bool active_ = false;
};

}  // namespace domo::skills
