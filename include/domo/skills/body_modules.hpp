#pragma once
// BodyModules: what every arm module of a process shares — the robot bridge, the body's kinematic kit
// (kinematics::BodyKit) and StiffnessAdapt (§7.1) with its per-joint-group request wires. Declared
// once per process (arm_primitives.hpp shows the whole primitive graph).
#include "domo/body/robot_model.hpp"
#include "domo/control/stiffness_adapt.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

/// What every arm module of a process shares: the robot bridge, the body kit and StiffnessAdapt.
struct BodyModules {
  robot::RobotBridge& bridge;
  const kinematics::BodyKit& kit;
  control::StiffnessWires stiffness_wires;  // the per-group request arbitrators and wires
  control::StiffnessAdapt& stiffness_adapt;
  slate::Wire<control::JointStiffness>& stiffness;  // StiffnessAdapt's granted Kps ("JointStiffness")

  /// Declares StiffnessAdapt and its wires on `p` (the bridge must exist).
  static BodyModules declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                             const control::StiffnessParams& params = {});
};

/// t_SW_org: the midpoint between the eyes with the head straight ahead, from the body model (§6.3).
Vec3 egoSphereOrigin(const body::RobotModel& model);

}  // namespace domo::skills
