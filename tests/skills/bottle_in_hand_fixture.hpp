#pragma once
// Test fixtures that put the bottle into the right hand by moving it there in the simulator (not a
// hand-over): fixtureBottleInRightHand starts a skills test with the bottle already in a power grasp,
// the arm at RetractArm's posture (the bottle is fixed to the palm at the grasp point, the fingers close
// on it under the power-grasp command for 0.8 s, then the fixture lets go and the grasp alone holds it);
// TipAndHoldFixture feeds SurfacePlace a tip the test computed (from the simulator's truth) and holds
// PowerGrasp while a test places the object.
#include <cstddef>
#include <string>

#include "domo/body/joints.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/hand_commands.hpp"
#include "domo/skills/surface_place.hpp"
#include "domo/slate/module.hpp"
#include "support/grasp_setup.hpp"

namespace domo::skills::test {

inline void fixtureBottleInRightHand(sim::SimRobot& robot, const std::string& object = "bottle", double radius = 0.03) {
  actuation::JointArray<double> q{};
  const ArmVec rest = RetractArmParams{}.posture;
  for (int i = 0; i < 6; ++i) q[std::size_t(i)] = rest[i];
  robot.setPosture(q);
  robot.setObjectPose(object, examples::acrossPalm(robot, body::Side::right, radius));
  robot.fixObjectToPalm(object, body::Side::right, true);
  actuation::JointArray<actuation::JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {q[j], 0.8, 0.0, actuation::JointMode::angle};
  const robot::HandCommand g = powerGraspCommand();
  for (std::size_t k = 0; k < 4; ++k) c[body::handBegin(body::Side::right) + k] = g.joints[k];
  for (int i = 0; i < 80; ++i) {
    robot.setCommands(c);
    robot.run(0.01);
  }
  robot.fixObjectToPalm(object, body::Side::right, false);
}

/// Feeds SurfacePlace the tip `tip_H` while `tip_valid` and raises PowerGrasp on the right hand
/// (priority 5) while `hold`, every 10 ms: a fixture for tests that place the object themselves.
class TipAndHoldFixture final : public slate::Module {
 public:
  TipAndHoldFixture(slate::Process& p, robot::RobotBridge& bridge, SurfacePlace& place, const PowerGrasp& grasp)
      : Module(p, "TipAndHoldFixture"),
        grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the placed object")) {
    tip_ = writes(place.tipWire());
    addThread("feed", 10, [this] {
      if (tip_valid) tip_.write(ObjectTip{Stamped<Vec3>{now(), Status::ok, tip_H}});
      if (hold) grasp_.raise();
    });
  }

  bool tip_valid = false;     // send tip_H to SurfacePlace
  bool hold = false;          // raise PowerGrasp on the right hand
  Vec3 tip_H = Vec3::Zero();  // the object's tip in the hand frame {H}, m

 private:
  slate::Raise grasp_;  // PowerGrasp on the right hand
  slate::Writer<ObjectTip> tip_;
};

}  // namespace domo::skills::test
