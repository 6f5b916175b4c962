#pragma once
// The surface skills of thesis §7.4-7.5 wired on one Slate process for one arm: ShelfDetect (over a
// LatestValue filled by a ShelfPerceptionRunner outside the tick), ShelfSeek on the head (VisualSearch,
// VisualFixate), the arm primitive SurfaceReach (App. A 28) and the manual skills SurfaceTest (Fig. 7-6)
// and SurfacePlace (Fig. 7-9), on the shared primitive graph (arm_primitives.hpp: StiffnessAdapt,
// ContactDetect, GraspDetect, RetractArm, PowerGrasp, GraspRelease).
//
//   const kinematics::BodyKit kit(model);                      // outlives the process
//   robot::RobotBridge bridge(process, robot);
//   skills::LatestValue<skills::ShelfPercept> shelf;          // filled by a ShelfPerceptionRunner
//   auto s = skills::SurfaceSkills::declare(process, bridge, kit, shelf);
//   auto& test = process.add<skills::TaskRequest>("TestRequest", *s.task, *s.surface_test);
//   test.set(true);
//
// The fixed priorities and raises are declared by the modules (Process::wiring() prints them).
#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/skills/surface_place.hpp"
#include "domo/skills/surface_reach.hpp"
#include "domo/skills/surface_test.hpp"

namespace domo::skills {

struct SurfaceSkillsParams {
  body::Side side = body::Side::right;
  ShelfDetectModuleParams shelf_detect{};
  ShelfSeekParams shelf_seek{};
  ArmPrimitivesParams primitives{};
  SurfaceTestParams surface_test{};
  SurfaceReachParams surface_reach{};
  SurfacePlaceParams surface_place{};
  control::StiffnessParams stiffness{};
};

struct SurfaceSkills : PrimitiveModules {
  ShelfDetect* shelf_detect = nullptr;
  ShelfSeek* shelf_seek = nullptr;
  SurfaceTest* surface_test = nullptr;
  SurfaceReach* surface_reach = nullptr;
  SurfacePlace* surface_place = nullptr;

  /// Declares the surface modules on the primitives of one arm. Throws on bad parameters.
  static SurfaceSkills declare(slate::Process& p, const BodyModules& body, const ArmPrimitives& arm,
                               LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params = {});
  /// All of it: the body modules, the primitives of params.side (the shipped learned models) and the
  /// surface modules (the bridge must exist; `kit` outlives the process). Throws on bad parameters or models.
  static SurfaceSkills declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                               LatestValue<ShelfPercept>& shelf, SurfaceSkillsParams params = {});
};

}  // namespace domo::skills
