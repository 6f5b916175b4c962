#pragma once
// The SEA force loop of Eq. 4.2 (thesis §4.3.2, "1. Joint torque"), run on the DSP at 1 kHz:
//   E_f = F_desired − Ks (X_motor − X_load),   F_motor = Kfp E_f + Kfd Ė_f   (+ Kff F_desired, ours)
// The sensed spring force Ks (X_motor − X_load) is the input (the DSP measures the deflection).
// Ė_f is a finite difference, low-pass filtered (first order) when a cutoff is set.
#include <algorithm>
#include <cmath>

#include "domo/actuation/sea_model.hpp"

namespace domo::actuation {

class SeaForceLoop {
 public:
  SeaForceLoop() = default;
  /// dt [s] is the loop period (1 ms at 1 kHz); max_force [N] bounds the motor command.
  SeaForceLoop(const ForceGains& gains, double dt, double max_force) noexcept
      : g_(gains), dt_(dt), max_force_(max_force) {
    const double wc = 2.0 * M_PI * gains.derivative_cutoff_hz;
    alpha_ = gains.derivative_cutoff_hz > 0.0 ? (wc * dt) / (1.0 + wc * dt) : 1.0;
  }

  /// One tick. desired and spring_force in N; returns the motor force F_motor [N] at the spring,
  /// clamped to ±max_force. The first tick after construction or reset() has Ė_f = 0.
  double step(double desired_force, double spring_force) noexcept {
    const double error = desired_force - spring_force;  // Eq. 4.2: E_f = F_desired − Ks (X_motor − X_load)
    if (primed_) {
      const double raw = (error - last_error_) / dt_;
      error_rate_ += alpha_ * (raw - error_rate_);
    } else {
      error_rate_ = 0.0;
      primed_ = true;
    }
    last_error_ = error;
    // Eq. 4.2: F_motor = Kfp E_f + Kfd Ė_f, plus the feedforward Kff F_desired (ours).
    const double f = g_.kff * desired_force + g_.kfp * error + g_.kfd * error_rate_;
    saturated_ = std::abs(f) > max_force_;
    return std::clamp(f, -max_force_, max_force_);
  }

  void reset() noexcept {
    primed_ = false;
    last_error_ = 0.0;
    error_rate_ = 0.0;
    saturated_ = false;
  }

  /// True when the last command was clamped to ±max_force.
  bool saturated() const noexcept { return saturated_; }
  /// The last force error E_f [N] and its filtered rate Ė_f [N/s].
  double error() const noexcept { return last_error_; }
  double errorRate() const noexcept { return error_rate_; }
  const ForceGains& gains() const noexcept { return g_; }

 private:
  ForceGains g_{};
  double dt_ = 1e-3;
  double max_force_ = 800.0;
  double alpha_ = 1.0;
  double last_error_ = 0.0;
  double error_rate_ = 0.0;
  bool primed_ = false;
  bool saturated_ = false;
};

}  // namespace domo::actuation
