#pragma once
// The primitive graph that every skill graph of a process is built on, declared once (thesis
// Appendix A; docs/skills.md):
//
//   per process  StiffnessAdapt (§7.1) with its per-joint-group request arbitrators (BodyModules)
//   per arm      the task arbitrator "<Side>ArmTask", ContactDetect (§7.2), GraspDetect (§7.3),
//                RetractArm (the arm's default module), GraspRelease (the hand's default) and
//                PowerGrasp (ArmPrimitives)
//
// The chapter 8 graph (cooperative_skills.hpp) and the surface graph (surface_skills.hpp) add their
// perception, reaches and task skills on top of these, so one process can hold several graphs.
//
//   const kinematics::BodyKit kit(model);                     // outlives the process's modules
//   robot::RobotBridge bridge(process, robot);
//   const skills::BodyModules body = skills::BodyModules::declare(process, bridge, kit);
//   const skills::ArmPrimitives right = skills::ArmPrimitives::declare(process, body, body::Side::right);
//
// Both structs are bundles of references to process-owned modules and wires (and the kit): cheap to
// copy, never null, valid as long as the process.
#include "domo/kinematics/arm_kit.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/detect_modules.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

struct ArmPrimitivesParams {
  RetractArmParams retract{};
  PowerGraspModuleParams power_grasp{};
  GraspReleaseModuleParams release{};
  ContactDetectModuleParams contact{};
  learning::ContactDetectParams contact_detector{};
  GraspDetectModuleParams grasp{};
  learning::GraspDetectParams grasp_detector{};
};

/// One arm's primitives.
struct ArmPrimitives {
  body::Side side;
  robot::RobotBridge& bridge;
  const kinematics::ArmKit& kit;
  control::StiffnessWires stiffness_wires;
  slate::Wire<control::JointStiffness>& stiffness;
  slate::Arbitrator& task;  // "<Side>ArmTask": one task skill at a time drives the arm
  ContactDetect& contact;
  GraspDetect& grasp;
  RetractArm& retract;
  PowerGrasp& power_grasp;
  GraspRelease& release;

  /// Declares them with the shipped learned models (data/learning/). Throws on bad params or models.
  static ArmPrimitives declare(slate::Process& p, const BodyModules& body, body::Side side,
                               const ArmPrimitivesParams& params = {});
  /// The same with given learned detectors (the contact detector must be built on kit.arm(side).arm()).
  static ArmPrimitives declare(slate::Process& p, const BodyModules& body, body::Side side,
                               learning::ContactDetect contact, learning::GraspDetect grasp,
                               const ArmPrimitivesParams& params = {});

  slate::Arbitrator& armArbitrator() const noexcept { return bridge.arbitrator(robot::arm(side)); }
  slate::Arbitrator& handArbitrator() const noexcept { return bridge.arbitrator(robot::hand(side)); }
};

/// The body modules and one arm's primitives as a skill graph's result struct holds them (assignable
/// pointers; CooperativeSkills and SurfaceSkills derive from it).
struct PrimitiveModules {
  control::StiffnessWires stiffness_wires;
  control::StiffnessAdapt* stiffness_adapt = nullptr;
  slate::Arbitrator* task = nullptr;  // "<Side>ArmTask"
  ContactDetect* contact = nullptr;
  GraspDetect* grasp = nullptr;
  RetractArm* retract = nullptr;
  PowerGrasp* power_grasp = nullptr;
  GraspRelease* release = nullptr;

  /// Points every field at `body`'s and `arm`'s modules.
  void pointAt(const BodyModules& body, const ArmPrimitives& arm) noexcept;
};

}  // namespace domo::skills
