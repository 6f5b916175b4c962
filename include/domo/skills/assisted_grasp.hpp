#pragma once
// AssistedGrasp and AssistedGive (thesis §8.2, Fig. 8-8; Appendix A 1: "Grasps an object by cueing a
// person to hand it", 2: "Gives an object to a person by reaching towards them"), written on the
// manual-skill template (§5.3.3, slate::ManualSkill). Fig. 8-8:
//
//   Ready         Wait until PersonSeek and PersonDetect have located a person but GraspDetect is
//                 not signaled (AssistedGive: but GraspDetect is signaled — it holds something).
//   Precondition  Use PersonReach to bring an open hand near the person while directing the eye
//                 gaze to their face.
//   Compensatory  Using StiffnessAdapt, lower the arm stiffness to better detect contact.
//   Detect        Using ContactDetect, signal when the object is placed in the hand.
//   Control       Using PowerGrasp, grasp the offered object (AssistedGive: GraspRelease).
//   Success       If GraspDetect signals success, allow RetractArm to lower the arm. Otherwise,
//                 re-cue the person.
//
// The skills own no limb directly. Like the thesis's modules they act by raising the priority of
// the primitives that do (PersonSeek on the head, PersonReach on the arm, PowerGrasp and
// GraspRelease on the hand) and by requesting a stiffness from StiffnessAdapt; relinquishing the
// arm hands it back to RetractArm (its default module), so success, failure and cancellation all
// "allow RetractArm to lower the arm". The one resource a skill needs is its arm's task arbitrator
// ("<Side>ArmTask"), so two task skills never drive one arm at once.
//
// Activation: a skill is requested while some module raises its priority on its task arbitrator
// ("VocalRequest then increases the dynamic priority of the command's module", §8.1.4; any task
// skill may do the same, §8.2: "AssistedGrasp is typically activated by other modules"). A skill
// that gave up stays in Wait until the request is withdrawn and made again.
//
// Choices (ours, docs/skills.md): the template runs Compensatory before Precondition, but Fig. 8-8's
// text lowers the stiffness "once PersonReach has achieved its target and the arm is nearly
// stationary", so the lowering is the last step of Precondition; re-cueing withdraws the arm for
// withdraw_time (RetractArm) and reaches again, and after max_cues cues the skill fails (it gives up
// and RetractArm lowers the arm); by default Detect waits for ContactDetect (and re-cues after
// detect_timeout); an offer_timeout ≥ 0 bounds the wait instead: AssistedGrasp then closes the hand
// anyway and lets GraspDetect decide (a grasp on nothing is a failed checkpoint and re-cues),
// AssistedGive releases after the pause as the Give-and-Take protocol does (§8.3.1).
#include <cstdint>
#include <string>

#include "domo/control/stiffness_adapt.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/skills/person_seek.hpp"
#include "domo/slate/manual_skill.hpp"

namespace domo::skills {

/// The modules a hand-over skill coordinates, for one arm (references: never missing).
struct HandOverModules {
  ArmPrimitives arm;                 // the arm's primitives and task arbitrator
  slate::Wire<PersonState>& person;  // PersonDetect's output
  PersonSeek& seek;
  PersonReach& reach;
};

/// What started the Control stage.
enum class HandOverTrigger : std::uint8_t { none, contact, offer_timeout };

struct HandOverSkillParams {
  double task_priority = 1.0;       // fixed priority on the task arbitrator
  double reach_boost = 2.0;         // raise of PersonReach on the arm (above RetractArm's 1.0)
  double grasp_boost = 2.0;         // raise of PowerGrasp on the hand (above GraspRelease's 1.0)
  double release_boost = 3.0;       // raise of GraspRelease (above a holding PowerGrasp's 0.5 + 1.0 and a raised one)
  double seek_boost = 1.0;          // raise of PersonSeek on the head while seeking readiness (§5.3.1 step 2)
  double detect_stiffness = 0.3;    // Kps of the arm while waiting for contact (ours; "lower the arm stiffness", §8.2)
  double stiffness_priority = 2.0;  // on the arm's stiffness arbitrators (above the primitives')
  double settle_time = 0.3;         // s after lowering the stiffness before a contact counts (ours)
  double person_memory = 2.0;       // s: a face seen this recently keeps the person located (ours: brief occlusions)
  double withdraw_time = 1.0;       // s the arm withdraws before a re-cue (ours)
  int max_cues = 3;                 // cues before the skill gives up (ours)
  double reach_timeout = 10.0;      // s: PersonReach not arrived → re-cue (ours)
  // s: no contact felt after offering this long → Control anyway (ours; < 0, the default, waits for
  // contact as Fig. 8-8 does; the Give-and-Take protocol's pause sets it, §8.3.1)
  double offer_timeout = -1.0;
  double detect_timeout = 8.0;   // s: no contact and no offer timeout → re-cue (ours)
  double control_time = 1.0;     // s: the longest the hand takes to close or open (ours)
  double confirm_time = 0.5;     // s: GraspDetect must hold this long (give: stay off) for success (ours)
  double success_timeout = 2.0;  // s: no confirmation → re-cue (ours)
  slate::ManualSkillParams skill{};

