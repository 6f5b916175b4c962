#pragma once
// The cooperative-manipulation skills of thesis chapter 8 wired on one Slate process for one arm:
// the perception of the person (PersonDetect, with PersonSeek on the head), PersonReach and the task
// skills AssistedGrasp and AssistedGive — the module graph of Fig. 8-8 — on the shared primitive
// graph (arm_primitives.hpp: StiffnessAdapt, ContactDetect, GraspDetect, RetractArm, PowerGrasp,
// GraspRelease), plus TaskRequest, a module that requests a skill by raising its priority (what
// VocalRequest or another task skill does).
//
//   const kinematics::BodyKit kit(model);                     // outlives the process
//   robot::RobotBridge bridge(process, robot);               // first: the resources
//   skills::LatestValue<skills::PersonPercept> percepts;     // filled by a PerceptionRunner
//   auto s = skills::CooperativeSkills::declare(process, bridge, kit, percepts);
//   auto& take = process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
//   take.set(true);                                          // "Domo, take"
//
// Every fixed priority and every raise is declared by the modules themselves (Module::competes,
// Module::raises); Process::wiring() prints them and docs/skills.md's table is generated from it
// (domo_wiring).
#include <string>

#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/assisted_grasp.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/person_detect.hpp"
#include "domo/skills/person_detector.hpp"
#include "domo/skills/person_seek.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct CooperativeSkillsParams {
  body::Side side = body::Side::right;
  PersonDetectParams person_detect{};
  PersonSeekParams person_seek{};
  ArmPrimitivesParams primitives{};
  PersonReachParams reach{};
  HandOverSkillParams assisted_grasp{};
  HandOverSkillParams assisted_give = AssistedGive::giveDefaults();
  control::StiffnessParams stiffness{};
};

struct CooperativeSkills : PrimitiveModules {
  slate::Wire<ReachOrientation>* reach_orientation = nullptr;  // PersonReach's wrist input ("<Side>ReachOrientation")
  PersonDetect* person_detect = nullptr;
  PersonSeek* person_seek = nullptr;
  PersonReach* reach = nullptr;
  AssistedGrasp* assisted_grasp = nullptr;
  AssistedGive* assisted_give = nullptr;

  /// Declares the chapter 8 modules on the primitives of one arm (the SES origins are set from the
  /// kit's body model). Throws on bad parameters.
  static CooperativeSkills declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& arm,
                                   LatestValue<PersonPercept>& percepts, CooperativeSkillsParams params = {});
  /// All of it: the body modules, the primitives of params.side with the shipped learned models
  /// (data/learning/), and the chapter 8 modules (the bridge must exist; `kit` outlives the process).
  static CooperativeSkills declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                   LatestValue<PersonPercept>& percepts, CooperativeSkillsParams params = {});
  /// The same with given learned detectors (the contact detector built on kit.arm(params.side).arm()).
  static CooperativeSkills declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                   LatestValue<PersonPercept>& percepts, learning::ContactDetect contact,
                                   learning::GraspDetect grasp, CooperativeSkillsParams params = {});
};

/// Requests a task skill by raising its priority on its task arbitrator every cycle while set —
/// a stand-in for VocalRequest (§8.1.4) or a task skill that needs the skill.
class TaskRequest final : public slate::Module {
 public:
  TaskRequest(slate::Process& p, std::string name, slate::Arbitrator& task, const slate::Module& skill,
              double increment = 10.0, int period_ms = 10);
  /// Between cycles (the process's thread).
  void set(bool active) noexcept { active_ = active; }
  bool active() const noexcept { return active_; }

 private:
  slate::Raise request_;  // the skill on its task arbitrator
  bool active_ = false;
};

}  // namespace domo::skills
