// SurfaceTest (thesis §7.4, Fig. 7-6) and SurfacePlace (§7.5, Fig. 7-9) end to end on the simulated Domo.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"
#include "surface_test_util.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

ArmVec cmdq(const robot::ArmCommand& c) {
  ArmVec q;
  for (int i = 0; i < 6; ++i) q[i] = c.joints[std::size_t(i)].angle;
  return q;
}

std::string fmt(const Vec3& v) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.3f %.3f %.3f)", v.x(), v.y(), v.z());
  return b;
}

struct SurfaceRig {
  sim::SimRobot robot;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<ShelfPercept> percepts;
  SurfaceSkills s;
  TaskRequest* test = nullptr;
  TaskRequest* place = nullptr;
  ShelfDetector detector;
  ShelfPerceptionRunner runner;

  explicit SurfaceRig(const sim::Scenario& scenario, bool holding = false)
      : robot(scenario, test::shelfSimParams()), runner(robot, detector, percepts) {
    if (holding) placeBottleInHand();
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    SurfaceSkillsParams params;
    if (const char* k = std::getenv("SURFACE_KPS")) params.surface_test.reach.stiffness = std::atof(k);
    s = SurfaceSkills::declare(*process, *bridge, robot.robotModel(), percepts, params);
    test = &process->add<TaskRequest>("TestRequest", *s.task, *s.surface_test);
    place = &process->add<TaskRequest>("PlaceRequest", *s.task, *s.surface_place);
    process->start();
  }

  void placeBottleInHand() {
    actuation::JointArray<double> q{};
    const ArmVec rest = RetractArmParams{}.posture;
    for (int i = 0; i < 6; ++i) q[std::size_t(i)] = rest[i];
    robot.setPosture(q);
    const Iso3 palm = robot.bodyPose("right_palm");
    Iso3 T = Iso3::Identity();
    T.linear() = palm.rotation() * Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
    T.translation() = robot.graspPoint(body::Side::right, 0.03);
    robot.setObjectPose("bottle", T);
    robot.fixObjectToPalm("bottle", body::Side::right, true);
    actuation::JointArray<actuation::JointCommand> c{};
    for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {q[j], 0.8, 0.0, actuation::JointMode::angle};
    const robot::HandCommand g = powerGraspCommand();
    for (std::size_t k = 0; k < 4; ++k) c[body::handBegin(body::Side::right) + k] = g.joints[k];
    for (int i = 0; i < 80; ++i) {
      robot.setCommands(c);
      robot.run(0.01);
    }
    robot.fixObjectToPalm("bottle", body::Side::right, false);
  }

  template <typename Pred>
  bool runUntil(Pred pred, double max_seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(max_seconds * 100)); ++i) {
      process->runCycles(1);
      runner.poll();
      if (std::getenv("SURFACE_DEBUG") && i % 20 == 0) {
        const ArmVec q = bridge->state().angle.head<6>();
        const body::ArmModel arm(robot.robotModel(), body::Side::right);
        const auto& r = s.surface_test->lastReach();
        std::printf("t %.2f stage %s hand %s target %s depth %.3f lag %.3f cam %s owner %s rej %d j %d %s cmd %s\n", process->now(),
                    std::string(slate::toString(s.surface_test->stage())).c_str(),
                    fmt(arm.handPose(q).translation()).c_str(), fmt(r.target).c_str(), r.depth, s.surface_test->lastLag(),
                    fmt(robot.cameraPose(robot::Eye::right).translation()).c_str(), owner(robot::Resource::right_arm).c_str(),
                    int(bridge->rejected(robot::Resource::right_arm)), bridge->lastRejection(robot::Resource::right_arm).joint,
                    std::string(bridge->lastRejection(robot::Resource::right_arm).problem).c_str(),
                    fmt(arm.handPose(cmdq(r.command)).translation()).c_str());
      }
      if (pred()) return true;
    }
    return false;
  }
  void run(double seconds) {
    runUntil([] { return false; }, seconds);
  }
  std::string owner(robot::Resource r) const {
    const slate::ModuleId id = bridge->owner(r);
    return id == slate::kNoModule ? "none" : process->moduleName(id);
  }
};

bool finished(const SurfaceTest& t) { return t.successes() + t.failures() > 0; }

}  // namespace

TEST(SurfaceSim, SurfaceTestTouchesTheShelfAndMeasuresItsHeight) {
  const sim::Scenario sc = test::shelfScenario();
  SurfaceRig rig(sc);
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 25.0))
      << "stage " << slate::toString(rig.s.surface_test->stage());
  const SurfaceModel& m = rig.s.surface_test->model();
  ASSERT_EQ(rig.s.surface_test->successes(), 1u) << toString(m.outcome) << " descent " << rig.s.surface_test->lastDescent()
      << " depth " << m.reach_depth << " above " << m.hand_above_W.transpose() << " edge " << m.edge_mid_W.transpose()
      << " t " << rig.process->now() << " reach phase " << int(rig.s.surface_test->lastReach().phase)
      << " premature " << m.premature_contact;
  EXPECT_EQ(m.outcome, SurfaceOutcome::found);
  ASSERT_TRUE(m.height.ok());
  EXPECT_NEAR(m.height.value, sc.shelf.position.z(), 0.02) << "hand at " << m.hand_contact_W.transpose();
  RecordProperty("surface_height_error_mm", static_cast<int>(std::lround(1000.0 * (m.height.value - sc.shelf.position.z()))));
  // The hand came to rest on the board (in front of the edge, within the board's width).
  const Vec3 e = sc.shelf.position;
  EXPECT_GT(m.hand_contact_W.x(), e.x() - 0.05);
  EXPECT_LT(m.hand_contact_W.x(), e.x() + sc.shelf.depth);
  EXPECT_LT(std::abs(m.hand_contact_W.y() - e.y()), 0.5 * sc.shelf.width + 0.05);
  // RetractArm takes the arm back.
  rig.run(1.0);
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}

TEST(SurfaceSim, SurfaceTestReportsAShelfOutOfReach) {
  // The shelf far away (the thesis's trials C and E): the hand descends without finding it.
  const sim::Scenario sc = test::shelfScenario(Vec3(0.95, -0.25, 0.25));
  SurfaceRig rig(sc);
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 25.0))
      << "stage " << slate::toString(rig.s.surface_test->stage());
  EXPECT_EQ(rig.s.surface_test->successes(), 0u);
  EXPECT_EQ(rig.s.surface_test->model().outcome, SurfaceOutcome::out_of_reach);
  EXPECT_FALSE(rig.s.surface_test->model().height.ok());
  rig.run(0.5);
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
}
