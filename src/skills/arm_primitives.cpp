// The primitive graph shared by every skill graph (arm_primitives.hpp, body_modules.hpp).
#include "domo/skills/arm_primitives.hpp"

#include <string>
#include <utility>

#include "domo/body/kinematics.hpp"

namespace domo::skills {

Vec3 egoSphereOrigin(const body::RobotModel& model) {
  body::RobotData data(model);
  body::forwardKinematics(model, data, VecX::Zero(static_cast<Eigen::Index>(body::kJointCount)));
  return 0.5 * (body::framePose(model, data, "right_camera").translation() +
                body::framePose(model, data, "left_camera").translation());
}

BodyModules BodyModules::declare(slate::Process& p, robot::RobotBridge& bridge, const kinematics::BodyKit& kit,
                                 const control::StiffnessParams& params) {
  const control::StiffnessWires wires = control::StiffnessWires::declare(p, params);
  control::StiffnessAdapt& adapt = p.add<control::StiffnessAdapt>(wires, params);
  return BodyModules{bridge, kit, wires, adapt, adapt.output()};
}

ArmPrimitives ArmPrimitives::declare(slate::Process& p, const BodyModules& body, body::Side side,
                                     const ArmPrimitivesParams& params) {
  const body::ArmModel& arm = body.kit.arm(side).arm();
  return declare(p, body, side, learning::ContactDetect::loadDefault(arm, params.contact_detector),
                 learning::GraspDetect::loadDefault(params.grasp_detector), params);
}

ArmPrimitives ArmPrimitives::declare(slate::Process& p, const BodyModules& body, body::Side side,
                                     learning::ContactDetect contact, learning::GraspDetect grasp,
                                     const ArmPrimitivesParams& params) {
  const std::string S = side == body::Side::right ? "Right" : "Left";
  slate::Arbitrator& task = p.arbitrator(S + "ArmTask");
  auto& contact_module = p.add<ContactDetect>(body.bridge, side, std::move(contact), body.stiffness, params.contact);
  auto& grasp_module = p.add<GraspDetect>(body.bridge, side, std::move(grasp), params.grasp);
  auto& retract = p.add<RetractArm>(body, side, params.retract);
  auto& release = p.add<GraspRelease>(body.bridge, side, params.release);
  auto& power_grasp = p.add<PowerGrasp>(body.bridge, side, grasp_module.output(), params.power_grasp);
  return ArmPrimitives{side,
                       body.bridge,
                       body.kit.arm(side),
                       body.stiffness_wires,
                       body.stiffness,
                       task,
                       contact_module,
                       grasp_module,
                       retract,
                       power_grasp,
                       release};
}

void PrimitiveModules::pointAt(const BodyModules& body, const ArmPrimitives& arm) noexcept {
  stiffness_wires = body.stiffness_wires;
  stiffness_adapt = &body.stiffness_adapt;
  task = &arm.task;
  contact = &arm.contact;
  grasp = &arm.grasp;
  retract = &arm.retract;
  power_grasp = &arm.power_grasp;
  release = &arm.release;
}

}  // namespace domo::skills
