#pragma once
// The arm primitives of the cooperative skills, as Slate modules on one arm (thesis Appendix A):
//
//   RetractArm.<side>   (Appendix A 23: "Brings an arm to the robot's side") — the arm's default
//                       module: it always requests the arm at a fixed priority, so whenever a skill
//                       relinquishes the arm "RetractArm brings the grasped object to the robot's
//                       side" (§8.2). A minimum-jerk move to the retract posture, then holds it.
//   PersonReach.<side>  (Appendix A 19: "Reaches towards a person") — "If PersonDetect finds a face at
//                       location xS = [θ, φ, r], then PersonReach uses the inverse kinematic model to
//                       reach to the target [θ, φ + π/4, r]. This location should be near the
//                       person's midriff" (§8.2). Its fixed priority is below RetractArm's: it acts
//                       only while a skill raises it. Each time it takes the arm it computes the
//                       target from the face in the SES, puts the wrist reach_distance from the
//                       shoulder toward it (the swivel IK with the canonical posture's φ, §4.3.3)
//                       and moves there with lowered stiffness.
//
// In libdomo's SES φ is positive upward (docs/attention.md), so the thesis's "φ + π/4" toward the
// midriff is φ − π/4 here (elevation_offset). Both modules request their stiffness from
// StiffnessAdapt (§7.1) while they own the arm, and command the Kps it grants. Their status is on
// "<name>.Status" (MotorStatus). The ticks never allocate.
#include <string>

#include "domo/attention/sensory_egosphere.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/motor_module.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

/// The measured angles and rates of one arm (arm order) in the bridge's latest state.
inline ArmVec measuredArm(const robot::RobotBridge& b, body::Side side) noexcept {
  return b.state().angle.segment<6>(static_cast<Eigen::Index>(body::armBegin(side)));
}
inline ArmVec measuredArmRates(const robot::RobotBridge& b, body::Side side) noexcept {
  return b.state().velocity.segment<6>(static_cast<Eigen::Index>(body::armBegin(side)));
}

struct RetractArmParams {
  // rad, arm order: the hand in front at the side, forearm forward (ours; mirrored for the left arm by the
  // URDF's symmetry)
  ArmVec posture = (ArmVec() << 0.25, 0.15, 0.0, 1.3, 0.0, 0.0).finished();
  double fixed_priority = 1.0;      // on the arm arbitrator: the default arm module
  double stiffness = 0.6;           // Kps requested while retracting and holding (ours)
  double stiffness_priority = 1.0;  // on the arm's stiffness arbitrators
  double max_speed = 0.8;           // rad/s: joint speed of the move (ours)
  double min_duration = 1.0;        // s
  double arrived_tolerance = 0.08;  // rad: arrived when every joint is this close after the move
  int period_ms = 10;
};

class RetractArm final : public ArmMotorModule {
 public:
  RetractArm(slate::Process& p, const BodyModules& body, body::Side side, const RetractArmParams& params = {});

 private:
  void update() noexcept;

  RetractArmParams params_;
};

struct PersonReachParams {
  double fixed_priority = 0.5;  // on the arm arbitrator: below RetractArm, active only when raised by a skill
  // rad added to φ of the face: the thesis's +π/4 (§8.2) in libdomo's φ-up SES
  double elevation_offset = -0.7853981633974483;
  double reach_distance = 0.44;  // m: the wrist goes this far from the shoulder centre toward the target (ours)
  double min_height = -0.05;     // m: the wrist target is kept between these heights in {W} (ours: above the table,
  double max_height = 0.40;      //    below the head)
  double min_forward = 0.25;     // m: ... and at least this far in front of the torso (ours)
  // wrist roll, pitch of the reach (rad); "this desired orientation is directed by an external module"
  Vec2 wrist = Vec2::Zero();
  double stiffness = 0.5;           // Kps while reaching (ours; lowered, §8.2)
  double stiffness_priority = 1.0;  // on the arm's stiffness arbitrators
  double max_speed = 0.8;           // rad/s (ours)
  double min_duration = 1.2;        // s
  double still_speed = 0.05;        // rad/s: arrived when the move is over and every joint is slower than this
  int period_ms = 10;
  attention::EgoSphereParams ses{};  // the SES frame of PersonDetect (its origin)
};

/// An optional input of PersonReach: the wrist angles of the reach (e.g. the Give-and-Take
/// experiment's wrist rotations, §8.3.1). Written by an external module; valid = false keeps the params'.
struct ReachOrientation {
  bool valid = false;
  Vec2 wrist = Vec2::Zero();  // wrist roll, pitch, rad
  // Instead of the wrist roll: turn the wrist so that the power-grasp axis makes this signed angle
  // with gravity (rad, graspAxisToGravity; §8.3.1's [0°, −45°, 90°]); the pitch stays wrist[1].
  bool by_grasp_axis = false;
  double grasp_axis_to_gravity = 0.0;
};

/// The signed angle (rad, in (−π/2, π/2]) between the power-grasp axis of a hand at R_W_H and gravity
/// (§8.3.1: "the angle formed between z_W and gravity"): 0 when the axis is vertical, ±π/2 when it is
/// horizontal, measured in the palm's plane about the palm normal. libdomo's grasp axis is the palm's
/// width axis, y_H (the thesis's z_H; docs/skills.md); the palm normal is x_H.
double graspAxisToGravity(const Mat3& R_W_H) noexcept;

class PersonReach final : public ArmMotorModule {
 public:
  PersonReach(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<PersonState>& person,
              const PersonReachParams& params = {}, slate::Wire<ReachOrientation>* orientation = nullptr);
  /// The wrist target of the current reach ({W}) and the posture solved for it.
  const Vec3& target() const noexcept { return target_W_; }
  const ArmVec& goal() const noexcept { return trajectory_.goal(); }
  /// The wrist point the reach would go to for a face at x_S (no arm motion; false if unreachable).
  bool reachTarget(const attention::SesPoint& face, Vec3& wrist_W, ArmVec& q) const noexcept;
  /// The wrist roll within its limits that brings the grasp axis of posture q nearest to `angle`
  /// (graspAxisToGravity), written into q[4]; returns the angle reached.
  double turnWristToGraspAxis(ArmVec& q, double angle) const noexcept;

 private:
  void update() noexcept;

  PersonReachParams params_;
  const kinematics::ArmKit& kit_;
  attention::EgoSphereFrame frame_;
  slate::Reader<PersonState> person_;
  slate::Reader<ReachOrientation> orientation_;
  bool has_orientation_ = false;
  Vec3 target_W_ = Vec3::Zero();
};

}  // namespace domo::skills
