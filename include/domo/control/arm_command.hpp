#pragma once
// One arm's command to the DSP layer: per joint a desired angle, a stiffness Kps ∈ [0, 1] and a bias
// torque (Eq. 4.4, thesis §4.3.2), in arm order (joints.hpp). The controllers of this layer produce
// it; a skill copies it into the robot command for the arm it owns.
#include <array>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/body/joints.hpp"

namespace domo::control {

using ArmVec = body::ArmModel::ArmVec;
using ArmCommand = std::array<actuation::JointCommand, body::kArmDof>;

/// Angle-mode commands with one stiffness for the arm and a bias torque per joint.
inline ArmCommand makeArmCommand(const ArmVec& angle, double stiffness, const ArmVec& bias_torque) noexcept {
  ArmCommand c{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    c[i].angle = angle[k];
    c[i].stiffness = stiffness;
    c[i].bias_torque = bias_torque[k];
    c[i].mode = actuation::JointMode::angle;
  }
  return c;
}

/// Copies an arm command into a whole-robot command array (joints.hpp order).
template <typename JointCommands>
inline void placeArmCommand(body::Side side, const ArmCommand& arm, JointCommands& all) noexcept {
  for (std::size_t i = 0; i < body::kArmDof; ++i) all[body::armBegin(side) + i] = arm[i];
}

}  // namespace domo::control
