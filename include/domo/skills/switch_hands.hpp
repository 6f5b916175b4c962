#pragma once
// SwitchHands (thesis §10.1, Fig. 10-1, Fig. 10-2): passes a roughly cylindrical object from the hand
// that holds it (the holder) to the other hand (the receiver).
//
//   Ready         Using TipUse, acquire an object and localize its distal tip.
//   Precondition  Using TipPose and WatchHand, bring both hands into the field-of-view.
//   Compensatory  Lower the stiffness of the grasping arm to assist contact detection. Use TipPose to
//                 point the object tip at the camera.
//   Control       Using PalmServo, visually servo the palm of the empty hand to be just below the tip.
//   Control       Using CompliantLower, lower the empty hand through force control.
//   Control       When ContactDetect is signaled by the grasping arm, use PowerGrasp to secure a grasp
//                 with the empty hand.
//   Success       Detect success when GraspDetect is true for both hands. Release the initial grasp
//                 and relinquish control.
//   "If a grasp is not made or contact is not detected, SwitchHands reattempts the process."
//
// Ours (docs/two-hands.md): Ready waits for GraspDetect on the holder and an x̂_t on the tip wire
// (TipEstimate's output: TipUse's Detect; TipUse itself is a task skill on the same arm, so SwitchHands
// does not run it); TipPose's role with Domo's 2-DOF wrist is a search over the holder's wrist angles
// at a canonical wrist position for the posture that points the estimated axis (grasp centre → x̂_t)
// along tip_direction_W, reached by PostureMove (as TipUse's presentation and SurfacePlace's
// alignment); the receiver first goes (PostureMove) to a canonical posture with the palm facing down
// approach_height above the palm goal, then PalmServo brings its palm point p_t to the goal,
// clearance above the object's axis grip_from_tip back from x̂_t, all through forward kinematics of
// the measured joints. Stages: Precondition = both canonical poses + PalmServo; Detect = the lowered
// holder stiffness (StiffnessAdapt), CompliantLower on the receiver until ContactDetect on the holder;
// Control = PowerGrasp on the receiver (CompliantLower still pressing) until its GraspDetect; Success =
// GraspRelease on the holder while the receiver keeps its grasp, the open holder withdraws (RetractArm)
// for withdraw_time, then the receiver is relinquished too. A missed contact
// (CompliantLower past max_descent or lower_timeout) or grasp (grasp_timeout) goes back to
// Precondition, at most max_attempts in all. Activation: raised on the holder's task arbitrator; the
// skill also needs the receiver's. Ticks never allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules SwitchHands coordinates (references: never missing).
struct SwitchHandsModules {
  ArmPrimitives holder;
  ArmPrimitives receiver;
  slate::Wire<ObjectTip>& tip;  // x̂_t of the object in the holder's {H} (TipEstimate)
  PostureMove& holder_move;
  PostureMove& receiver_move;
  PalmServo& palm;              // on the receiver
  WatchHand& watch;             // watching the receiver
  CompliantLowerModule& lower;  // on the receiver
};

struct SwitchHandsParams {
  double task_priority = 1.0;  // fixed priority on both task arbitrators
  double move_boost = 3.0;     // raise of PostureMove on either arm
  double palm_boost = 3.0;     // raise of PalmServo on the receiver
  double lower_boost = 3.0;    // raise of CompliantLower on the receiver
  double watch_boost = 2.0;    // raise of WatchHand on the head
  double grasp_boost = 2.0;    // raise of PowerGrasp on the receiver's hand, and on the holder's until Success
  double release_boost = 3.0;  // raise of GraspRelease on the holder's hand (above PowerGrasp's hold)
  // For the right hand holding; mirrored through the x–z plane (y → −y) for the left (ours):
  Vec3 holder_wrist_W = Vec3(0.40, -0.17, 0.12);  // m: the holder's canonical wrist position
  Vec3 tip_direction_W = Vec3(0.0, 1.0, 0.0);     // the object's axis toward the receiver, horizontal
  Vec3 palm_point_H = Vec3(0.015, 0.0, 0.05);     // p_t (SurfacePlaceParams::palm_point_H)
  double grip_from_tip = 0.10;      // m: the receiver's palm goes over the axis this far back from x̂_t (ours)
  double clearance = 0.05;          // m: p_t this far above the object's surface after PalmServo (ours)
  double approach_height = 0.06;    // m: the canonical pose's p_t this much higher still (ours)
  double lowered_stiffness = 0.3;   // Kps of the holder while the receiver comes down (ours)
  double stiffness_priority = 3.0;  // on the holder's stiffness arbitrators (above PostureMove's 2)
  double settle_time = 0.3;         // s: arrived and still before the next step; ContactDetect ignored before (ours)
  double move_timeout = 10.0;       // s for the canonical poses (ours)
  double servo_timeout = 6.0;       // s for PalmServo (ours)
  double servo_tolerance = 0.01;    // m: PalmServo's palm this close to its goal counts as there (ours)
  double lower_timeout = 4.0;       // s (ours)
  double grasp_timeout = 2.0;       // s for the receiver's GraspDetect (ours)
  double grasp_time = 0.3;          // s the receiver's grasp must hold before the release (ours)
  double release_timeout = 3.0;     // s for the holder's fingers to open and it to withdraw (ours)
  double withdraw_time = 1.0;       // s the open holder retracts before the receiver is relinquished (ours)
  double grasp_grace = 0.3;         // s: the holder's grasp signalled this recently still counts (as TipUse)
  // s: in Success the receiver's grasp counts as lost only after GraspDetect is off this long (ours: while
  // the holder lets go the spoon shifts and GraspDetect's knuckle-speed rule drops for up to ~0.5 s)
  double drop_grace = 1.0;
  int max_attempts = 3;  // attempts before giving up (ours)
  slate::ManualSkillParams skill{};
  void validate() const;
};

