#pragma once
// SurfacePlace (thesis §7.5, Fig. 7-9; Appendix A 27: "Places a grasped object on a surface") with
// SurfaceReach (Appendix A 28: "Reaches to just above a known surface") and the placement rule:
//
//   alignment axis   a = x_t − p_t   (x_t the object's tip, p_t the palm centre, both in {H})
//   stability        η = g_a(Θ) / ‖a‖
//   "An object with η < 0.25 or g_a(Θ) < 30mm is first rotated so a is parallel to the surface (lying
//   down) because it would likely fall over if placed upright."
//
// Fig. 7-9:
//   Ready          Wait until SurfaceTest detects a useable surface, GraspDetect signals a grasp on an
//                  object, and TipEstimate finds the alignment axis of the object.
//   Precondition   Estimate if the object is to be placed upright or lying down. Use SurfaceReach and
//                  TipPose to reach to above the surface and align the object to the surface.
//   Compensatory   Use StiffnessAdapt to decrease the wrist stiffness, allowing the object to
//                  self-align during contact.
//   Control        Use CompliantLower to lower the object on to the surface.
//   Success        When ContactDetect is signaled, release the grasp and relinquish control to RetractArm.
//
// Ours (docs/surface.md): the tip x_t comes on a wire (TipEstimate's output in the full system; the
// tests and the example write it); SurfaceReach (surface_reach.hpp, raised in Precondition) aligns the
// axis with a search over Domo's two wrist angles — the role of TipPose with Domo's 2-DOF wrist; once it
// arrived the skill holds the arm there and measures the held load at rest; the lowered wrist stiffness
// (Compensatory) takes effect as CompliantLower starts, at Kps = 0 with that load fed forward; contact is
// the hand stalling on the surface or ContactDetect; after the release the palm withdraws a few
// centimetres away from the object before RetractArm takes the arm.
#include <cstdint>

#include "domo/body/arm_model.hpp"
#include "domo/control/compliant_lower.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/surface_reach.hpp"
#include "domo/skills/surface_test.hpp"
#include "domo/skills/tip_percepts.hpp"

namespace domo::skills {

// --- the placement rule (§7.5) --------------------------------------------------------------------------

struct PlacementParams {
  double min_stability = 0.25;  // η below this → lying down (§7.5)
  double min_aperture = 0.030;  // m: g_a below this → lying down (§7.5)
};

struct PlacementDecision {
  Status status = Status::invalid_input;  // ok, or invalid_input (non-finite, g_a ≤ 0 or ‖a‖ ≈ 0)
  double stability = 0.0;                 // η = g_a / ‖a‖
  double aperture = 0.0;                  // the g_a used, m
  double axis_length = 0.0;               // the ‖a‖ used, m
  Placement placement = Placement::lying_down;
  bool ok() const noexcept { return status == Status::ok; }
};

/// η = g_a(Θ) / ‖a‖ with a = x_t − p_t (§7.5); the upright / lying-down choice.
PlacementDecision choosePlacement(double grasp_aperture, const Vec3& alignment_axis,
                                  const PlacementParams& p = {}) noexcept;

// --- SurfacePlace ------------------------------------------------------------------------------------------

struct SurfacePlaceParams {
  double task_priority = 1.0;       // fixed priority on the task arbitrator
  double arm_priority = 2.0;        // on the arm arbitrator: above RetractArm's 1.0
  double release_boost = 3.0;       // raise of GraspRelease above a holding PowerGrasp
  double stiffness_priority = 2.0;  // on the stiffness arbitrators
  PlacementParams placement{};
  // p_t: the palm centre in {H}, m (the palm's contact face, docs/control.md)
  Vec3 palm_point_H = Vec3(0.015, 0.0, 0.05);
  double reach_boost = 3.0;      // raise of SurfaceReach above this skill's own arm priority
  double reach_stiffness = 0.5;  // Kps while holding above the surface and withdrawing (ours)
  // Kps of the wrist once above the surface: "decrease the wrist stiffness" (§7.5; Fig. 7-10 tests 0, 0.5, 1)
  double wrist_stiffness = 0.2;
  // Ours: the held object's load (measured joint torques minus the arm's modelled gravity, averaged while
  // the arm rests above the surface) is added to CompliantLower's bias, so that at Kps = 0 the object's
  // weight neither drops the arm nor turns the limp wrist (docs/surface.md)
  bool compensate_load = true;
  double max_speed = 0.6;     // rad/s of the withdrawal's joint move (ours)
  double still_speed = 0.02;  // m/s: at rest (ours)
  double still_time = 0.3;    // s (ours)
  // f_z (the thesis measured about 4 N at the hand, §7.5.1), max_descent, and (ours) a viscous 60 N s/m at
  // the hand: the descent at most f_z/b ≈ 7 cm/s, so that the object does not strike the surface
  control::CompliantLowerParams lower{4.0, 0.25, 60.0};
  double stall_speed = 0.01;        // m/s: the object stopped on the surface (ours)
  double stall_time = 0.15;         // s (ours)
  double min_descent = 0.02;        // m the hand must have come down before a stall counts (ours)
  double min_descent_time = 0.3;    // s (ours)
  double settle_time = 0.4;         // s before ContactDetect counts (ours)
  double release_time = 1.2;        // s: the longest the fingers take to open (ours)
  double withdraw_distance = 0.07;  // m the palm moves away from the object after the release (ours)
  double withdraw_time = 1.0;       // s (ours)
  double reach_timeout = 15.0;      // s: SurfaceReach (both moves) not at rest → fail (ours)
  double lower_timeout = 5.0;       // s (ours)
  slate::ManualSkillParams skill{};

