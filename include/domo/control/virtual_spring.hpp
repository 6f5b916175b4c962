#pragma once
// Virtual springs and TipPose (thesis §9.2.1, Fig. 9-8). A spring from a point p of
// the hand (in {H}) to a target creates a virtual wrench at the {H} origin through the force-moment
// transform M(R, t) of Eq. 9.6 (core/se3.hpp, with P(t) of Eq. 9.7):
//
//   f^H = K M(I, p) [(x_d − p), 0, 0, 0]ᵀ                 (Eq. 9.8 for the tip x̂_t, Eq. 9.9 for the palm p_t)
//   f^W = M(W_R_H, 0) (f_t^H + f_p^H)                      (Eq. 9.10)
//   Δθ  = σ Jᵀ f^W                                          (§9.2.1, Jacobian-transpose on joint angles)
//
// with K a diagonal 6×6 gain (forces, then moments) and J the geometric Jacobian of the {H} origin
// (rows [v; ω] in {W}). TipPose places a grasped tool's tip x̂_t at x_d and the palm p_t at p_d,
// which sets the tool's position and orientation. The thesis notes this assumes a spherical 3-DOF
// wrist; on Domo's 2-DOF wrist it works when the targets' orientation is locally achievable, as when
// the controller starts near a reachable pose (tested). Everything here is noexcept and
// allocation-free (100 Hz).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "domo/body/arm_model.hpp"
#include "domo/control/arm_command.hpp"
#include "domo/core/se3.hpp"
#include "domo/core/status.hpp"
#include "domo/core/types.hpp"

namespace domo::control {

/// The wrench [f; m] at the {H} origin, in {H}, of a spring of diagonal gain K (6 values: force
/// N/m, then moment N/m) pulling the hand point p_H toward target_H:
/// Eq. 9.8 (§9.2.1) with the tip x̂_t as p_H,
/// Eq. 9.9 (§9.2.1) with the palm p_t as p_H.
inline Vec6 springWrench(const Vec6& K, const Vec3& point_H, const Vec3& target_H) noexcept {
  Vec6 f;
  f << target_H - point_H, Vec3::Zero();
  return K.asDiagonal() * (forceMomentTransform(Mat3::Identity(), point_H) * f);
}

/// Eq. 9.10 (§9.2.1): a wrench at the {H} origin expressed in {H}, re-expressed in {W} (same point).
inline Vec6 handWrenchInWorld(const Mat3& R_W_H, const Vec6& f_H) noexcept {
  return forceMomentTransform(R_W_H, Vec3::Zero()) * f_H;
}

/// §9.2.1: Δθ = σ Jᵀ f^W.
inline ArmVec jacobianTransposeStep(const Mat6& J, const Vec6& f_W, double sigma) noexcept {
  return sigma * (J.transpose() * f_W);
}

/// One virtual spring on a point of the hand (Fig. 9-8).
struct VirtualSpring {
  Vec3 point_H = Vec3::Zero();             // the sprung point in {H} (m), e.g. the tool tip x̂_t or the palm p_t
  Vec6 stiffness = Vec6::Constant(100.0);  // K: diagonal gain, forces then moments (N/m; ours)

  /// Eq. 9.8 with the target given in {W}: the wrench at the {H} origin, in {H}.
  Vec6 wrench(const Iso3& T_W_H, const Vec3& target_W) const noexcept {
    return springWrench(stiffness, point_H, T_W_H.inverse() * target_W);
  }
};

struct TipPoseParams {
  Vec6 tip_stiffness = Vec6::Constant(100.0);   // K_t (Eq. 9.8): N/m on the tip spring's force and moment (ours)
  Vec6 palm_stiffness = Vec6::Constant(100.0);  // K_p (Eq. 9.9): the palm spring's (ours)
  double sigma = 0.005;                         // σ [rad/(N m)] of Δθ = σ Jᵀ f^W per step (ours)
  double max_step = 0.02;                       // rad, largest |Δθ| per joint per step (ours: 2 rad/s at 100 Hz)
};

/// What the springs act on: points of the hand (in {H}) and their targets (in {W}).
struct TipPoseTargets {
  Vec3 tip_H = Vec3::Zero();          // x̂_t: the tool tip in {H} (e.g. from the tip estimator, §9.1)
  Vec3 tip_target_W = Vec3::Zero();   // x_d
  Vec3 palm_H = Vec3::Zero();         // p_t: the palm point in {H}
  Vec3 palm_target_W = Vec3::Zero();  // p_d
};

struct TipPoseResult {
  Status status = Status::invalid_input;  // ok, or invalid_input (delta = 0, q_next = q)
  ArmVec delta = ArmVec::Zero();          // Δθ = σ Jᵀ f^W, limited to max_step per joint (rad)
  ArmVec q_next = ArmVec::Zero();         // q + Δθ, within the joint limits
  Vec6 wrench_W = Vec6::Zero();           // f^W (Eq. 9.10)
  Vec6 tip_wrench_H = Vec6::Zero();       // f_t^H (Eq. 9.8)
  Vec6 palm_wrench_H = Vec6::Zero();      // f_p^H (Eq. 9.9)
  double tip_error = 0.0;                 // ‖x_d − x̂_t‖ (m) before the step
  double palm_error = 0.0;                // ‖p_d − p_t‖ (m) before the step
  bool limited = false;                   // the step was limited by max_step or a joint limit
  bool ok() const noexcept { return status == Status::ok; }
};

class TipPose {
 public:
  /// Throws std::invalid_argument for a negative or non-finite gain.
  explicit TipPose(const body::ArmModel&&, const TipPoseParams& = {}) = delete;  // referenced, not copied
  explicit TipPose(const body::ArmModel& arm, const TipPoseParams& params = {}) : arm_(&arm), p_(params) {
    if (!p_.tip_stiffness.allFinite() || !p_.palm_stiffness.allFinite() || (p_.tip_stiffness.array() < 0.0).any() ||
        (p_.palm_stiffness.array() < 0.0).any() || !(p_.sigma >= 0.0) || !std::isfinite(p_.sigma) ||
        !(p_.max_step > 0.0)) {
      throw std::invalid_argument("TipPoseParams: stiffnesses and sigma must be finite and >= 0, max_step > 0");
    }
  }

