#pragma once
// Joint speed limits from a hand speed limit (thesis §4.6.1: "the angular velocity of the joints
// are limited on the DSP" so that the hand speed vmax = ‖J Θ̇‖ keeps the HIC low).
//
// The DSP limits each joint separately, |θ̇_i| ≤ ω_i. Since ‖J Θ̇‖ ≤ Σ_i ‖J_i‖ |θ̇_i| (J_i: the i-th
// column of the hand's 3×6 position Jacobian, whose norm is the distance from joint axis i to the
// hand), any limits with Σ_i ω_i ‖J_i‖ ≤ v guarantee a hand speed ≤ v, for every combination of
// joint motions. We scale nominal per-joint limits ω_i⁰ (their ratios are kept) by
//   s = min(1, v / Σ_i ω_i⁰ ρ_i),   ω_i = s ω_i⁰,
// with ρ_i = ‖J_i‖ at the current pose (tight, pose-dependent; recomputed at 100 Hz) or a pose-
// independent bound ρ_i from the link lengths (conservative, constant). The Jacobian and the link
// lengths are inputs (from the body layer's RobotModel).
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "domo/body/joints.hpp"

namespace domo::safety {

using ArmJacobian = Eigen::Matrix<double, 3, static_cast<int>(body::kArmDof)>;  // ∂x_hand/∂Θ [m/rad]
using ArmVector = std::array<double, body::kArmDof>;

/// Lever arms ρ_i = ‖J_i‖ [m] of the six arm joints at the pose of J.
inline ArmVector leverArms(const ArmJacobian& jacobian) noexcept {
  ArmVector r{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) r[i] = jacobian.col(static_cast<int>(i)).norm();
  return r;
}

/// Pose-independent upper bounds on the lever arms from Domo's link lengths [m]: the three shoulder
/// joints move the hand about the shoulder (≤ upper arm + forearm + hand), the elbow about the
/// elbow (≤ forearm + hand), the wrist joints about the wrist (≤ hand).
inline ArmVector leverArmBounds(double upper_arm, double forearm, double hand) noexcept {
  const double s = upper_arm + forearm + hand, e = forearm + hand;
  return {s, s, s, e, hand, hand};
}

/// Scales nominal joint speed limits ω⁰ [rad/s] so that Σ ω_i ρ_i ≤ hand_speed_limit [m/s].
/// Never raises a limit (s ≤ 1). Returns the nominal limits when the lever arms are all zero.
inline ArmVector jointSpeedLimits(const ArmVector& lever_arms, const ArmVector& nominal,
                                  double hand_speed_limit) noexcept {
  double worst = 0.0;  // Σ ω_i⁰ ρ_i: the largest hand speed the nominal limits allow
  for (std::size_t i = 0; i < body::kArmDof; ++i) worst += std::abs(nominal[i]) * lever_arms[i];
  const double s = worst > hand_speed_limit ? hand_speed_limit / worst : 1.0;
  ArmVector out{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) out[i] = s * nominal[i];
  return out;
}
inline ArmVector jointSpeedLimits(const ArmJacobian& jacobian, const ArmVector& nominal,
                                  double hand_speed_limit) noexcept {
  return jointSpeedLimits(leverArms(jacobian), nominal, hand_speed_limit);
}

/// The largest hand speed the joint limits allow: Σ ω_i ρ_i [m/s] (an upper bound on ‖J Θ̇‖).
inline double worstCaseHandSpeed(const ArmVector& lever_arms, const ArmVector& limits) noexcept {
  double v = 0.0;
  for (std::size_t i = 0; i < body::kArmDof; ++i) v += std::abs(limits[i]) * lever_arms[i];
  return v;
}

/// Hand speed ‖J Θ̇‖ [m/s] for a joint velocity.
inline double handSpeed(const ArmJacobian& jacobian,
                        const Eigen::Matrix<double, static_cast<int>(body::kArmDof), 1>& joint_velocity) noexcept {
  return (jacobian * joint_velocity).norm();
}

/// For a commanded joint velocity (100 Hz layer): the factor s ∈ (0, 1] with ‖J s Θ̇‖ ≤ v.
inline double handSpeedScale(const ArmJacobian& jacobian,
                             const Eigen::Matrix<double, static_cast<int>(body::kArmDof), 1>& joint_velocity,
                             double hand_speed_limit) noexcept {
  const double v = handSpeed(jacobian, joint_velocity);
  return v > hand_speed_limit ? hand_speed_limit / v : 1.0;
}

}  // namespace domo::safety
