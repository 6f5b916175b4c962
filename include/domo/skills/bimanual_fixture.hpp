#pragma once
// BimanualFixture (thesis §10.2, Fig. 10-5): holds a box between both palms near the person.
//
//   Ready         Wait for PersonDetect to signal the presence of a person and VocalRequest to signal
//                 a request for assistance.
//   Precondition  Using BimanualCue, raise both arms to signal the person to hand the box.
//   Detect        Lower the arm stiffness and detect placement of the box between the hands using
//                 ContactDetect.
//   Control       Use virtual spring controllers and low arm stiffness to stably grasp the box between
//                 the palms.
//   Control       Position the box near the person using BimanualServo.
//   Detect        Use PersonDetect and PersonSeek to update the BimanualServo controller as the person
//                 moves.
//   Success       Upon VocalRequest, lower the box onto a nearby table if it is present.
//   "A person can also remove the box from the robot's grasp during BimanualServo and the robot will
//   reattempt to grasp the box using BimanualCue."
//
// As built (docs/two-hands.md): activation is a raise on the right arm's task arbitrator (the request
// "hold this"), the lower request a raise on the left arm's ("lower the box"); the skill needs both task
// arbitrators. Ready: a face seen by PersonDetect during the request. Precondition: the BimanualCue
// posture toward the face's azimuth (PostureMove on both arms). Detect: both arms' Kps lowered
// (StiffnessAdapt), ContactDetect tared on both arms, a contact on either that began after the tare.
// Control: BimanualServo raised on both arms until its status says holding. Success: BimanualServo
// holds the box toward the person (θ_p from PersonDetect inside the servo); the box lost (the servo's
// status, from the measured width) → back to Precondition, the cue again; the lower request →
// BimanualPlace through the servo's goal, then the arms are relinquished (RetractArm). Ticks never
// allocate.
#include <cstdint>

#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/bimanual_cue.hpp"
#include "domo/skills/bimanual_place.hpp"
#include "domo/skills/bimanual_servo_module.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules BimanualFixture coordinates (references: never missing).
struct BimanualFixtureModules {
  ArmPrimitives right;
  ArmPrimitives left;
  PostureMove& right_move;  // BimanualCue's reach of each arm
  PostureMove& left_move;
  BimanualServoModule& servo;
  slate::Wire<PersonState>& person;  // PersonDetect's output
};

struct BimanualFixtureParams {
  double task_priority = 1.0;  // fixed priority on both task arbitrators
  double move_boost = 3.0;     // raise of PostureMove on either arm (BimanualCue)
  double servo_boost = 3.0;    // raise of BimanualServo on both arms
  double cue_width = 0.30;     // m between the cue's palms: more than the box (ours; the box is 0.22 m)
  double cue_stiffness = 0.3;  // Kps of both arms while waiting for the box (ours)
  double stiffness_priority = 3.0;
  double settle_time = 0.3;    // s: arrived and still; ContactDetect ignored this long after the tare (ours)
  double move_timeout = 10.0;  // s for the cue posture (ours)
  double give_timeout = 30.0;  // s waiting for the box (ours)
  double grasp_timeout = 4.0;  // s for BimanualServo to hold (ours)
  double separate_time = 1.0;  // s BimanualServo moves the palms apart before the cue after a loss (ours)
  int max_attempts = 3;        // grasps (the first and the re-grasps) before giving up (ours)
  BimanualPlaceParams place{};
  slate::ManualSkillParams skill{};
  void validate() const;
};

enum class BimanualOutcome : std::uint8_t { none, placed, no_plan, no_box, lost, no_surface, timeout };
const char* toString(BimanualOutcome o) noexcept;

/// Why the last grasp was re-attempted (none: it was not).
enum class BimanualRetry : std::uint8_t { none, not_held, lost };
const char* toString(BimanualRetry r) noexcept;

class BimanualFixture final : public slate::ManualSkill {
 public:
  BimanualFixture(slate::Process& p, const BimanualFixtureModules& modules, const BimanualFixtureParams& params = {});

  BimanualOutcome outcome() const noexcept { return outcome_; }
  int attempts() const noexcept { return attempts_; }
  BimanualRetry lastRetry() const noexcept { return last_retry_; }
  const BimanualCuePlan& cue() const noexcept { return cue_; }
  const BimanualPlace& place() const noexcept { return place_; }
  /// Process time of the last contact that ended Detect (−1: none), and on which arm.
  double contactTime() const noexcept { return contact_time_; }
  body::Side contactSide() const noexcept { return contact_side_; }
  const BimanualFixtureParams& params() const noexcept { return params_; }
  /// Time in the current stage (s).
  double timeInStage() const noexcept { return inStage(); }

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
  slate::StageResult retry(BimanualRetry why) noexcept;
  void requestTares() noexcept;
  bool tared() const noexcept;

  BimanualFixtureModules m_;
  BimanualFixtureParams params_;
  control::BimanualServo planner_;
  slate::Reader<PersonState> person_;
  slate::Reader<ContactState> right_contact_, left_contact_;
  slate::Reader<std::uint32_t> right_tare_now_, left_tare_now_;
  slate::Writer<std::uint32_t> right_tare_, left_tare_;
  slate::Reader<MotorStatus> right_move_status_, left_move_status_;
  slate::Reader<BimanualServoStatus> servo_status_;
  slate::Writer<PostureGoal> right_goal_, left_goal_;
  slate::Writer<BimanualGoal> servo_goal_;
  control::ArmStiffnessRequest right_stiffness_, left_stiffness_;
  slate::Raise right_move_raise_, left_move_raise_, servo_right_raise_, servo_left_raise_;
  BimanualCuePlan cue_;
  BimanualPlace place_;
  PostureGoal right_posture_{}, left_posture_{};
  BimanualOutcome outcome_ = BimanualOutcome::none;
  BimanualRetry last_retry_ = BimanualRetry::none;
  int attempts_ = 0;
  std::uint32_t right_requested_ = 0, left_requested_ = 0;
  double since_ = -1.0;
  double separate_until_ = -1.0;
  double contact_time_ = -1.0;
  body::Side contact_side_ = body::Side::right;
  bool person_seen_ = false;
  bool finished_ = false;
};

}  // namespace domo::skills
