#pragma once
// A test fixture that puts the bottle into the right hand by moving it there in the simulator (not a
// hand-over): fixtureBottleInRightHand starts a skills test with the bottle already in a power grasp,
// the arm at RetractArm's posture (the bottle is fixed to the palm at the grasp point, the fingers close
// on it under the power-grasp command for 0.8 s, then the fixture lets go and the grasp alone holds it).
// The surface tests' fixtures are in examples/support/surface_rig.hpp.
#include <cstddef>
#include <string>

#include "domo/body/joints.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/arm_modules.hpp"
#include "domo/skills/hand_commands.hpp"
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

}  // namespace domo::skills::test
