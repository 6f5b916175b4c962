#pragma once
// ContainerInsert (thesis §10.3, Fig. 10-10): inserts a utensil held in one hand into a container.
//
//   Ready         Activate AssistedGrasp and wait for GraspDetect to be signaled.
//   Compensatory  Using ContainerPlace, lower the container onto a table and detect its insertion opening.
//   Precondition  Fixate the gaze on the hand. Using TipPose, bring the tip of the utensil, as predicted
//                 by TipPriors, approximately above the container opening.
//   Compensatory  Using WristWiggle, assist tip detection by generating utensil motion.
//   Detect        Estimate the location of the utensil tip using TipEstimate.
//   Control       Using TipServo, visually align the tip to the center of the opening.
//   Control       Using CompliantLower, insert the utensil into the container.
//   Success       Detect contact between the utensil and the bottom of the container.
//
// Ours (docs/containers.md): the container stands on the table (placed by the scenario; ContainerPlace
// is a separate skill); its opening is found by OpeningDetector outside the tick (InterestRegions on single
// images near the prior, 3D from the eye ray and the prior's rim height), read here from a LatestValue;
// the skill writes where the detector searches. Ready: GraspDetect and an x̂_t on the tip wire
// (TipEstimate's, from a wiggle before the skill, as SwitchHands). Precondition = look (WatchHand on the
// prior until min_sightings agreeing sightings), then the posture holding the utensil's axis (grasp centre
// → x̂_t) `tilt` below the horizontal with x̂_t approach_above over the opening (planTipPosture: a wrist and
// swivel search, TipPose's role with the 2-DOF wrist), reached by PostureMove, the gaze between x̂_t and the
// opening; Detect = optionally (max_estimates) a wiggle and a new x̂_t there; Control = TipPose brings x̂_t
// `above` over the aim point, then CompliantLower lowers x̂_t straight down (its "Point") until
// ContactDetect (tared at the start of the descent) or a stall; Success = x̂_t through the measured arm at
// least min_depth below the rim: held for hold_time, then done. Recovery: while approaching and above the
// opening, min_sightings sightings agreeing with each other and farther than `retarget` from the opening
// mean it moved: it is taken there and the approach planned again; a contact above the rim or no contact
// re-attempts from the look, at most max_attempts in all. Raised on the arm's task arbitrator. Ticks never
// allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/opening_percepts.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules ContainerInsert coordinates (references: never missing).
struct ContainerInsertModules {
  ArmPrimitives arm;                       // holds the utensil
  slate::Wire<ObjectTip>& tip;             // x̂_t in {H} (TipEstimate)
  PostureMove& move;                       // the approach posture
  WristWiggle& wiggle;                     // assists TipEstimate above the opening
  TipPoseModule& pose;                     // x̂_t onto the ray above the opening
  WatchHand& watch;                        // the gaze (watching this arm)
  CompliantLowerModule& lower;             // on this arm
  LatestValue<OpeningSighting>& openings;  // OpeningDetector's sightings (outside the tick)
  LatestValue<OpeningPrior>& search;       // where the detector searches (written here)
};

struct ContainerInsertParams {
  double task_priority = 1.0;  // fixed priority on the task arbitrator
  double move_boost = 3.0;     // raise of PostureMove
  double pose_boost = 3.0;     // raise of TipPose
  double wiggle_boost = 3.0;   // raise of WristWiggle
  double lower_boost = 3.0;    // raise of CompliantLower
  double watch_boost = 2.0;    // raise of WatchHand on the head
  double grasp_boost = 2.0;    // raise of PowerGrasp on the hand (keep holding the utensil)
  // The opening's prior (TipPriors' prediction for the container, §10.3.1; here the task's: where the
  // cup stands, the rim's height): centre ({W}, its z the rim plane) and radius.
  Vec3 opening_W = Vec3(0.41, -0.12, 0.045);
  double opening_radius = 0.04;
  Vec3 palm_point_H = Vec3(0.015, 0.0, 0.05);  // p_t; the grasp centre is g_a/2 out of the palm from it
  double tilt = 0.785398;  // rad: the utensil's axis below the horizontal (§10.3: "a 45 degree angle")
  double heading =
      1.7;  // rad: azimuth of the axis' horizontal part in {W} (ours: across the body; right hand, −y mirrored)
  double approach_above = 0.12;  // m: x̂_t over the rim after PostureMove, where the wrist wiggles (ours)
  double above = 0.04;           // m: x̂_t over the rim on the eye ray before the descent (ours)
  double min_depth = 0.02;       // m: x̂_t at least this far below the rim at contact: inserted (ours)
  // of the radius: the tip goes in this far past the opening's centre, away from the hand (ours: the
  // shaft at 45° then meets the near rim deeper down)
  double aim_offset = 0.3;
  double retarget = 0.025;    // m: sightings this far from the opening mean it moved (ours)
  int min_sightings = 3;      // agreeing sightings to find (or re-find) the opening (ours)
  double sighting_age = 0.5;  // s: older sightings are ignored (ours)
  double opening_gain = 0.3;  // weight of a new agreeing sighting in the opening's running mean (ours)
  double settle_time =
      0.3;  // s: arrived and still, or the gaze centred, before the next step; contact ignored before (ours)
  double look_timeout = 4.0;       // s (ours)
  double move_timeout = 8.0;       // s (ours)
  double servo_timeout = 5.0;      // s (ours)
  double servo_tolerance = 0.008;  // m: TipPose's x̂_t this close to its target counts as there (ours)
  double lower_timeout = 6.0;      // s (ours)
  double stall_speed = 0.01;       // m/s: the hand slower than this ... (ours, as SurfacePlace)
  double stall_time = 0.3;         // s: ... this long counts as a contact (ours)
  double hold_time = 0.5;          // s the inserted utensil is held before the skill is done (ours)
  double grasp_grace = 0.3;        // s: a grasp GraspDetect signalled this recently still counts (as TipUse)
  int max_attempts = 3;
  // Detect: wiggle and estimate x̂_t again above the opening (Fig. 10-10's Compensatory and Detect), at most
  // this many wiggles; 0: keep the x̂_t the skill started with (ours)
  int max_estimates = 0;
  slate::ManualSkillParams skill{};
  void validate() const;
};

