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
#include "allocation_counter.hpp"
#include "surface_test_util.hpp"
#include "bottle_in_hand_fixture.hpp"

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
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<ShelfPercept> percepts;
  SurfaceSkills s;
  TaskRequest* test = nullptr;
  TaskRequest* place = nullptr;
  skills::test::TipAndHoldFixture* feed = nullptr;
  ShelfDetector detector;
  ShelfPerceptionRunner runner;

  explicit SurfaceRig(const sim::Scenario& scenario, bool holding = false, SurfaceSkillsParams params = {},
                      bool perfect_calibration = false)
      : robot(scenario, skills::test::shelfSimParams(160, 120, perfect_calibration)),
        runner(robot, detector, percepts) {
    if (holding) fixtureBottleInHand();
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    s = SurfaceSkills::declare(*process, *bridge, kit, percepts, params);
    test = &process->add<TaskRequest>("TestRequest", *s.task, *s.surface_test);
    place = &process->add<TaskRequest>("PlaceRequest", *s.task, *s.surface_place);
    feed = &process->add<skills::test::TipAndHoldFixture>(*bridge, *s.surface_place, *s.power_grasp);
    process->start();
  }

  void fixtureBottleInHand() { domo::skills::test::fixtureBottleInRightHand(robot); }

  template <typename Pred>
  bool runUntil(Pred pred, double max_seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(max_seconds * 100)); ++i) {
      process->runCycles(1);
      runner.poll();
      if (std::getenv("SURFACE_DEBUG") && i % 20 == 0) {  // SURFACE_DEBUG=1: a trace every 0.2 s
        const ArmVec q = bridge->state().angle.head<6>();
        const body::ArmModel arm(robot.robotModel(), body::Side::right);
        const auto& r = s.surface_test->lastReach();
        std::printf(
            "tilt %.0f t %.2f place %s stage %s hand %s target %s depth %.3f lag %.3f cam %s owner %s rej %d j %d %s "
            "cmd %s\n",
            std::acos(robot.objectPose("bottle").linear()(2, 2)) * 57.3, process->now(),
            std::string(slate::toString(s.surface_place->stage())).c_str(),
            std::string(slate::toString(s.surface_test->stage())).c_str(), fmt(arm.handPose(q).translation()).c_str(),
            fmt(r.target).c_str(), r.depth, s.surface_test->lastLag(),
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
  const sim::Scenario sc = skills::test::shelfScenario();
  SurfaceRig rig(sc);
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 25.0))
      << "stage " << slate::toString(rig.s.surface_test->stage());
  const SurfaceModel& m = rig.s.surface_test->model();
  ASSERT_EQ(rig.s.surface_test->successes(), 1u)
      << toString(m.outcome) << " descent " << rig.s.surface_test->lastDescent() << " depth " << m.reach_depth
      << " above " << m.hand_above_W.transpose() << " edge " << m.edge_mid_W.transpose() << " t " << rig.process->now()
      << " reach phase " << int(rig.s.surface_test->lastReach().phase) << " premature " << m.premature_contact;
  EXPECT_EQ(m.outcome, SurfaceOutcome::found);
  ASSERT_TRUE(m.height.ok());
  EXPECT_NEAR(m.height.value, sc.shelf.position.z(), 0.02) << "hand at " << m.hand_contact_W.transpose();
  RecordProperty("surface_height_error_mm",
                 static_cast<int>(std::lround(1000.0 * (m.height.value - sc.shelf.position.z()))));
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
  const sim::Scenario sc = skills::test::shelfScenario(Vec3(0.95, -0.25, 0.25));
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

TEST(SurfaceSim, SurfacePlacePutsTheBottleUprightOnTheShelf) {
  // With perfect camera calibration. With CalibrationError::realistic() this run fails: after
  // SurfaceTest (which still succeeds, height error −1 mm) the bottle put into the hand tilts 26° in
  // the grasp during RetractArm, before SurfacePlace starts, and falls off the board at release (119°);
  // docs/surface.md. The bottle and its tip come from test fixtures (TipAndHoldFixture); the run with the
  // person's hand-over, the prior tip and the realistic error is in surface_handover_sim_test.cpp.
  const sim::Scenario sc = skills::test::shelfScenario();
  SurfaceRig rig(sc, false, {}, true);
  // SurfaceTest first, with the empty hand (PuttingStuffAway's order, §10.4).
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 25.0));
  ASSERT_EQ(rig.s.surface_test->successes(), 1u) << toString(rig.s.surface_test->model().outcome);
  rig.test->set(false);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.retract->status().value().phase == MotorPhase::arrived; }, 6.0));
  // Fixture: the bottle placed in the hand (fixObjectToPalm while PowerGrasp closes), as if just handed over.
  const Iso3 palm = rig.robot.bodyPose("right_palm");
  Iso3 T = Iso3::Identity();
  T.linear() = palm.rotation() * Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  T.translation() = rig.robot.graspPoint(body::Side::right, 0.03);
  rig.robot.setObjectPose("bottle", T);
  rig.robot.fixObjectToPalm("bottle", body::Side::right, true);
  rig.feed->hold = true;
  rig.run(1.0);
  rig.robot.fixObjectToPalm("bottle", body::Side::right, false);
  rig.run(0.5);
  rig.feed->hold = false;
  ASSERT_TRUE(rig.s.grasp->output().value().grasped) << "the bottle was not held";
  ASSERT_TRUE(rig.robot.objectInHand("bottle", body::Side::right));
  // Fixture for TipEstimate's output: the bottle's true top in {H}.
  rig.feed->tip_H = rig.robot.handPose(body::Side::right).inverse() * rig.robot.objectFeaturePoint("bottle");
  rig.feed->tip_valid = true;
  rig.place->set(true);
  const SurfacePlace& place = *rig.s.surface_place;
  ASSERT_TRUE(rig.runUntil([&] { return place.successes() + place.failures() > 0; }, 20.0))
      << "stage " << slate::toString(place.stage());
  ASSERT_EQ(place.successes(), 1u) << "failed in " << slate::toString(place.failedIn()) << ", planned "
                                   << place.planned() << ", decision " << int(place.decision().status) << ", alignment "
                                   << place.alignmentError();
  EXPECT_EQ(place.decision().placement, Placement::upright);
  const PlacementDecision& d = place.decision();
  EXPECT_NEAR(d.axis_length, (rig.feed->tip_H - place.params().palm_point_H).norm(), 1e-12);
  EXPECT_NEAR(d.aperture, 0.06, 0.01);  // GraspAperture on the 60 mm bottle
  EXPECT_NEAR(d.stability, d.aperture / d.axis_length, 1e-12);
  rig.place->set(false);
  rig.run(2.5);
  // The bottle stands on the board, upright within 20°, out of the hand; the arm is back with RetractArm.
  const Iso3 B = rig.robot.objectPose("bottle");
  const double tilt = std::acos(std::clamp(B.linear().col(2).z(), -1.0, 1.0));
  EXPECT_LT(tilt, 20.0 * M_PI / 180.0) << "tilt " << tilt * 180.0 / M_PI << " deg";
  const Vec3 e = sc.shelf.position;
  EXPECT_GT(B.translation().x(), e.x());
  EXPECT_LT(B.translation().x(), e.x() + sc.shelf.depth);
  EXPECT_LT(std::abs(B.translation().y() - e.y()), 0.5 * sc.shelf.width);
  EXPECT_NEAR(B.translation().z(), e.z() + 0.5 * sc.objects[0].length, 0.03);  // resting on the top
  EXPECT_FALSE(rig.robot.objectInHand("bottle", body::Side::right, 1));
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_GT((rig.robot.handPose(body::Side::right).translation() - B.translation()).norm(), 0.12);
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
  RecordProperty("bottle_tilt_deg", static_cast<int>(std::lround(tilt * 180.0 / M_PI)));
}