  void validate() const;
};

class SurfacePlace final : public slate::ManualSkill {
 public:
  SurfacePlace(slate::Process& p, const SurfaceModules& modules, slate::Wire<SurfaceModel>& surface,
               SurfaceReach& reach, const SurfacePlaceParams& params = {});
  /// The object's tip in {H} ("<name>.Tip"; TipEstimate's output in the full system).
  slate::Wire<ObjectTip>& tipWire() noexcept { return *tip_wire_; }
  const PlacementDecision& decision() const noexcept { return decision_; }
  /// Angle between a and its goal direction at the SurfaceReach posture (rad).
  double alignmentError() const noexcept { return reach_plan_->alignment_error; }
  const ArmVec& reachGoal() const noexcept { return reach_plan_->goal; }
  double contactTime() const noexcept { return contact_time_; }
  /// The load torque (measured minus modelled gravity) fed forward during the last lowering, N m.
  const ArmVec& loadTorque() const noexcept { return load_; }
  /// The stage in which the last attempt failed (Wait if it succeeded).
  slate::Stage failedIn() const noexcept { return failed_in_; }
  /// False if no SurfaceReach posture was found for the last attempt.
  bool planned() const noexcept { return planned_; }
  /// The last goal this skill gave SurfaceReach.
  const SurfaceReachGoal& reachRequest() const noexcept { return reach_goal_; }
  const SurfacePlaceParams& params() const noexcept { return params_; }

 protected:
  bool activated() override;
  bool ready() override;
  slate::StageResult precondition() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

 private:
  bool requestReach() noexcept;
  bool lostArm() const noexcept;
  void releaseArm() noexcept;

  SurfaceModules m_;
  SurfacePlaceParams params_;
  const body::ArmModel& arm_;  // the kit's
  const kinematics::SwivelIK& ik_;
  const kinematics::CanonicalPostures& postures_;
  control::CompliantLower lower_;
  slate::Reader<SurfaceModel> surface_;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<ContactState> contact_;
  slate::Reader<ObjectTip> tip_;
  slate::Wire<ObjectTip>* tip_wire_ = nullptr;
  slate::Reader<MotorStatus> release_status_;
  slate::Writer<robot::ArmCommand> arm_cmd_;
  control::ArmStiffnessRequest stiffness_;
  slate::Raise release_raise_;  // GraspRelease on the hand
  slate::Raise reach_raise_;    // SurfaceReach on the arm
  slate::Writer<SurfaceReachGoal> reach_goal_out_;
  slate::Reader<MotorStatus> reach_status_;
  slate::Reader<SurfaceReachPlan> reach_plan_;
  SurfaceReachGoal reach_goal_;
  JointTrajectory trajectory_;
  PlacementDecision decision_;
  ArmVec hold_q_ = ArmVec::Zero();
  bool above_ = false;                // SurfaceReach arrived: the skill holds the arm above the surface
  ArmVec load_sum_ = ArmVec::Zero();  // Σ (τ_measured − G(Θ)) while at rest above the surface
  int load_samples_ = 0;
  ArmVec load_ = ArmVec::Zero();  // the held object's load torque fed forward while lowering
  double still_since_ = -1.0;
  double stall_since_ = -1.0;
  double last_hand_z_ = 0.0;
  double contact_time_ = -1.0;
  bool planned_ = false;
  ArmVec lower_start_q_ = ArmVec::Zero();
  slate::Stage failed_in_ = slate::Stage::wait;
  bool finished_ = false;
  bool withdrawing_ = false;
};

}  // namespace domo::skills
