// The shared part of the limb primitives (motor_module.hpp).
#include "domo/skills/motor_module.hpp"

#include <algorithm>
#include <string>

namespace domo::skills {

MotorModule::MotorModule(slate::Process& p, const char* base, robot::RobotBridge& bridge, body::Side side)
    : Module(p, std::string(base) + "." + std::string(body::sideName(side))), bridge_(bridge), side_(side) {
  status_wire_ = &p.wire<MotorStatus>(name() + ".Status");
  status_ = writes(*status_wire_);
}

bool MotorModule::takes(bool owns_now) noexcept {
  const bool taken = owns_now && !s_.owns;
  if (taken) ++s_.activations;
  s_.owns = owns_now;
  return taken;
}

void MotorModule::setPhase(MotorPhase phase, double t) noexcept {
  if (s_.phase != phase) {
    s_.phase = phase;
    s_.since = t;
  }
}

ArmMotorModule::ArmMotorModule(slate::Process& p, const char* base, const BodyModules& body, body::Side side,
                               double arm_priority, double stiffness_priority)
    : MotorModule(p, base, body.bridge, side) {
  arm_ = bridge_.claimArm(*this, side, arm_priority);
  stiffness_ = control::ArmStiffnessRequest(*this, body.stiffness_wires, side, stiffness_priority);
  granted_ = reads(body.stiffness);
}

void ArmMotorModule::idle(double t) noexcept {
  trajectory_.stop();
  stiffness_.release();
  setPhase(MotorPhase::idle, t);
}

void ArmMotorModule::command(const ArmVec& q) noexcept {
  const control::JointStiffness& kps = *granted_;
  robot::ArmCommand c{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    c.joints[i] =
        robot::JointCommand{q[static_cast<Eigen::Index>(i)], std::clamp(kps[body::armBegin(side_) + i], 0.0, 1.0), 0.0,
                            robot::JointMode::angle};
  }
  arm_.write(c);
}

}  // namespace domo::skills
