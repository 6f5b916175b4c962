#pragma once
// CompliantLower (thesis §7.4, SurfaceTest; §7.5 SurfacePlace): brings the hand down onto a surface
// with the controller of Eq. 4.4 in zero-gravity mode, Kps = 0, and a bias torque that creates a
// downward force f_z at the hand:
//
//   τ_bias = Jᵀ [0, 0, −f_z, 0, 0, 0]ᵀ
//
// with J the geometric Jacobian of the {H} origin in {W} (z up). It reports how far the hand has
// descended since start(); a descent beyond max_descent means there was no surface under the hand
// (SurfaceTest: "the shelf is out of reach or the feature detection was erroneous"). Contact
// itself is ContactDetect's job. step() is noexcept and allocation-free.
#include <cmath>
#include <stdexcept>

#include "domo/body/arm_model.hpp"
#include "domo/control/arm_command.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::control {

struct CompliantLowerParams {
  double force = 4.0;         // f_z [N], the downward force at the hand (ours; the thesis gives none)
  double max_descent = 0.25;  // m the hand may drop below its start before the surface counts as absent (ours)
  // N s/m: a viscous force −b·v at the hand added to the bias (v from the measured joint rates), still at
  // Kps = 0; bounds the descent at f_z/b (ours; 0: the bias alone, as §7.4)
  double damping = 0.0;
};

class CompliantLower {
 public:
  enum class Phase {
    idle,        // start() not called
    lowering,    // descending, within max_descent
    no_surface,  // descended more than max_descent
  };
  struct Result {
    Status status = Status::invalid_input;  // ok, or invalid_input (the command then is zero force everywhere)
    Phase phase = Phase::idle;
    ArmCommand command{};      // Kps = 0, angle = q, τ_bias = Jᵀ[0,0,−f_z,0,0,0]
    double descent = 0.0;      // m the hand is below its start height
    Vec3 hand = Vec3::Zero();  // {H} origin ({W})
    bool ok() const noexcept { return status == Status::ok; }
  };

  /// Throws std::invalid_argument for a negative or non-finite force or descent.
  explicit CompliantLower(const body::ArmModel&&, const CompliantLowerParams& = {}) = delete;  // referenced, not copied
  explicit CompliantLower(const body::ArmModel& arm, const CompliantLowerParams& p = {}) : arm_(&arm), p_(p) {
    if (!(p_.force >= 0.0) || !std::isfinite(p_.force) || !(p_.max_descent > 0.0) || !std::isfinite(p_.max_descent) ||
        !(p_.damping >= 0.0) || !std::isfinite(p_.damping)) {
      throw std::invalid_argument(
          "CompliantLowerParams: force and damping must be finite and >= 0, max_descent finite and > 0");
    }
  }

  /// Records the start posture (its hand height is the reference for the descent).
  Status start(const ArmVec& q) noexcept {
    if (!q.allFinite()) return Status::invalid_input;
    start_ = arm_->handPose(q).translation();
    phase_ = Phase::lowering;
    return Status::ok;
  }

  /// One step at the measured posture q, the arm at rest (no damping force).
  Result step(const ArmVec& q) noexcept { return step(q, ArmVec::Zero()); }
  /// One step at the measured posture q and joint rates qd (used by the damping only).
  Result step(const ArmVec& q, const ArmVec& qd) noexcept {
    Result r;
    for (auto& j : r.command.joints) j.mode = actuation::JointMode::zero_force;
    if (!q.allFinite() || !qd.allFinite() || phase_ == Phase::idle) return r;
    Iso3 T_W_H;
    Mat6 J;
    arm_->handPoseAndJacobian(q, T_W_H, J);
    Vec6 w;
    w << 0.0, 0.0, -p_.force, 0.0, 0.0, 0.0;
    if (p_.damping > 0.0) w.head<3>() -= p_.damping * (J.topRows<3>() * qd);  // −b·v (ours)
    const ArmVec tau = J.transpose() * w;                                     // τ_bias = Jᵀ[0,0,−f_z,0,0,0], §7.4
    r.command = makeArmCommand(q, 0.0, tau);                                  // Kps = 0: zero-gravity mode (Eq. 4.4)
    r.hand = T_W_H.translation();
    r.descent = start_.z() - r.hand.z();
    if (r.descent > p_.max_descent) phase_ = Phase::no_surface;
    r.phase = phase_;
    r.status = Status::ok;
    return r;
  }

  Phase phase() const noexcept { return phase_; }
  void reset() noexcept { phase_ = Phase::idle; }
  const CompliantLowerParams& params() const noexcept { return p_; }

 private:
  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
  CompliantLowerParams p_;
  Vec3 start_ = Vec3::Zero();
  Phase phase_ = Phase::idle;
};

}  // namespace domo::control