  /// One step of the virtual-spring controller at the arm posture q (the Jacobian and {H} are
  /// evaluated there): returns Δθ and q + Δθ.
  TipPoseResult step(const ArmVec& q, const TipPoseTargets& t) const noexcept {
    TipPoseResult r;
    r.q_next = q.allFinite() ? q : ArmVec::Zero();
    if (!q.allFinite() || !t.tip_H.allFinite() || !t.tip_target_W.allFinite() || !t.palm_H.allFinite() ||
        !t.palm_target_W.allFinite()) {
      return r;
    }
    Iso3 T_W_H;
    Mat6 J;
    arm_->handPoseAndJacobian(q, T_W_H, J);
    const Iso3 T_H_W = T_W_H.inverse();
    const Vec3 tip_target_H = T_H_W * t.tip_target_W;
    const Vec3 palm_target_H = T_H_W * t.palm_target_W;
    r.tip_error = (tip_target_H - t.tip_H).norm();
    r.palm_error = (palm_target_H - t.palm_H).norm();
    r.tip_wrench_H = springWrench(p_.tip_stiffness, t.tip_H, tip_target_H);            // Eq. 9.8 (§9.2.1)
    r.palm_wrench_H = springWrench(p_.palm_stiffness, t.palm_H, palm_target_H);        // Eq. 9.9 (§9.2.1)
    r.wrench_W = handWrenchInWorld(T_W_H.linear(), r.tip_wrench_H + r.palm_wrench_H);  // Eq. 9.10 (§9.2.1)
    ArmVec d = jacobianTransposeStep(J, r.wrench_W, p_.sigma);                         // Δθ = σ Jᵀ f^W
    const double m = d.cwiseAbs().maxCoeff();
    if (m > p_.max_step) {
      d *= p_.max_step / m;  // keep the direction
      r.limited = true;
    }
    for (Eigen::Index i = 0; i < 6; ++i) {
      const double next = std::clamp(q[i] + d[i], arm_->lowerLimits()[i], arm_->upperLimits()[i]);
      r.limited = r.limited || next != q[i] + d[i];
      r.q_next[i] = next;
    }
    r.delta = r.q_next - q;
    r.status = Status::ok;
    return r;
  }

  const TipPoseParams& params() const noexcept { return p_; }
  const body::ArmModel& arm() const noexcept { return *arm_; }

 private:
  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
  TipPoseParams p_;
};

/// A force spring at a hand point turned into a joint-angle bias: Δθ = σ Jᵀ [f; 0] with J the
/// Jacobian of that point (§10.2.1: "a bias error Δθ_r = σJᵀf_r ... will cause the controller of
/// Equation 4.4 to approximately generate force f_r at the hand").
inline ArmVec forceBias(const body::ArmModel& arm, const ArmVec& q, const Vec3& point_H, const Vec3& force_W,
                        double sigma) noexcept {
  body::ArmModel::Kinematics k;
  arm.forwardKinematics(q, k);
  Mat6 J;
  body::ArmModel::jacobianAt(k, k.T_W_H * point_H, J);
  Vec6 f;
  f << force_W, Vec3::Zero();
  return jacobianTransposeStep(J, f, sigma);
}

}  // namespace domo::control