  void validate() const;
};

class HandOverSkill : public slate::ManualSkill {
 public:
  int cues() const noexcept { return cues_; }
  bool gaveUp() const noexcept { return gave_up_; }
  std::uint64_t totalCues() const noexcept { return total_cues_; }
  HandOverTrigger lastTrigger() const noexcept { return last_trigger_; }
  double lastControlStart() const noexcept { return control_start_; }
  double lastSuccessTime() const noexcept { return last_success_; }
  const HandOverModules& modules() const noexcept { return m_; }
  const HandOverSkillParams& params() const noexcept { return params_; }
  body::Side side() const noexcept { return m_.arm.side; }

 protected:
  HandOverSkill(slate::Process& p, std::string name, const HandOverModules& modules, const HandOverSkillParams& params);

  // The shared stages.
  bool activated() override;
  void seekReadiness() override;
  slate::StageResult precondition() override;
  void onEnter(slate::Stage s) override;
  void onFinished(bool succeeded) override;

  bool personLocated() const noexcept;
  bool holding() const noexcept { return grasp_->grasped; }
  /// Keep the arm with PersonReach and request the lowered stiffness.
  void holdOffer() noexcept;
  void lowerStiffness() noexcept;
  void releaseStiffness() noexcept;
  slate::StageResult recue() noexcept;
  /// Detect: ask ContactDetect to tare at the offer (call every cycle of the stage).
  void requestTare() noexcept;
  /// A contact felt since the offer (after the settle time, with the tare served).
  bool contactSinceOffer() const noexcept;
  /// The Detect stage's ending, shared by both skills: contact since the offer, else the offer timeout,
  /// else a re-cue after detect_timeout (records last_trigger_).
  slate::StageResult awaitHandOver() noexcept;

  HandOverModules m_;
  HandOverSkillParams params_;
  slate::Reader<PersonState> person_;
  slate::Reader<ContactState> contact_;
  slate::Reader<GraspPercept> grasp_;
  slate::Reader<MotorStatus> reach_status_, grasp_status_, release_status_;
  control::ArmStiffnessRequest stiffness_;
  slate::Raise seek_raise_;     // PersonSeek on the head (readiness)
  slate::Raise reach_raise_;    // PersonReach on the arm (the offer)
  slate::Raise grasp_raise_;    // PowerGrasp on the hand
  slate::Raise release_raise_;  // GraspRelease on the hand (AssistedGive)
  slate::Writer<std::uint32_t> tare_;
  slate::Reader<std::uint32_t> tare_now_;
  std::uint32_t requested_tare_ = 0;
  int cues_ = 0;
  std::uint64_t total_cues_ = 0;
  bool withdraw_pending_ = false;
  bool lowered_ = false;
  double lowered_at_ = -1.0;
  std::uint32_t reach_activation_ = 0;
  HandOverTrigger last_trigger_ = HandOverTrigger::none;
  double control_start_ = -1.0;
  double last_success_ = -1.0;
  bool gave_up_ = false;
};

/// AssistedGrasp.<side>: cue the person to hand an object, grasp it (Fig. 8-8).
class AssistedGrasp final : public HandOverSkill {
 public:
  AssistedGrasp(slate::Process& p, const HandOverModules& modules, const HandOverSkillParams& params = {});

 protected:
  bool ready() override;
  slate::StageResult detect() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
};

/// AssistedGive.<side>: reach to the person with the held object and let go when they take it.
class AssistedGive final : public HandOverSkill {
 public:
  AssistedGive(slate::Process& p, const HandOverModules& modules, const HandOverSkillParams& params = giveDefaults());
  /// AssistedGive's defaults: the arm keeps more of its reach stiffness (a held object's weight would
  /// pull a low-stiffness arm down) and the force detector is tared at the offer; the hand opens when
  /// ContactDetect feels the person take hold of the object and pull.
  static HandOverSkillParams giveDefaults();

 protected:
  bool ready() override;
  slate::StageResult detect() override;
  slate::StageResult control() override;
  slate::StageResult success() override;
};

}  // namespace domo::skills
