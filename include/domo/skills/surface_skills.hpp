#pragma once
// The surface skills of thesis §7.4-7.5 wired on one Slate process for one arm: ShelfDetect (over a
// LatestValue filled by a ShelfPerceptionRunner outside the tick), ShelfSeek on the head (VisualSearch,
// VisualFixate), StiffnessAdapt, ContactDetect, GraspDetect, RetractArm, PowerGrasp, GraspRelease and the
// manual skills SurfaceTest (Fig. 7-6) and SurfacePlace (Fig. 7-9).
//
//   robot::RobotBridge bridge(process, robot);
//   skills::LatestValue<skills::ShelfPercept> shelf;          // filled by a ShelfPerceptionRunner
//   auto s = skills::SurfaceSkills::declare(process, bridge, model, shelf);
//   auto& test = process.add<skills::TaskRequest>("TestRequest", *s.task, *s.surface_test);
//   test.set(true);
//
// Resources and fixed priorities: <Side>Arm RetractArm 1.0 (default), SurfaceTest / SurfacePlace 2.0
// while active; <Side>Hand GraspRelease 1.0 (default), PowerGrasp 0.5 (+1 while holding), GraspRelease
// +3 by SurfacePlace; Head ShelfSeek 0.5 (+1 by a skill seeking readiness); <Side>ArmTask the skills.
#include "domo/body/robot_model.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/skills/surface_place.hpp"
#include "domo/skills/surface_test.hpp"

namespace domo::skills {

struct SurfaceSkillsParams {
  body::Side side = body::Side::right;
  ShelfDetectModuleParams shelf_detect{};
  ShelfSeekParams shelf_seek{};
  RetractArmParams retract{};
  PowerGraspModuleParams power_grasp{};
  GraspReleaseModuleParams release{};
  ContactDetectModuleParams contact{};
  learning::ContactDetectParams contact_detector{};
  GraspDetectModuleParams grasp{};
  learning::GraspDetectParams grasp_detector{};
  SurfaceTestParams surface_test{};
  SurfacePlaceParams surface_place{};
  control::StiffnessParams stiffness{};
};

struct SurfaceSkills {
  control::StiffnessWires stiffness_wires;
  control::StiffnessAdapt* stiffness_adapt = nullptr;
  slate::Arbitrator* task = nullptr;
  ShelfDetect* shelf_detect = nullptr;
  ShelfSeek* shelf_seek = nullptr;
  ContactDetect* contact = nullptr;
  GraspDetect* grasp = nullptr;
  RetractArm* retract = nullptr;
  PowerGrasp* power_grasp = nullptr;
  GraspRelease* release = nullptr;
  SurfaceTest* surface_test = nullptr;
  SurfacePlace* surface_place = nullptr;

  /// Declares all of it on `p` (the bridge must exist). Learned models: the shipped ones. Throws on bad
  /// parameters or models.
  static SurfaceSkills declare(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model,
                               LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params = {});
};

}  // namespace domo::skills