enum class SwitchHandsOutcome : std::uint8_t {
  none,
  switched,
  no_plan,
  missed_contact,
  missed_grasp,
  dropped,
  timeout
};
const char* toString(SwitchHandsOutcome o) noexcept;

/// Why the last attempt was repeated (none: it was not).
enum class SwitchHandsRetry : std::uint8_t { none, no_contact, no_grasp };
const char* toString(SwitchHandsRetry r) noexcept;

/// The postures of one attempt, planned from x̂_t and the measured holder (model only).
struct SwitchHandsPlan {
  bool ok = false;
  ArmVec holder_q = ArmVec::Zero();    // the holder's canonical posture (tip along tip_direction_W)
  ArmVec receiver_q = ArmVec::Zero();  // the receiver's canonical posture (palm down above the goal)
  double axis_error = 0.0;             // rad between the planned axis and tip_direction_W
  double palm_error = 0.0;             // rad between the planned palm normal and straight down
};

/// The holder's posture with the wrist at wrist_W whose R·axis_H is nearest dir_W (a search over the
/// 2-DOF wrist); false if no posture within the limits.
bool planHolderPosture(const kinematics::ArmKit& kit, const Vec3& wrist_W, const Vec3& axis_H, const Vec3& dir_W,
                       ArmVec& q, double& error) noexcept;
/// The receiver's posture with p_t at palm_W, the palm normal (+x_H) nearest straight down and the
/// fingers (+z_H) across axis_W; false if none within the limits.
bool planReceiverPosture(const kinematics::ArmKit& kit, const Vec3& palm_point_H, const Vec3& palm_W,
                         const Vec3& axis_W, ArmVec& q, double& error) noexcept;

class SwitchHands final : public slate::ManualSkill {
 public:
  SwitchHands(slate::Process& p, const SwitchHandsModules& modules, const SwitchHandsParams& params = {});

  SwitchHandsOutcome outcome() const noexcept { return outcome_; }
  /// Attempts in the current run (1 on the first).
  int attempts() const noexcept { return attempts_; }
  SwitchHandsRetry lastRetry() const noexcept { return last_retry_; }
  const SwitchHandsPlan& plan() const noexcept { return plan_; }
  /// The receiver's palm goal ({W}) of the current attempt, from x̂_t through the measured holder.
  const Vec3& palmGoal() const noexcept { return palm_goal_; }
  /// Process time ContactDetect on the holder signalled in the last attempt (−1: not).
  double contactTime() const noexcept { return contact_time_; }
  const SwitchHandsParams& params() const noexcept { return params_; }

 protected:
  bool activated() override;
  bool ready() override;
  slate::StageResult precondition() override;
  slate::StageResult detect() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

 private:
  enum class Step : std::uint8_t { poses, servo };
  Vec3 mirrored(const Vec3& v) const noexcept;
  /// The object's axis point under the receiver's palm and the axis, {W}, measured holder.
  void objectAxis(Vec3& point_W, Vec3& axis_W) const noexcept;
  slate::StageResult retry(SwitchHandsRetry why) noexcept;
  void hold(slate::Writer<PostureGoal>& w, PostureGoal& g, const ArmVec& q) noexcept;
  void requestTare() noexcept;
  bool receiverHolds() noexcept;

  SwitchHandsModules m_;
  SwitchHandsParams params_;
  slate::Reader<GraspPercept> holder_grasp_, receiver_grasp_;
  slate::Reader<ContactState> contact_;
  slate::Reader<std::uint32_t> tare_now_;
  slate::Writer<std::uint32_t> tare_;
  slate::Reader<ObjectTip> tip_;
  slate::Reader<MotorStatus> holder_move_status_, receiver_move_status_, release_status_;
  slate::Reader<TipControlStatus> palm_status_;
  slate::Reader<CompliantLowerStatus> lower_status_;
  slate::Writer<PostureGoal> holder_goal_, receiver_goal_;
  slate::Writer<TipTarget> palm_target_;
  slate::Writer<Stamped<Vec3>> watch_point_;
  control::ArmStiffnessRequest holder_stiffness_;
  slate::Raise holder_move_raise_, receiver_move_raise_, palm_raise_, lower_raise_, watch_raise_, grasp_raise_,
      hold_raise_, release_raise_;
  SwitchHandsPlan plan_;
  PostureGoal holder_posture_{}, receiver_posture_{};
  Vec3 palm_goal_ = Vec3::Zero();
  ObjectTip tip_used_;
  Step step_ = Step::poses;
  SwitchHandsOutcome outcome_ = SwitchHandsOutcome::none;
  SwitchHandsRetry last_retry_ = SwitchHandsRetry::none;
  int attempts_ = 0;
  std::uint32_t requested_tare_ = 0;
  double grasped_at_ = -1.0;
  double receiver_grasped_at_ = -1.0;
  double since_ = -1.0;
  double contact_time_ = -1.0;
  bool finished_ = false;
};

}  // namespace domo::skills
