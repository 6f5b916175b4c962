#pragma once
// The hand commands of PowerGrasp and GraspRelease (thesis Appendix A: "PowerGrasp: Forms a power
// grasp with the hand", "GraspRelease: Opens the fingers on a hand"). The power grasp is force
// controlled (§7.3: "Because the power grasp is force controlled, we can manually apply
// disturbances to the object ... the fingers will maintain contact with the object"): the three
// knuckle SEAs are commanded toward their upper limit with zero joint stiffness and a closing bias
// torque, so each finger presses with that torque wherever the object stops it (Eq. 4.4 with
// Kps = 0 is τ = G + τ_bias). The same command is used to train GraspAperture
// (examples/train_grasp_aperture.cpp), so g_a(Θ) is learned on the grasps the robot makes.
#include "domo/body/joints.hpp"
#include "domo/robot/types.hpp"

namespace domo::skills {

struct PowerGraspParams {
  double close_angle = 1.4;  // rad: desired knuckle angle, the upper joint limit (the fingers close until stopped)
  double stiffness = 0.0;    // Kps of the knuckles: 0 = pure force control (§7.3)
  // N m: closing bias torque per knuckle (ours; the hand SEAs give about 5 N at the tip, §4.2.1)
  double grip_torque = 0.3;
  double spread = 0.0;            // rad: spread angle for a cylinder (fingers side by side)
  double spread_stiffness = 1.0;  // Kps of the spread joint
};

struct GraspReleaseParams {
  double open_angle = 0.0;  // rad: knuckles fully open
  double stiffness = 1.0;   // Kps of the knuckles while opening and holding open
  double spread = 0.0;      // rad
};

/// The four hand joints (finger0..2, spread) closing in a power grasp.
inline robot::HandCommand powerGraspCommand(const PowerGraspParams& p = {}) noexcept {
  robot::HandCommand c{};
  for (std::size_t k = 0; k < 3; ++k) {
    c.joints[k] = robot::JointCommand{p.close_angle, p.stiffness, p.grip_torque, robot::JointMode::angle};
  }
  c.joints[3] = robot::JointCommand{p.spread, p.spread_stiffness, 0.0, robot::JointMode::angle};
  return c;
}

/// The four hand joints opening (and held open).
inline robot::HandCommand graspReleaseCommand(const GraspReleaseParams& p = {}) noexcept {
  robot::HandCommand c{};
  for (std::size_t k = 0; k < 3; ++k)
    c.joints[k] = robot::JointCommand{p.open_angle, p.stiffness, 0.0, robot::JointMode::angle};
  c.joints[3] = robot::JointCommand{p.spread, p.stiffness, 0.0, robot::JointMode::angle};
  return c;
}

}  // namespace domo::skills
