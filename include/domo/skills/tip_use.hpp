#pragma once
// TipUse (thesis §9.5.4, Fig. 9-15; Appendix A: "Takes an object, finds its tip and controls the tip
// for a task"):
//
//   Ready         Wait for GraspDetect to signal a power grasp on an object.
//   Precondition  Predict the location of the object's tip using TipPriors. Make the predicted tip
//                 visible to the camera using TipPose. Use WatchHand to direct the eye gaze to the hand.
//   Compensatory  Use WristWiggle to assist perception by generating motion at the wrist.
//   Detect        Use TipEstimate to detect the tip and estimate its true location.
//   Control       Use TipServo to visually servo the tip through a desired trajectory.
//
// Ours (docs/tip.md "TipUse"): the template runs Compensatory before Precondition, so the wiggle is
// raised inside Detect, after the presentation, while TipEstimate collects (as AssistedGrasp and
// SurfacePlace order their stages); the presentation is a joint move (PostureMove) to the posture
// presentTip finds for x_q at depth z_c = ‖x_q‖ f/u — TipPose's role with the 2-DOF wrist; the head
// holds its WatchHand posture while the wrist wiggles ("the arm and head maintain this posture but the
// wrist is allowed to move"). The desired trajectory is the goal wire "TipUse.<side>.Goal" (TipTarget,
// written by the task that uses the tool), with WatchHand's gaze on x̂_t (ours, watch_tip); Success: TipServo reports the tip arrived at a goal marked
// final. Recovery: an estimate that says "no tip" wiggles again (at most max_estimates times, then the
// skill fails); losing the grasp returns to Ready (the template's readiness rule); TipServo not
// arriving within servo_timeout re-estimates the tip (back to Precondition: present, wiggle again), once.
// Activation: raised on the arm's task arbitrator, like the other task skills. Ticks never allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_estimate.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_presentation.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules TipUse coordinates, for one arm (references: never missing).
struct TipUseModules {
  ArmPrimitives arm;
  slate::Wire<ObjectTip>& prior;  // TipPriors' x_q
  PostureMove& present;
  WatchHand& watch;
  WristWiggle& wiggle;
  TipEstimate& estimate;
  TipServo& servo;
};

/// What the task asks of TipUse ("TipUse.<side>.Goal").
struct TipUseGoal {
  TipTarget target;    // where the tip should go ({W})
  bool final = false;  // arriving there completes the skill
};

struct TipUseParams {
  double task_priority = 1.0;                 // fixed priority on the task arbitrator
  double present_boost = 3.0;                 // raise of PostureMove on the arm
  double watch_boost = 2.0;                   // raise of WatchHand on the head
  double wiggle_boost = 3.0;                  // raise of WristWiggle on the arm
  double servo_boost = 3.0;                   // raise of TipServo on the arm
  Vec3 default_tip_H = Vec3(0.0, 0.2, 0.05);  // m: x_q when TipPriors has none (ours: a 20 cm tool past the fingers)
  // The presentation (ours, docs/tip.md): by default the measured posture of the wiggle experiments — the
  // wrist at present_wrist_W with wrist angles present_wrist, the gaze on the middle of hand and x_q; with
  // search_presentation, presentTip's search (z_c = ‖x_q‖ f/u), which does not yet leave the tip in view
  // reliably under WatchHand's residual gaze error.
  Vec3 present_wrist_W = Vec3(0.40, -0.05, 0.35);
  Vec2 present_wrist = Vec2(1.5, 0.4);
  bool search_presentation = false;
  TipPresentationParams presentation{};
  vision::CameraIntrinsics camera{};  // the eye's (nominal) intrinsics
  double centred_time = 0.3;  // s the gaze must be centred, or hand and predicted tip in view, before the wiggle (ours)
  double view_margin = 0.15;  // of the image size kept free at the border for "in view" (ours)
  int max_estimates = 3;      // wiggles before giving up (ours)
  double arrived_time = 0.3;  // s TipServo must report arrived, or be within goal_tolerance, at a final goal (ours)
  double goal_tolerance = 0.01;  // m: the controlled tip this close to a final goal counts as there (ours)
  double servo_timeout = 10.0;   // s without arriving → re-estimate once (ours)
  bool watch_tip = true;         // Control: WatchHand keeps the gaze on x̂_t (ours)
  // s: a grasp GraspDetect stopped signalling this recently still counts (ours: its knuckle-speed rule
  // drops for ~0.1 s when the arm stops hard at the edge of its reach)
  double grasp_grace = 0.3;
  slate::ManualSkillParams skill{};
  void validate() const;
};

/// TipServo's parameters for TipUse: σ = 0.002 rad/(N m) (ours: with the spoon held at the presentation
/// posture the default 0.003 oscillates and diverges for 2 of 8 estimated tips, docs/tip.md "TipUse").
TipServoParams tipUseServoParams();

enum class TipUseOutcome : std::uint8_t { none, arrived, no_presentation, no_tip, lost };
const char* toString(TipUseOutcome o) noexcept;

class TipUse final : public slate::ManualSkill {
 public:
  /// `eye_W` comes from the body model: the right eye's pose is taken from the measured head each time.
  TipUse(slate::Process& p, const TipUseModules& modules, const TipUseParams& params = {});

  slate::Wire<TipUseGoal>& goal() noexcept { return *goal_wire_; }
  TipUseOutcome outcome() const noexcept { return outcome_; }
  const TipPresentation& presentation() const noexcept { return presentation_; }
  /// Wiggles (TipEstimate runs) in the current attempt.
  int estimates() const noexcept { return estimates_; }
  int reEstimates() const noexcept { return re_estimates_; }
  const ObjectTip& tip() const noexcept { return tip_; }
  const TipUseParams& params() const noexcept { return params_; }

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
  TipUseModules m_;
  TipUseParams params_;
  HandEye eyes_;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<ObjectTip> prior_;
  slate::Reader<ObjectTip> estimate_;
  slate::Reader<MotorStatus> present_status_;
  slate::Reader<WatchHandStatus> watch_status_;
  slate::Reader<TipControlStatus> servo_status_;
  slate::Writer<PostureGoal> present_goal_;
  slate::Writer<Stamped<Vec3>> watch_point_;
  slate::Writer<TipTarget> servo_target_;
  slate::Wire<TipUseGoal>* goal_wire_ = nullptr;
  slate::Reader<TipUseGoal> goal_;
  slate::Raise present_raise_, watch_raise_, wiggle_raise_, servo_raise_;
  TipPresentation presentation_;
  PostureGoal posture_{};
  ObjectTip tip_;
  TipUseOutcome outcome_ = TipUseOutcome::none;
  std::uint32_t estimate_seen_ = 0;
  int estimates_ = 0;
  int re_estimates_ = 0;
  bool re_estimated_ = false;
  double grasped_at_ = -1.0;
  double centred_since_ = -1.0;
  double arrived_since_ = -1.0;
  bool finished_ = false;
};

}  // namespace domo::skills
