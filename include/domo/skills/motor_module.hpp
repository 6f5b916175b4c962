#pragma once
// What the limb primitives share (RetractArm, PersonReach, PowerGrasp, GraspRelease): the module
// "<Base>.<side>", the robot bridge, and the MotorStatus it publishes on "<name>.Status" every cycle
// (phase, activations, ownership). ArmMotorModule adds what the two arm primitives share: the arm
// claimed at a fixed priority, a stiffness request to StiffnessAdapt (§7.1), the granted Kps and a
// joint move. The ticks never allocate.
#include "domo/control/stiffness_adapt.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/body_modules.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/percepts.hpp"
#include "domo/slate/module.hpp"

namespace domo::skills {

class MotorModule : public slate::Module {
 public:
  slate::Wire<MotorStatus>& status() noexcept { return *status_wire_; }
  body::Side side() const noexcept { return side_; }

 protected:
  /// Declares the module "<base>.<side>" and its status wire.
  MotorModule(slate::Process& p, const char* base, robot::RobotBridge& bridge, body::Side side);

  /// First in every update, with whether the module owns its resource now: true in the cycle it
  /// takes the resource (counted as an activation).
  bool takes(bool owns_now) noexcept;
  void setPhase(MotorPhase phase, double t) noexcept;
  /// Last in every update: publish the status with this cycle's ownership.
  void publish() noexcept { status_.write(s_); }

  robot::RobotBridge& bridge_;
  const body::Side side_;
  MotorStatus s_;

 private:
  slate::Wire<MotorStatus>* status_wire_ = nullptr;
  slate::Writer<MotorStatus> status_;
};

class ArmMotorModule : public MotorModule {
 protected:
  /// Claims the arm at `arm_priority` and the arm's stiffness groups at `stiffness_priority`.
  ArmMotorModule(slate::Process& p, const char* base, const BodyModules& body, body::Side side, double arm_priority,
                 double stiffness_priority);

  bool ownsArm() const noexcept { return owns(bridge_.arbitrator(robot::arm(side_))); }
  /// Out of control: stop the move, withdraw the stiffness request, idle.
  void idle(double t) noexcept;
  /// Angle-mode command to q with the per-joint Kps StiffnessAdapt granted (always a request).
  void command(const ArmVec& q) noexcept;

  control::ArmStiffnessRequest stiffness_;
  JointTrajectory trajectory_;

 private:
  slate::Writer<robot::ArmCommand> arm_;
  slate::Reader<control::JointStiffness> granted_;
};

}  // namespace domo::skills
