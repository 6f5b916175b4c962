#pragma once
// The cooperative-manipulation skills of thesis chapter 8 wired on one Slate process for one arm:
// the perception of the person (PersonDetect, with PersonSeek on the head), the learned detectors
// (ContactDetect, GraspDetect), StiffnessAdapt, the arm and hand primitives (RetractArm,
// PersonReach, PowerGrasp, GraspRelease) and the task skills AssistedGrasp and AssistedGive — the
// module graph of Fig. 8-8 — plus TaskRequest, a module that requests a skill by raising its
// priority (what VocalRequest or another task skill does).
//
//   robot::RobotBridge bridge(process, robot);               // first: the resources
//   skills::LatestValue<skills::PersonPercept> percepts;     // filled by a PerceptionRunner
//   auto s = skills::CooperativeSkills::declare(process, bridge, model, percepts);
//   auto& take = process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
//   take.set(true);                                          // "Domo, take"
//
// Resources and fixed priorities (docs/skills.md has the table and the raises):
//   <Side>Arm    RetractArm 1.0 (default), PersonReach 0.5 (+2 by a skill)
//   <Side>Hand   GraspRelease 1.0 (default), PowerGrasp 0.5 (+1 while holding, +2 by a skill), GraspRelease +3 by AssistedGive
//   Head         PersonSeek 1.0 (+1 while a skill seeks readiness)
//   <Side>ArmTask  AssistedGrasp 1.0, AssistedGive 1.0 (requested by raises)
#include <string>

#include "domo/body/robot_model.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/assisted_grasp.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/person_detect.hpp"
#include "domo/skills/person_detector.hpp"
#include "domo/skills/person_seek.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

/// t_SW_org: the midpoint between the eyes with the head straight ahead, from the body model (§6.3).
Vec3 egoSphereOrigin(const body::RobotModel& model);

struct CooperativeSkillsParams {
  body::Side side = body::Side::right;
  PersonDetectParams person_detect{};
  PersonSeekParams person_seek{};
  RetractArmParams retract{};
  PersonReachParams reach{};
  PowerGraspModuleParams power_grasp{};
  GraspReleaseModuleParams release{};
  ContactDetectModuleParams contact{};
  learning::ContactDetectParams contact_detector{};
  GraspDetectModuleParams grasp{};
  learning::GraspDetectParams grasp_detector{};
  HandOverSkillParams assisted_grasp{};
  HandOverSkillParams assisted_give = AssistedGive::giveDefaults();
  control::StiffnessParams stiffness{};
};

struct CooperativeSkills {
  control::StiffnessWires stiffness_wires;
  control::StiffnessAdapt* stiffness_adapt = nullptr;
  slate::Arbitrator* task = nullptr;             // "<Side>ArmTask"
  slate::Wire<ReachOrientation>* reach_orientation = nullptr;  // PersonReach's wrist input ("<Side>ReachOrientation")
  PersonDetect* person_detect = nullptr;
  PersonSeek* person_seek = nullptr;
  ContactDetect* contact = nullptr;
  GraspDetect* grasp = nullptr;
  RetractArm* retract = nullptr;
  PersonReach* reach = nullptr;
  PowerGrasp* power_grasp = nullptr;
  GraspRelease* release = nullptr;
  AssistedGrasp* assisted_grasp = nullptr;
  AssistedGive* assisted_give = nullptr;

  /// Declares all of it on `p` (the bridge must exist; the SES origins are set from `model`). The
  /// learned models are the shipped ones (data/learning/). Throws on bad parameters or models.
  static CooperativeSkills declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
                                   LatestValue<PersonPercept>& percepts, CooperativeSkillsParams params = {});
  /// The same with given learned detectors.
  static CooperativeSkills declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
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
  slate::Arbitrator& task_;
  slate::ModuleId skill_;
  double increment_;
  bool active_ = false;
};

}  // namespace domo::skills