enum class ContainerInsertOutcome : std::uint8_t { none, inserted, no_opening, no_plan, missed, timeout };
const char* toString(ContainerInsertOutcome o) noexcept;

/// Why the skill went back to Precondition last (none: it did not).
enum class ContainerInsertRetry : std::uint8_t { none, opening_moved, rim_contact, no_contact };
const char* toString(ContainerInsertRetry r) noexcept;

/// The posture with x̂_t (tip_H) at tip_W and the axis centre_H → tip_H nearest dir_W (a wrist search;
/// model only). False if none within the limits.
bool planTipPosture(const kinematics::ArmKit& kit, const Vec3& tip_H, const Vec3& centre_H, const Vec3& tip_W,
                    const Vec3& dir_W, ArmVec& q, double& error) noexcept;

class ContainerInsert final : public slate::ManualSkill {
 public:
  ContainerInsert(slate::Process& p, const ContainerInsertModules& modules, const ContainerInsertParams& params = {});

  ContainerInsertOutcome outcome() const noexcept { return outcome_; }
  int attempts() const noexcept { return attempts_; }
  ContainerInsertRetry lastRetry() const noexcept { return last_retry_; }
  /// Times the opening was found again somewhere else (it moved).
  int refinds() const noexcept { return refinds_; }
  /// Wiggles above the opening in the current run, and whether the last gave x̂_t.
  int estimates() const noexcept { return estimates_; }
  const ObjectTip& tipUsed() const noexcept { return tip_used_; }
  /// The opening's centre ({W}, on the rim plane) as the skill last estimated it; ok once found.
  bool openingFound() const noexcept { return found_; }
  const Vec3& opening() const noexcept { return opening_W_; }
  /// The tip's target above the opening (Control).
  const Vec3& servoTarget() const noexcept { return target_W_; }
  /// x̂_t in {W} (measured arm) when contact was felt, and its depth below the rim (m, positive below).
  const Vec3& contactTip() const noexcept { return contact_tip_W_; }
  double contactDepth() const noexcept { return contact_depth_; }
  double contactTime() const noexcept { return contact_time_; }
  double planError() const noexcept { return plan_error_; }
  const ContainerInsertParams& params() const noexcept { return params_; }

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
  enum class Step : std::uint8_t { look, move, servo, lower };
  /// Takes the newest sighting; true if the opening was (re)found somewhere else by it.
  bool takeSightings() noexcept;
  void writeSearch(const Vec3& centre) noexcept;
  void gazeAt(const Vec3& p_W) noexcept;
  bool plan() noexcept;
  /// The rim-plane point the tip goes down to: the opening's centre, aim_offset radii away from the hand.
  Vec3 aimPoint() const noexcept;
  Vec3 tipW() const noexcept;
  Vec3 axisDirection() const noexcept;
  slate::StageResult retry(ContainerInsertRetry why) noexcept;
  void requestTare() noexcept;

  ContainerInsertModules m_;
  ContainerInsertParams params_;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<ContactState> contact_;
  slate::Reader<std::uint32_t> tare_now_;
  slate::Writer<std::uint32_t> tare_;
  slate::Reader<ObjectTip> tip_;
  slate::Reader<MotorStatus> move_status_;
  slate::Reader<WatchHandStatus> watch_status_;
  slate::Reader<TipControlStatus> pose_status_;
  slate::Reader<CompliantLowerStatus> lower_status_;
  slate::Writer<PostureGoal> move_goal_;
  slate::Writer<Stamped<Vec3>> lower_point_;
  slate::Writer<TipTarget> pose_target_;
  slate::Writer<Stamped<Vec3>> watch_point_;
  slate::Raise move_raise_, wiggle_raise_, pose_raise_, lower_raise_, watch_raise_, grasp_raise_;
  PostureGoal posture_{};
  ObjectTip tip_used_;
  OpeningSighting sighting_;
  OpeningPrior search_{};
  Vec3 opening_W_ = Vec3::Zero();
  Vec3 candidate_W_ = Vec3::Zero();  // where disagreeing sightings agree with each other
  Vec3 target_W_ = Vec3::Zero();
  Vec3 contact_tip_W_ = Vec3::Zero();
  Step step_ = Step::look;
  ContainerInsertOutcome outcome_ = ContainerInsertOutcome::none;
  ContainerInsertRetry last_retry_ = ContainerInsertRetry::none;
  int attempts_ = 0;
  int refinds_ = 0;
  int estimates_ = 0;
  std::uint32_t estimate_seen_ = 0;
  int agreeing_ = 0;   // sightings agreeing with opening_W_ while looking
  int elsewhere_ = 0;  // consecutive sightings agreeing with candidate_W_, away from opening_W_
  std::int64_t last_frame_ = -1;
  std::uint32_t requested_tare_ = 0;
  double plan_error_ = 0.0;
  double contact_depth_ = 0.0;
  double contact_time_ = -1.0;
  double grasped_at_ = -1.0;
  double since_ = -1.0;
  double centred_since_ = -1.0;
  double stall_since_ = -1.0;
  bool found_ = false;
  bool finished_ = false;
};

}  // namespace domo::skills
