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
#include "support/surface_rig.hpp"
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

// The shared set-up (examples/support/surface_rig.hpp) with the tests' defaults: 160 × 120 eyes, the
// realistic calibration error unless `perfect_calibration`; SURFACE_DEBUG=1 prints a trace every 0.2 s.
struct SurfaceRig : examples::SurfaceRig {
  explicit SurfaceRig(const sim::Scenario& scenario, SurfaceSkillsParams params = {}, bool perfect_calibration = false,
                      int eye_width = 160, int eye_height = 120)
      : examples::SurfaceRig(scenario, examples::shelfSimParams(eye_width, eye_height, perfect_calibration), params) {
    if (std::getenv("SURFACE_DEBUG")) after_cycle = [this] { trace(); };
  }

  void trace() {
    if (++cycles_ % 20 != 0) return;
    const ArmVec q = bridge->state().angle.head<6>();
    const body::ArmModel& arm = kit.arm(body::Side::right).arm();
    const auto& r = s.surface_test->lastReach();
    std::printf(
        "t %.2f place %s test %s grasped %d tip %d kps %.2f/%.2f hand %s target %s depth %.3f lag %.3f owner %s rej %d "
        "%s cmd %s load %s tau %s G %s\n",
        process->now(), std::string(slate::toString(s.surface_place->stage())).c_str(),
        std::string(slate::toString(s.surface_test->stage())).c_str(), int(s.grasp->output().value().grasped),
        int(s.surface_place->tipWire().value().tip_H.ok()),
        s.stiffness_adapt->output().value()[body::armBegin(body::Side::right)],
        s.stiffness_adapt->output().value()[body::armBegin(body::Side::right) + 4],
        fmt(arm.handPose(q).translation()).c_str(), fmt(r.target).c_str(), r.depth, s.surface_test->lastLag(),
        owner(robot::Resource::right_arm).c_str(), int(bridge->rejected(robot::Resource::right_arm)),
        std::string(bridge->lastRejection(robot::Resource::right_arm).problem).c_str(),
        fmt(arm.handPose(cmdq(r.command)).translation()).c_str(), fmt(s.surface_place->loadTorque().head<3>()).c_str(),
        fmt(bridge->state().torque.segment<3>(body::armBegin(body::Side::right))).c_str(),
        fmt(arm.gravityTorques(q).head<3>()).c_str());
  }

