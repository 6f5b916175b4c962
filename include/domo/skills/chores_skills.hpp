#pragma once
// HelpWithChores (thesis §10.5, Fig. 10-21): "integrates all of the modules described thus far ... These
// modules run concurrently, allowing a person to vocally request them at any time." One Slate process holds
//
//   BodyModules                StiffnessAdapt and its request arbitrators
//   ArmPrimitives right, left  each arm's task arbitrator, ContactDetect, GraspDetect, RetractArm,
//                              PowerGrasp, GraspRelease (arm_primitives.hpp)
//   CooperativeSkills          chapter 8 on the right arm: PersonDetect, PersonSeek (the head's default, so
//                              the gaze returns to the person when a task ends, §8.1.3), PersonReach,
//                              AssistedGrasp.right, AssistedGive.right
//   SurfaceSkills              §7.4-7.5 on the right arm: ShelfDetect, ShelfSeek, SurfaceTest, SurfaceReach,
//                              SurfacePlace.right
//   PuttingStuffAway           §10.4 on those two graphs (the shelf within the right arm's reach), with
//                              GraspTipPrior giving SurfacePlace the held item's tip
//   BimanualSkills             §10.2: PostureMove on both arms, BimanualServo, BimanualFixture (BimanualPlace)
//   VocalRequest               §8.1.4: the microphone (pocketsphinx) or the text channel only, bound below
//   ChoresRequests             the root of Fig. 10-21: ends a command's request when its skill finished, or
//                              when the person grabs the arm during a hand-over skill's reach
//
// Bindings (docs/help-with-chores.md has the table): "box" raises BimanualFixture on the right arm's task
// arbitrator (its request), "lower" on both (the request kept, and the left arm's raise asks it to lower the
// box); every other command is bound by VocalRequest::bindDefaults() by module name (take/hold/help →
// AssistedGrasp.right, give → AssistedGive.right, shelf → PuttingStuffAway if declared, else
// SurfacePlace.right; stop ends the others).
//
//   const kinematics::BodyKit kit(robot.robotModel());        // outlives the process
//   robot::RobotBridge bridge(process, robot);               // first: the resources
//   skills::LatestValue<skills::PersonPercept> persons;      // filled by a PerceptionRunner
//   skills::LatestValue<skills::ShelfPercept> shelves;       // filled by a ShelfPerceptionRunner
//   const auto chores = skills::ChoresSkills::declare(process, bridge, kit, robot, persons, shelves);
//   process.start();                                         // "Domo, take" ... "Domo, stop"
//
// Needs the speech layer (built with DOMO_WITH_SPEECH). Every module declares its priorities and raises;
// Process::wiring() prints the graph (domo_wiring --graph chores).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/bimanual_skills.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/grasp_tip_prior.hpp"
#include "domo/skills/putting_stuff_away.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/manual_skill.hpp"
#include "domo/slate/module.hpp"
#include "domo/speech/vocal_request.hpp"

namespace domo::skills {

struct ChoresRequestsParams {
  int period_ms = 10;
  bool contact_interrupts = true;  // a grab of the arm during a hand-over skill's reach ends its request
  // s a contact must last to count as a grab (ours: a grab is held for seconds; shorter contacts, such as
  // ContactDetect's false ones of 0.4 s measured on an arm tared with an object since let go, do not count)
  double grab_time = 0.6;
  void validate() const;
};

struct ChoresSkillsParams {
  /// VocalRequest's parameters here: a request lasts until its skill finishes (ChoresRequests), a new
  /// command or "stop" — request_ms 300 s only bounds one that nothing completes (ours: the thesis's
  /// demonstrations last about five minutes, and BimanualFixture holds the box until "lower the box").
  static speech::VocalRequestParams vocalDefaults();

