#pragma once
// Elbow–wrist cable coupling of Domo's arms (thesis §4.3.1, Fig. 4-5, Fig. 4-6): the wrist roll
// and pitch actuators sit in the bicep and their pull-pull cables are routed through the elbow
// over idler pulleys coaxial with the elbow axis. Turning the elbow by Δθe with the wrist
// actuators held still therefore turns the wrist joints; equivalently, to hold the wrist still
// the wrist actuators must move by k Δθe. "This is compensated for in software": the model is
//
//   θ_actuator = C θ_joint,   C = I + k_roll e_wr e_elᵀ + k_pitch e_wp e_elᵀ     (per arm, 6×6)
//
// in arm order (shoulder pitch, roll, yaw, elbow, wrist roll, wrist pitch); the joint angle is
// sensed at the joint (§4.3.1), the actuator position at the SEA. By virtual work
// (τ_aᵀ θ̇_a = τ_jᵀ θ̇_j) torques map as τ_joint = Cᵀ τ_actuator. C is unit lower-triangular, so
// its inverse is I − k_roll e_wr e_elᵀ − k_pitch e_wp e_elᵀ exactly.
#include <cstddef>

#include "domo/body/joints.hpp"
#include "domo/core/types.hpp"

namespace domo::body {

struct CableCouplingParams {
  // The thesis gives no pulley radii; ours: idler radius equal to the wrist drive pulley radius.
  double wrist_roll_per_elbow = 1.0;   // wrist-roll actuator rad per elbow rad (idler radius / roll pulley radius)
  double wrist_pitch_per_elbow = 1.0;  // wrist-pitch actuator rad per elbow rad (idler radius / pitch pulley radius)
};

class CableCoupling {
 public:
  using ArmVec = Eigen::Matrix<double, 6, 1>;

  explicit CableCoupling(const CableCouplingParams& p = {}) noexcept : params_(p) {
    C_.setIdentity();
    C_(4, 3) = p.wrist_roll_per_elbow;
    C_(5, 3) = p.wrist_pitch_per_elbow;
    Cinv_.setIdentity();
    Cinv_(4, 3) = -p.wrist_roll_per_elbow;
    Cinv_(5, 3) = -p.wrist_pitch_per_elbow;
  }

  const CableCouplingParams& params() const noexcept { return params_; }
  /// C: actuator positions from joint positions, arm order (§4.3.1).
  const Mat6& matrix() const noexcept { return C_; }
  const Mat6& inverse() const noexcept { return Cinv_; }

  /// One arm (6 values in arm order). No allocation.
  ArmVec actuatorFromJoint(const ArmVec& q_joint) const noexcept { return C_ * q_joint; }
  ArmVec jointFromActuator(const ArmVec& q_actuator) const noexcept { return Cinv_ * q_actuator; }
  ArmVec jointTorqueFromActuator(const ArmVec& tau_actuator) const noexcept { return C_.transpose() * tau_actuator; }
  ArmVec actuatorTorqueFromJoint(const ArmVec& tau_joint) const noexcept { return Cinv_.transpose() * tau_joint; }

  /// All 29 joints (joints.hpp order): both arms are mapped, hand and head joints pass through.
  /// in and out may be the same vector. Precondition: both have kJointCount entries.
  void actuatorFromJoint(const Eigen::Ref<const VecX>& q_joint, Eigen::Ref<VecX> q_actuator) const noexcept {
    apply(C_, q_joint, q_actuator);
  }
  void jointFromActuator(const Eigen::Ref<const VecX>& q_actuator, Eigen::Ref<VecX> q_joint) const noexcept {
    apply(Cinv_, q_actuator, q_joint);
  }
  void jointTorqueFromActuator(const Eigen::Ref<const VecX>& tau_a, Eigen::Ref<VecX> tau_j) const noexcept {
    applyTransposed(C_, tau_a, tau_j);
  }
  void actuatorTorqueFromJoint(const Eigen::Ref<const VecX>& tau_j, Eigen::Ref<VecX> tau_a) const noexcept {
    applyTransposed(Cinv_, tau_j, tau_a);
  }

 private:
  static void apply(const Mat6& A, const Eigen::Ref<const VecX>& in, Eigen::Ref<VecX> out) noexcept {
    ArmVec arm[2];
    for (std::size_t s = 0; s < 2; ++s) arm[s] = A * in.segment<6>(static_cast<Eigen::Index>(6 * s));
    if (in.data() != out.data()) out = in;
    for (std::size_t s = 0; s < 2; ++s) out.segment<6>(static_cast<Eigen::Index>(6 * s)) = arm[s];
  }
  static void applyTransposed(const Mat6& A, const Eigen::Ref<const VecX>& in, Eigen::Ref<VecX> out) noexcept {
    ArmVec arm[2];
    for (std::size_t s = 0; s < 2; ++s) arm[s] = A.transpose() * in.segment<6>(static_cast<Eigen::Index>(6 * s));
    if (in.data() != out.data()) out = in;
    for (std::size_t s = 0; s < 2; ++s) out.segment<6>(static_cast<Eigen::Index>(6 * s)) = arm[s];
  }

  CableCouplingParams params_;
  Mat6 C_;
  Mat6 Cinv_;
};

}  // namespace domo::body
