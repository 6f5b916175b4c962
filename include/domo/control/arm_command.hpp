#pragma once
// One arm's command to the DSP layer: per joint a desired angle, a stiffness Kps ∈ [0, 1] and a bias
// torque (Eq. 4.4, thesis §4.3.2), in arm order (joints.hpp). It is the robot interface's
// robot::ArmCommand, so a skill writes what these controllers produce straight to the arm's wire
// (robot::RobotBridge::claimArm).
#include <array>

#include "domo/actuation/joint_controller.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/body/joints.hpp"
#include "domo/robot/types.hpp"

namespace domo::control {

using ArmVec = body::ArmModel::ArmVec;
using ArmCommand = robot::ArmCommand;  // {joints: 6 × {angle, stiffness, bias_torque, mode}}

/// Angle-mode commands with one stiffness for the arm and a bias torque per joint.
inline ArmCommand makeArmCommand(const ArmVec& angle, double stiffness, const ArmVec& bias_torque) noexcept {
  ArmCommand c{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    c.joints[i].angle = angle[k];
    c.joints[i].stiffness = stiffness;
    c.joints[i].bias_torque = bias_torque[k];
    c.joints[i].mode = actuation::JointMode::angle;
  }
  return c;
}

/// Copies an arm command into a whole-robot command array (joints.hpp order).
template <typename JointCommands>
inline void placeArmCommand(body::Side side, const ArmCommand& arm, JointCommands& all) noexcept {
  for (std::size_t i = 0; i < body::kArmDof; ++i) all[body::armBegin(side) + i] = arm.joints[i];
}

}  // namespace domo::control