 private:
  int cycles_ = 0;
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

/// SurfaceTest with the empty hand (PuttingStuffAway's order, §10.4), then `object` put into the hand by
/// the fixture (fixObjectToPalm while PowerGrasp closes, as if just handed over), its true tip fed as
/// TipEstimate's output (fixture), and SurfacePlace requested until it finishes.
void surfaceTestThenPlace(SurfaceRig& rig, const std::string& object, double radius) {
  ASSERT_TRUE(rig.surfaceTest()) << toString(rig.s.surface_test->model().outcome);
  ASSERT_TRUE(rig.putInHand(object, radius)) << "the " << object << " was not held";
  const Vec3 tip_H = rig.trueTipH(object);  // fixture for TipEstimate's output
  const SurfacePlace& place = *rig.s.surface_place;
  ASSERT_TRUE(rig.place(tip_H)) << "stage " << slate::toString(place.stage()) << ", failed in "
                                << slate::toString(place.failedIn()) << ", planned " << place.planned() << ", decision "
                                << int(place.decision().status) << ", alignment " << place.alignmentError();
  const PlacementDecision& d = place.decision();
  EXPECT_NEAR(d.axis_length, (tip_H - place.params().palm_point_H).norm(), 1e-12);
  EXPECT_NEAR(d.stability, d.aperture / d.axis_length, 1e-12);
}

void expectOnTheBoard(const SurfaceRig& rig, const std::string& object) {
  EXPECT_TRUE(rig.onTheBoard(object)) << rig.robot.objectPose(object).translation().transpose();
  EXPECT_FALSE(rig.robot.objectInHand(object, body::Side::right, 1));
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_GT((rig.robot.handPose(body::Side::right).translation() - rig.robot.objectPose(object).translation()).norm(),
            0.12);
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}

TEST(SurfaceSim, SurfacePlacePutsTheBottleUprightOnTheShelf) {
  // With perfect camera calibration; the run with the person's hand-over, the prior tip and the realistic
  // error is in surface_handover_sim_test.cpp (docs/surface.md).
  const sim::Scenario sc = skills::test::shelfScenario();
  SurfaceRig rig(sc, {}, true);
  ASSERT_NO_FATAL_FAILURE(surfaceTestThenPlace(rig, "bottle", 0.03));
  const PlacementDecision& d = rig.s.surface_place->decision();
  EXPECT_EQ(d.placement, Placement::upright);
  EXPECT_NEAR(d.aperture, 0.06, 0.01);  // GraspAperture on the 60 mm bottle
  // CompliantLower at Kps = 0 fed the bottle's load: the measured torques minus the arm's gravity.
  EXPECT_GT(rig.s.surface_place->loadTorque().head<4>().norm(), 0.1);
  // The bottle stands on the board, upright within 20°, resting on the top.
  const double tilt = rig.tiltDeg("bottle");
  EXPECT_LT(tilt, 20.0) << "tilt " << tilt << " deg";
  EXPECT_NEAR(rig.robot.objectPose("bottle").translation().z(), sc.shelf.position.z() + 0.5 * sc.objects[0].length,
              0.03);
  expectOnTheBoard(rig, "bottle");
  RecordProperty("bottle_tilt_deg", static_cast<int>(std::lround(tilt)));
}

TEST(SurfaceSim, SurfacePlaceWithLargerEyesDoesNotTipTheBottle) {
  // The same with 320 × 240 eyes (the fixture-placed bottle had tipped over at touch-down there when the
  // arm followed a descending target at Kps 0.2, docs/surface.md).
  const sim::Scenario sc = skills::test::shelfScenario();
  SurfaceRig rig(sc, {}, true, 320, 240);
  ASSERT_NO_FATAL_FAILURE(surfaceTestThenPlace(rig, "bottle", 0.03));
  EXPECT_EQ(rig.s.surface_place->decision().placement, Placement::upright);
  const double tilt = rig.tiltDeg("bottle");
  EXPECT_LT(tilt, 20.0) << "tilt " << tilt << " deg";
  expectOnTheBoard(rig, "bottle");
  RecordProperty("bottle_tilt_deg", static_cast<int>(std::lround(tilt)));
}

TEST(SurfaceSim, SurfacePlaceLaysALongThinObjectDown) {
  // A 26 cm stick of 30 mm square section (a duster's handle; square so that it cannot roll off the
  // board), held at its middle: η = g_a/‖a‖ ≈ 0.2 < 0.25, so SurfacePlace lays it down (§7.5: "rotated so
  // a is parallel to the surface"). Its tip is the end that is higher in the grasp (fixture, from the truth).
  sim::Scenario sc = skills::test::shelfScenario();
  sim::ObjectSpec stick = sim::objectDefaults(sim::ObjectKind::box);
  stick.name = "stick";
  stick.size = Vec3(0.03, 0.03, 0.26);
  stick.mass = 0.12;
  stick.position = Vec3(0.9, 0.1, -0.06);
  sc.objects.push_back(stick);
  sim::validate(sc);
  SurfaceRig rig(sc, {}, true);
  ASSERT_TRUE(rig.surfaceTest()) << toString(rig.s.surface_test->model().outcome);
  ASSERT_TRUE(rig.putInHand("stick", 0.015)) << "the stick was not held";
  const Iso3 B = rig.robot.objectPose("stick");
  const Vec3 e0 = B * Vec3(0.0, 0.0, 0.13), e1 = B * Vec3(0.0, 0.0, -0.13);
  const Vec3 tip_H = rig.inHand(e0.z() > e1.z() ? e0 : e1);
  const SurfacePlace& place = *rig.s.surface_place;
  ASSERT_TRUE(rig.place(tip_H)) << "failed in " << slate::toString(place.failedIn()) << ", planned " << place.planned()
                                << ", alignment " << place.alignmentError();
  const PlacementDecision& d = place.decision();
  EXPECT_EQ(d.placement, Placement::lying_down) << "eta " << d.stability << " g_a " << d.aperture;
  EXPECT_LT(d.stability, 0.25);
  EXPECT_LT(place.alignmentError(), 10.0 * M_PI / 180.0);  // SurfaceReach found the axis level
  // Lying on the board: its axis within 20° of horizontal, resting on the top.
  const double tilt = rig.tiltDeg("stick");
  EXPECT_GT(tilt, 70.0) << "tilt " << tilt << " deg";
  EXPECT_LT(tilt, 110.0) << "tilt " << tilt << " deg";
  EXPECT_NEAR(rig.robot.objectPose("stick").translation().z(), sc.shelf.position.z() + 0.015, 0.02);
  expectOnTheBoard(rig, "stick");
  RecordProperty("stick_tilt_deg", static_cast<int>(std::lround(tilt)));
}

TEST(SurfaceSim, TheSurfaceSkillTicksDoNotAllocate) {
  // Physics only (no rendering); ShelfDetect is fed the true edge as the perception runner would. A whole
  // SurfaceTest, then (the bottle put into the hand by the fixture, not counted) a whole SurfacePlace with
  // SurfaceReach's plan and CompliantLower.
  sim::SimParams params = examples::shelfSimParams();
  params.render_eyes = false;
  examples::SurfaceRig rig(skills::test::shelfScenario(), params);
  ShelfPercept truth;
  truth.status = Status::ok;
  truth.fiducial_W = rig.robot.fiducialPositions();
  truth.edge_mid_W = 0.5 * (truth.fiducial_W[0] + truth.fiducial_W[1]);
  truth.edge_dir_W = (truth.fiducial_W[1] - truth.fiducial_W[0]).normalized();
  std::size_t allocations = 0;
  int cycles = 0;
  auto counted = [&](auto done, double seconds) {
    for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
      if (cycles++ % 3 == 0) rig.percepts.write(truth);  // 33 Hz
      domo::test::AllocationCounter count;
      rig.process->runCycles(1);
      if (cycles > 10) allocations += count.allocations();  // after the first cycles of every module
      if (done()) return true;
    }
    return false;
  };
  const SurfaceTest& test = *rig.s.surface_test;
  rig.test->set(true);
  ASSERT_TRUE(counted([&] { return test.successes() + test.failures() > 0; }, 25.0));
  EXPECT_EQ(test.successes(), 1u) << toString(test.model().outcome);
  rig.test->set(false);
  ASSERT_TRUE(counted([&] { return rig.s.retract->status().value().phase == MotorPhase::arrived; }, 6.0));
  ASSERT_TRUE(rig.putInHand("bottle", 0.03));
  rig.feed->tip_H = rig.trueTipH("bottle");
  rig.feed->tip_valid = true;
  const SurfacePlace& place = *rig.s.surface_place;
  rig.place_request->set(true);
  ASSERT_TRUE(counted([&] { return place.successes() + place.failures() > 0; }, 20.0));
  EXPECT_EQ(place.successes(), 1u) << "failed in " << slate::toString(place.failedIn());
  EXPECT_GT(rig.s.surface_reach->status().value().activations, 0u);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}

