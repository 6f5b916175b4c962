#pragma once
// The bounded joint-angle controller of Eq. 4.4 (thesis §4.3.2, "3. Joint angle"), run on the
// DSP at 1 kHz around the gravity-compensated torque controller:
//
//   τ_desired = Kps (Kpp B(Kbp, Ep) + Kpi B(Kbi, ∫Ep dt)) − G(Θ) + τ_bias,   Ep = θ_desired − θ
//
// with the thesis's G (torque gravity exerts). libdomo's G(Θ) is the holding torque of
// τ = M(Θ)Θ̈ + G(Θ) (gravity_compensation.hpp), so in code the gravity term is + G(Θ).
//
// B(K, E) clamps E to ±K, which bounds the commanded torque. Kps ∈ [0, 1] sets the joint stiffness;
// Kps = 0 is the zero-gravity mode, where τ_bias can still be commanded. Ours, documented in
// docs/actuation.md: the integrator state itself is clamped to ±Kbi (anti-windup, so B(Kbi, ∫Ep)
// recovers at once when the error changes sign) and frozen while the reference moves at the speed
// limit; an optional joint damping −Kps Kpd θ̇ (the D term
// of Eq. 4.3, on the measured velocity; Kpd = 0 is Eq. 4.4 exactly); and the desired angle is
// rate-limited to the joint speed limit before it enters Ep.
#include <algorithm>
#include <cmath>

namespace domo::actuation {

/// B(K, E) of Eq. 4.4: E bounded to ±K.
constexpr double bound(double k, double e) noexcept { return e > k ? k : (e < -k ? -k : e); }

/// Gains of Eq. 4.4 for one joint (values per joint group: docs/actuation.md; the thesis gives none).
struct AngleGains {
  double kpp = 20.0;  // Kpp [N m/rad] proportional gain at Kps = 1
  double kbp = 0.5;   // Kbp [rad] bound on the angle error Ep
  double kpi = 10.0;  // Kpi [N m/(rad s)] integral gain at Kps = 1
  double kbi = 0.2;   // Kbi [rad s] bound on ∫Ep dt (and on the integrator state)
  double kpd = 1.0;   // Kpd [N m s/rad] joint damping on −θ̇ at Kps = 1 (ours; 0 = Eq. 4.4 exactly)
};

/// Eq. 4.4 as a pure function of its terms (no state): the integral is passed in. gravity_torque
/// is the holding torque G(Θ) (gravity_compensation.hpp).
constexpr double boundedAngleTorque(const AngleGains& g, double kps, double angle_error, double error_integral,
                                    double velocity, double gravity_torque, double bias_torque) noexcept {
  // Eq. 4.4 (§4.3.2): Kps (Kpp B(Kbp, Ep) + Kpi B(Kbi, ∫Ep)) + G + τ_bias; + G is the thesis's − G_thesis.
  // Eq. 4.3 (§4.3.2): its damping term, as −Kps Kpd θ̇ on the measured velocity (Kpd = 0: Eq. 4.4 exactly).
  return kps * (g.kpp * bound(g.kbp, angle_error) + g.kpi * bound(g.kbi, error_integral) - g.kpd * velocity) +
         gravity_torque + bias_torque;
}

/// Moves a reference toward a target by at most max_speed·dt per tick (joint-speed limiting).
class SpeedLimiter {
 public:
  /// Returns the new reference; sets limited() when the step was clamped.
  double step(double reference, double target, double max_speed, double dt) noexcept {
    const double max_step = max_speed * dt;
    const double delta = target - reference;
    limited_ = std::abs(delta) > max_step;
    return reference + std::clamp(delta, -max_step, max_step);
  }
  bool limited() const noexcept { return limited_; }

 private:
  bool limited_ = false;
};

/// State of Eq. 4.4 for one joint: the rate-limited reference and the bounded integral.
class JointAngleController {
 public:
  JointAngleController() = default;
  JointAngleController(const AngleGains& g, double max_speed, double dt) noexcept
      : g_(g), max_speed_(max_speed), dt_(dt) {}

  /// One tick of Eq. 4.4. Inputs must be finite and kps ∈ [0, 1] (JointController checks).
  /// With kps = 0 (zero-gravity mode) the reference follows the measured angle and the integral is
  /// cleared, so raising Kps later resumes from where the arm was left, at the speed limit.
  double step(double desired_angle, double kps, double bias_torque, double angle, double velocity,
              double gravity_torque) noexcept {
    if (!has_reference_ || kps == 0.0) {
      reference_ = angle;
      has_reference_ = true;
    }
    if (kps == 0.0) {
      integral_ = 0.0;
      speed_limited_ = false;
      return boundedAngleTorque(g_, 0.0, 0.0, 0.0, velocity, gravity_torque, bias_torque);
    }
    reference_ = limiter_.step(reference_, desired_angle, max_speed_, dt_);
    speed_limited_ = limiter_.limited();
    const double e = reference_ - angle;  // Ep = θ_desired − θ
    // ∫Ep dt, kept within ±Kbi; frozen while the reference is still moving at the speed limit, so
    // the tracking lag of a long move does not wind it up (ours: the integral is for static errors).
    if (!speed_limited_) integral_ = bound(g_.kbi, integral_ + e * dt_);
    return boundedAngleTorque(g_, kps, e, integral_, velocity, gravity_torque, bias_torque);
  }

  /// Zero-force tick: the reference follows the arm and the integral is cleared. Returns G(Θ), the
  /// gravity compensation alone.
  double zeroForce(double angle, double gravity_torque, bool angle_valid) noexcept {
    if (angle_valid) {
      reference_ = angle;
      has_reference_ = true;
    } else {
      has_reference_ = false;
    }
    integral_ = 0.0;
    speed_limited_ = false;
    return gravity_torque;
  }

  void reset() noexcept {
    has_reference_ = false;
    integral_ = 0.0;
    speed_limited_ = false;
  }
  void setMaxSpeed(double max_speed) noexcept { max_speed_ = max_speed; }

  double reference() const noexcept { return reference_; }
  bool hasReference() const noexcept { return has_reference_; }
  double integral() const noexcept { return integral_; }
  bool speedLimited() const noexcept { return speed_limited_; }
  double maxSpeed() const noexcept { return max_speed_; }
  const AngleGains& gains() const noexcept { return g_; }

 private:
  AngleGains g_{};
  SpeedLimiter limiter_{};
  double max_speed_ = 1.0;
  double dt_ = 1e-3;
  double reference_ = 0.0;
  double integral_ = 0.0;
  bool has_reference_ = false;
  bool speed_limited_ = false;
};

}  // namespace domo::actuation