TEST(SurfaceSim, TheSurfaceSkillTicksDoNotAllocate) {
  // Physics only (no rendering); ShelfDetect is fed the true edge as the perception runner would.
  const sim::Scenario sc = skills::test::shelfScenario();
  sim::SimParams params = skills::test::shelfSimParams();
  params.render_eyes = false;
  sim::SimRobot robot(sc, params);
  const kinematics::BodyKit kit(robot.robotModel());
  SteppedClock clock;
  clock.attach(robot);
  slate::Process process(clock);
  robot::RobotBridge bridge(process, robot);
  LatestValue<ShelfPercept> percepts;
  SurfaceSkills s = SurfaceSkills::declare(process, bridge, kit, percepts);
  auto& request = process.add<TaskRequest>("TestRequest", *s.task, *s.surface_test);
  process.start();
  ShelfPercept truth;
  truth.status = Status::ok;
  truth.fiducial_W = robot.fiducialPositions();
  truth.edge_mid_W = 0.5 * (truth.fiducial_W[0] + truth.fiducial_W[1]);
  truth.edge_dir_W = (truth.fiducial_W[1] - truth.fiducial_W[0]).normalized();
  request.set(true);
  std::size_t allocations = 0;
  for (int i = 0; i < 2500 && s.surface_test->successes() + s.surface_test->failures() == 0; ++i) {
    if (i % 3 == 0) percepts.write(truth);  // 33 Hz
    domo::test::AllocationCounter count;
    process.runCycles(1);
    if (i > 10) allocations += count.allocations();  // after the first cycles of every module
  }
  EXPECT_EQ(s.surface_test->successes(), 1u) << toString(s.surface_test->model().outcome);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(process.faults(), 0u);
}

TEST(SurfaceSim, SurfaceTestRetractsAfterPrematureContact) {
  // Fig. 7-7 B: the fixation target on the edge itself, so the hand meets the edge on the way out; the
  // reach retracts a fixed distance (5 cm) and lowers from there. Measured here: the retraction puts the
  // hand in front of the edge, so the descent finds nothing and the skill reports out_of_reach (the
  // thesis: "a richer search strategy could be implemented based on the contact forces"; docs/surface.md).
  const sim::Scenario sc = skills::test::shelfScenario();
  // With perfect camera calibration. With CalibrationError::realistic() (the edge seen up to 5 cm
  // off) the premature contact still happens, but after the retreat the descent finds the board
  // (outcome found), so this pin of the limitation needs the fixation point on the edge itself.
  SurfaceSkillsParams params;
  params.shelf_seek.fixate_height = 0.0;
  SurfaceRig rig(sc, false, params, true);
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 25.0));
  const SurfaceModel& m = rig.s.surface_test->model();
  EXPECT_TRUE(m.premature_contact);
  EXPECT_LT(m.reach_depth, params.surface_test.reach.z_end);
  EXPECT_EQ(m.outcome, SurfaceOutcome::out_of_reach);
  EXPECT_LT(m.hand_above_W.x(), sc.shelf.position.x());  // retracted to in front of the edge
  rig.run(0.5);
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
}