TEST(SurfaceSim, SurfaceTestReapproachesAfterPrematureContact) {
  // Fig. 7-7 B: the fixation target on the edge itself, so the hand meets the edge on the way out. The
  // reach retracts a fixed distance (5 cm); from there the hand would lower in front of the edge and
  // find nothing, so (ours) the ray is raised 8 cm and the reach extends again to 6 cm past the contact
  // depth, and the hand lowers onto the board from there.
  const sim::Scenario sc = skills::test::shelfScenario();
  SurfaceSkillsParams params;
  params.shelf_seek.fixate_height = 0.0;
  SurfaceRig rig(sc, params, true);
  rig.test->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return finished(*rig.s.surface_test); }, 30.0));
  const SurfaceModel& m = rig.s.surface_test->model();
  EXPECT_TRUE(m.premature_contact);
  EXPECT_EQ(m.reapproaches, 1u);
  ASSERT_EQ(m.outcome, SurfaceOutcome::found) << "above " << m.hand_above_W.transpose() << " depth " << m.reach_depth;
  ASSERT_TRUE(m.height.ok());
  EXPECT_NEAR(m.height.value, sc.shelf.position.z(), 0.02) << "hand at " << m.hand_contact_W.transpose();
  EXPECT_GT(m.hand_contact_W.x(), sc.shelf.position.x());  // on the board, past the edge
  EXPECT_LT(m.hand_contact_W.x(), sc.shelf.position.x() + sc.shelf.depth);
  RecordProperty("surface_height_error_mm",
                 static_cast<int>(std::lround(1000.0 * (m.height.value - sc.shelf.position.z()))));
  rig.run(1.0);
  EXPECT_EQ(rig.owner(robot::Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}
