// SurfaceTest (§7.4) → AssistedGrasp from the person (§8.2) → SurfacePlace (§7.5) on the simulated
// Domo: the order of PuttingStuffAway (§10.4, Fig. 10-16), with the chapter 8 and the surface graphs
// on one process sharing the body modules and the right arm's primitives, both perception runners on
// the right eye, the realistic camera calibration error, and SurfacePlace's tip from GraspTipPrior
// (the measured grasp and the prior "a bottle of length L").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "domo/core/data_path.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/grasp_tip_prior.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"
#include "surface_test_util.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

struct PutAwayRig {
  sim::Scenario scenario;
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  std::unique_ptr<BodyModules> body;
  std::unique_ptr<ArmPrimitives> arm;
  LatestValue<PersonPercept> person_percepts;
  LatestValue<ShelfPercept> shelf_percepts;
  CooperativeSkills c;
  SurfaceSkills s;
  TaskRequest* test = nullptr;
  TaskRequest* take = nullptr;
  TaskRequest* place = nullptr;
  GraspTipPrior* tip = nullptr;
  ShelfDetector shelf_detector;
  ShelfPerceptionRunner shelf_runner;
  PersonDetector person_detector;
  PerceptionRunner person_runner;

  static PersonDetectorParams detectorParams(const sim::SimRobot& r, std::uint64_t seed) {
    PersonDetectorParams p;
    p.ses_origin_W = egoSphereOrigin(r.robotModel());
    p.seed = seed;
    return p;
  }

  PutAwayRig()
      : scenario(sim::loadScenario(dataPath("skills/scenarios/surface_place.json"))),
        robot(scenario, skills::test::shelfSimParams(160, 120, false)),
        shelf_runner(robot, shelf_detector, shelf_percepts),
        person_detector(detectorParams(robot, scenario.seed)),
        person_runner(robot, person_detector, person_percepts) {
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    body = std::make_unique<BodyModules>(BodyModules::declare(*process, *bridge, kit));
    arm = std::make_unique<ArmPrimitives>(ArmPrimitives::declare(*process, *body, body::Side::right));
    c = CooperativeSkills::declare(*process, *body, *arm, person_percepts);
    s = SurfaceSkills::declare(*process, *body, *arm, shelf_percepts);
    test = &process->add<TaskRequest>("TestRequest", arm->task, *s.surface_test);
    take = &process->add<TaskRequest>("TakeRequest", arm->task, *c.assisted_grasp);
    place = &process->add<TaskRequest>("PlaceRequest", arm->task, *s.surface_place);
    GraspTipPriorParams tp;
    tp.object_length = scenario.findObject("bottle")->length;  // the prior
    tip = &process->add<GraspTipPrior>(*arm, *s.surface_place, tp);
    process->start();
  }

  template <typename Pred>
  bool runUntil(Pred pred, double max_seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(max_seconds * 100)); ++i) {
      process->runCycles(1);
      person_runner.poll();
      shelf_runner.poll();
      if (pred()) return true;
    }
    return false;
  }
  std::string owner(robot::Resource r) const { return bridge->ownerName(r); }
};

}  // namespace

TEST(SurfaceSim, TheBottleThePersonHandsOverIsPutUprightOnTheShelf) {
  PutAwayRig rig;
  // 1. SurfaceTest with the empty hand; the head is ShelfSeek's while it runs (above PersonSeek).
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.surface_test->stage() == slate::Stage::precondition; }, 15.0));
  rig.runUntil([] { return false; }, 0.1);
  EXPECT_EQ(rig.s.surface_test->stage(), slate::Stage::precondition);
  EXPECT_EQ(rig.owner(robot::Resource::head), "ShelfSeek");
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.surface_test->successes() + rig.s.surface_test->failures() > 0; }, 30.0));
  ASSERT_EQ(rig.s.surface_test->successes(), 1u) << toString(rig.s.surface_test->model().outcome);
  rig.test->set(false);
  ASSERT_TRUE(rig.runUntil([&] { return rig.arm->retract.status().value().phase == MotorPhase::arrived; }, 6.0));
  // 2. AssistedGrasp: the person holds the bottle out once asked (their hand_over behaviour).
  sim::PersonAction hand_over;
  hand_over.type = sim::PersonAction::Type::hand_over;
  hand_over.object = "bottle";
  hand_over.timeout = 30.0;
  rig.robot.person().enqueue(hand_over);
  rig.take->set(true);
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.c.assisted_grasp->successes() + rig.c.assisted_grasp->failures() > 0; }, 25.0))
      << "stage " << slate::toString(rig.c.assisted_grasp->stage());
  ASSERT_EQ(rig.c.assisted_grasp->successes(), 1u);
  EXPECT_EQ(rig.c.assisted_grasp->lastTrigger(), HandOverTrigger::contact);  // the person's press, felt
  EXPECT_TRUE(rig.robot.person().holding(0).empty());                        // the person let go
  rig.take->set(false);
  ASSERT_TRUE(rig.runUntil([&] { return rig.arm->retract.status().value().phase == MotorPhase::arrived; }, 6.0));
  const GraspPercept& g = rig.arm->grasp.output().value();
  ASSERT_TRUE(g.grasped);
  EXPECT_NEAR(g.aperture, 0.06, 0.01);  // GraspAperture on the 60 mm bottle
  // The prior tip: L/2 along the grasp axis, on the end that was up; the bottle's top is there within
  // 3 cm (measured 2.7 cm: the grasp sits 2.6 cm further along the fingers than the palm centre).
  ASSERT_NE(rig.tip->axisSign(), 0);
  const Vec3 truth_tip_H = rig.robot.handPose(body::Side::right).inverse() * rig.robot.objectFeaturePoint("bottle");
  EXPECT_LT((rig.tip->tipH() - truth_tip_H).norm(), 0.03)
      << rig.tip->tipH().transpose() << " / " << truth_tip_H.transpose();
  // 3. SurfacePlace.
  rig.place->set(true);
  const SurfacePlace& place = *rig.s.surface_place;
  ASSERT_TRUE(rig.runUntil([&] { return place.successes() + place.failures() > 0; }, 25.0))
      << "stage " << slate::toString(place.stage());
  ASSERT_EQ(place.successes(), 1u) << "failed in " << slate::toString(place.failedIn());
  EXPECT_EQ(place.decision().placement, Placement::upright);
  rig.place->set(false);
  rig.runUntil([] { return false; }, 2.5);
  // The bottle stands on the board (upright within 20°: upside down would be 180°), out of the hand.
  const Iso3 B = rig.robot.objectPose("bottle");
  const double tilt = std::acos(std::clamp(B.linear().col(2).z(), -1.0, 1.0));
  EXPECT_LT(tilt, 20.0 * M_PI / 180.0) << "tilt " << tilt * 180.0 / M_PI << " deg";
  const Vec3 e = rig.scenario.shelf.position;
  EXPECT_GT(B.translation().x(), e.x());
  EXPECT_LT(B.translation().x(), e.x() + rig.scenario.shelf.depth);
  EXPECT_LT(std::abs(B.translation().y() - e.y()), 0.5 * rig.scenario.shelf.width);
  EXPECT_NEAR(B.translation().z(), e.z() + 0.5 * rig.scenario.findObject("bottle")->length, 0.03);
  EXPECT_FALSE(rig.robot.objectInHand("bottle", body::Side::right, 1));
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
  RecordProperty("bottle_tilt_mdeg", static_cast<int>(std::lround(1000.0 * tilt * 180.0 / M_PI)));
}
