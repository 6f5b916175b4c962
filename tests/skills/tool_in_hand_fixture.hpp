#pragma once
// Test fixtures of the tool-use tests: a tool put into the right hand by the simulator (not a hand-over),
// the arm and head at a presentation posture, and a module that raises WristWiggle, holds the grasp and
// holds the head (stand-ins for TipUse and WatchHand).
#include <cstddef>
#include <string>

#include "domo/body/joints.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/hand_commands.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/module.hpp"
#include "support/grasp_setup.hpp"

namespace domo::skills::test {

/// A scene with one tool (`kind` from the scenario catalogue) named "tool", a cluttered background,
/// no table and no shelf.
inline sim::Scenario toolScenario(const std::string& kind) {
  const std::string js = R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "background": {"clutter": true, "seed": 8},
    "objects": [{"name": "tool", "kind": ")" +
                         kind + R"(", "position": [0.5, -0.3, 0.3]}]})";
  return sim::parseScenario(js, "tool_" + kind);
}

/// The arm posture with the wrist at `wrist_W` and the wrist angles `wrist`, and the head fixating
/// `gaze_W` (converged offline with the head controller): the full 29-joint posture.
inline actuation::JointArray<double> presentationPosture(const kinematics::BodyKit& kit, const Vec3& wrist_W,
                                                         const Vec2& wrist, const Vec3& look_offset_H) {
  const kinematics::ArmKit& ak = kit.arm(body::Side::right);
  const kinematics::IkSolution sol = kinematics::solveAtNearestPosture(ak.ik(), ak.postures(), wrist_W, wrist);
  actuation::JointArray<double> q{};
  for (int i = 0; i < 6; ++i) q[std::size_t(i)] = sol.q[i];
  const Iso3 T_W_H = ak.arm().handPose(sol.q);
  kinematics::HeadController head(kit.model());
  kinematics::HeadVec h = kinematics::HeadVec::Zero();
  for (int k = 0; k < 300; ++k) h = head.step(h, T_W_H * look_offset_H, 0.01).angle;
  for (std::size_t i = 0; i < body::kHeadDof; ++i) q[body::kHeadBegin + i] = h[Eigen::Index(i)];
  return q;
}

/// Fixture: the robot at posture q with the tool laid across the right palm (its axis along the palm's
/// width, turned by `tilt` and shifted `shift` m along it), the fingers closed on it under the
/// power-grasp command for 0.8 s while the simulator holds it, then 0.5 s on the grasp alone.
inline void fixtureToolInRightHand(sim::SimRobot& robot, const actuation::JointArray<double>& q, double radius,
                                   const Mat3& tilt, double shift) {
  robot.setPosture(q);
  robot.setObjectPose("tool", examples::acrossPalm(robot, body::Side::right, radius, tilt, shift));
  robot.fixObjectToPalm("tool", body::Side::right, true);
  actuation::JointArray<actuation::JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {q[j], 0.8, 0.0, actuation::JointMode::angle};
  const robot::HandCommand g = powerGraspCommand();
  for (std::size_t k = 0; k < 4; ++k) c[body::handBegin(body::Side::right) + k] = g.joints[k];
  for (int i = 0; i < 80; ++i) {
    robot.setCommands(c);
    robot.run(0.01);
  }
  robot.fixObjectToPalm("tool", body::Side::right, false);
  for (int i = 0; i < 50; ++i) {
    robot.setCommands(c);
    robot.run(0.01);
  }
}

/// Raises WristWiggle on the right arm while `wiggle`, holds PowerGrasp on the right hand and holds the
/// head at `head` (a stand-in for TipUse and WatchHand).
class WiggleFixture final : public slate::Module {
 public:
  WiggleFixture(slate::Process& p, robot::RobotBridge& bridge, const WristWiggle& wiggler, const PowerGrasp& grasp,
                const robot::HeadCommand& head)
      : Module(p, "WiggleFixture"),
        wiggle_(raises(bridge.arbitrator(robot::Resource::right_arm), wiggler, 5.0, "wiggle the tool")),
        grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the tool")),
        head_cmd_(head) {
    head_ = bridge.claimHead(*this, 5.0);
    addThread("fixture", 10, [this] {
      if (wiggle) wiggle_.raise();
      grasp_.raise();
      head_.write(head_cmd_);
    });
  }
  bool wiggle = false;

 private:
  slate::Raise wiggle_;
  slate::Raise grasp_;
  slate::Writer<robot::HeadCommand> head_;
  robot::HeadCommand head_cmd_;
};

inline robot::HeadCommand holdHead(const actuation::JointArray<double>& q) {
  robot::HeadCommand h{};
  for (std::size_t i = 0; i < body::kHeadDof; ++i)
    h.joints[i] = robot::JointCommand{q[body::kHeadBegin + i], 1.0, 0.0, robot::JointMode::angle};
  return h;
}

}  // namespace domo::skills::test