  // The graphs' own parameters; their `side`, `primitives` and `stiffness` fields are not used (the
  // chapter 8 and surface graphs are on the right arm; the primitives and stiffness are the fields below).
  CooperativeSkillsParams cooperative{};
  SurfaceSkillsParams surface{};
  BimanualSkillsParams bimanual{};
  ArmPrimitivesParams right_primitives{};
  ArmPrimitivesParams left_primitives{};
  control::StiffnessParams stiffness{};
  // vocal.listen: the microphone (pocketsphinx); false: the text channel only
  speech::VocalRequestParams vocal = vocalDefaults();
  // PuttingStuffAway (§10.4) on the chapter 8 and surface graphs of the right arm (the shelf within its
  // reach: no SwitchHands), bound to "shelf" by name; false: "shelf" raises SurfacePlace.right alone.
  bool putting_stuff_away = true;
  PuttingStuffAwayParams put_away{};
  GraspTipPriorParams put_away_tip{};  // SurfacePlace's tip: the measured grasp and "a bottle of length L"
  ChoresRequestsParams requests{};
};

/// The root of Fig. 10-21 as far as it decides anything: ends a command's request
///  * when the skill it raised finished (succeeded or gave up), so that a finished task is not started
///    again by the rest of its request (VocalRequestParams::request_ms); the person asks again to repeat it;
///  * when the person grabs the arm during a hand-over skill's reach — a ContactDetect contact lasting grab_time on
///    the arm that began while the skill is in Precondition and PersonReach has not arrived (§10.5: "A task can be interrupted prematurely by ... grabbing the arm
///    (ContactDetect)"). Once the reach has arrived a contact is the skill's own cue (the object put into
///    the hand or pulled out of it, the box between the palms) and is left to it.
/// Reads the skills' counters and stages in the process's own threads; never allocates in the tick.
class ChoresRequests final : public slate::Module {
 public:
  ChoresRequests(slate::Process& p, speech::VocalRequest& vocal, const ChoresRequestsParams& params = {});
  /// Before Process::start: `skill` finishing ends `command`.
  void watch(speech::Command command, const slate::ManualSkill& skill);
  /// Before Process::start: a grab felt on `contact` (ContactDetect's output) while `skill` is in
  /// Precondition and `reach` (the arm's reach module's status) has not arrived ends `command`.
  void interruptOnContact(speech::Command command, const slate::ManualSkill& skill, slate::Wire<ContactState>& contact,
                          slate::Wire<MotorStatus>& reach);
  std::uint64_t completed() const noexcept { return completed_; }      // requests ended by a finished skill
  std::uint64_t interrupted() const noexcept { return interrupted_; }  // requests ended by a grab

 private:
  struct Watched {
    speech::Command command;
    const slate::ManualSkill* skill;
    std::uint64_t finished;  // successes + failures when last seen
  };
  struct Interrupt {
    speech::Command command;
    const slate::ManualSkill* skill;
    slate::Reader<ContactState> contact;
    slate::Reader<MotorStatus> reach;
    double entered;  // process time the skill entered Precondition (−1: not in it)
    double since;    // process time the grab began (−1: none)
  };
  void update() noexcept;

  speech::VocalRequest& vocal_;
  ChoresRequestsParams params_;
  std::vector<Watched> watched_;
  std::vector<Interrupt> interrupts_;
  std::uint64_t completed_ = 0, interrupted_ = 0;
};

struct ChoresSkills {
  BodyModules body;
  ArmPrimitives right;
  ArmPrimitives left;
  CooperativeSkills chapter8;  // right arm
  SurfaceSkills surface;       // right arm
  BimanualSkills bimanual;
  speech::VocalRequest* vocal = nullptr;
  ChoresRequests* requests = nullptr;
  std::size_t bound_by_default = 0;                // modules VocalRequest::bindDefaults() bound
  PuttingStuffAway* putting_stuff_away = nullptr;  // with params.putting_stuff_away

  /// Declares all of it on `p` (the bridge must exist; `kit` and `robot` outlive the process) with the
  /// shipped learned models (data/learning/). `robot` is VocalRequest's microphone. Throws on bad
  /// parameters or models (and when params.vocal.listen and the recogniser's files are missing).
  static ChoresSkills declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                              robot::Robot& robot, LatestValue<PersonPercept>& persons,
                              LatestValue<ShelfPercept>& shelves, const ChoresSkillsParams& params = {});
};

}  // namespace domo::skills
