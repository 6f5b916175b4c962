// VocalRequest's "shelf" (§8.1.4, docs/speech.md) binds to PuttingStuffAway by name and raises it on its task
// arbitrator: the graph of domo_wiring --graph putting_stuff_away on the kinematic robot, text channel only.
#include <gtest/gtest.h>

#include "domo/body/robot_model.hpp"
#include "domo/core/clock.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/putting_stuff_away.hpp"
#include "domo/slate/process.hpp"
#include "domo/speech/vocal_request.hpp"

using namespace domo;
using namespace domo::skills;

TEST(PuttingStuffAway, VocalRequestsShelfCommandRaisesIt) {
  const body::RobotModel model = body::RobotModel::loadDefault();
  const kinematics::BodyKit kit(model);
  robot::KinematicRobot robot;
  SteppedClock clock;
  slate::Process process(clock);
  robot::RobotBridge bridge(process, robot);
  LatestValue<PersonPercept> persons;
  LatestValue<ShelfPercept> shelves;
  const BodyModules body = BodyModules::declare(process, bridge, kit);
  const ArmPrimitives arm = ArmPrimitives::declare(process, body, body::Side::right);
  const CooperativeSkills c = CooperativeSkills::declare(process, body, arm, persons);
  const SurfaceSkills s = SurfaceSkills::declare(process, body, arm, shelves);
  const PuttingStuffAway& put = PuttingStuffAway::declare(process, arm, c, s);
  speech::VocalRequestParams vp;
  vp.listen = false;
  vp.request_ms = 120000;  // the whole task (docs/putting-stuff-away.md)
  auto& vocal = process.add<speech::VocalRequest>(bridge, robot, vp);
  clock.attach(robot);
  vocal.bindDefaults();
  process.start();
  process.runCycles(3);
  EXPECT_FALSE(arm.task.wasRaised(put.id()));
  EXPECT_EQ(put.stage(), slate::Stage::wait);
  ASSERT_TRUE(vocal.hear("domo put this on the shelf"));
  process.runCycles(3);
  EXPECT_TRUE(arm.task.wasRaised(put.id()));
  EXPECT_FALSE(arm.task.wasRaised(s.surface_place->id()));  // bound to PuttingStuffAway, not SurfacePlace
  EXPECT_EQ(put.stage(), slate::Stage::ready);              // requested: waiting for ShelfDetect
  ASSERT_TRUE(vocal.hear("domo stop"));
  process.runCycles(3);
  EXPECT_FALSE(arm.task.wasRaised(put.id()));
  EXPECT_EQ(put.stage(), slate::Stage::wait);
}
