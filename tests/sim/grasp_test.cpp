// Grasping in the simulated world: a bottle in a power grasp stays put while the arm moves; the
// scripted person hands a bottle into the robot's open, extended, still hand and lets go once the
// robot holds it; the person takes objects back and away.
#include <gtest/gtest.h>

#include <cmath>

#include "domo/sim/robot_script.hpp"
#include "domo/sim/sim_robot.hpp"
#include "sim_test_util.hpp"

using namespace domo;
using namespace domo::sim;
using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMode;
using body::Joint;

using namespace domo::sim::test;

namespace {

void closeRightHand(JointArray<JointCommand>& c, double torque) {
  for (std::size_t k = 0; k < 3; ++k)
    c[body::handBegin(body::Side::right) + k] = JointCommand{1.4, 1.0, torque, JointMode::angle};
}

/// The power-grasp pose of a cylinder in the right hand: its axis along the palm's width.
Iso3 graspPose(const SimRobot& r, double radius) {
  const Iso3 palm = r.bodyPose("right_palm");
  Iso3 T = Iso3::Identity();
  T.linear() = palm.rotation() * Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  T.translation() = r.graspPoint(body::Side::right, radius);
  return T;
}

/// Robot script of the hand-over demonstration: extend the open right hand, wait for the object,
/// close with a grip torque and hold.
std::vector<RobotAction> extendAndGrasp() {
  std::vector<RobotAction> a(5);
  a[0].type = RobotAction::Type::posture;
  a[0].duration = 1.0;
  a[0].stiffness = 0.7;
  a[0].joints = {{"right_shoulder_pitch", 0.3}, {"right_elbow_pitch", 1.3}};
  a[1].type = RobotAction::Type::posture;
  a[1].duration = 1.5;
  a[1].stiffness = 0.7;
  a[1].joints = {{"right_shoulder_pitch", 0.9}, {"right_shoulder_roll", 0.1}, {"right_elbow_pitch", 0.9}};
  a[2].type = RobotAction::Type::wait_grasp;
  a[2].timeout = 8.0;
  a[3].type = RobotAction::Type::hand;
  a[3].grip = "close";
  a[3].torque = 0.3;
  a[4].type = RobotAction::Type::wait;
  a[4].duration = 30.0;
  return a;
}

/// The same extended open hand, which never grasps (the person's hand-over is left unanswered).
std::vector<RobotAction> extendAndNeverGrasp() {
  std::vector<RobotAction> a = extendAndGrasp();
  a.resize(3);
  a[2].type = RobotAction::Type::wait;
  a[2].duration = 30.0;
  return a;
}

void runScript(SimRobot& r, RobotScript& s, double seconds) {
  const int quanta = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < quanta; ++i) {
    s.update(r);
    r.run(0.01);
  }
}

}  // namespace

TEST(SimGrasp, PowerGraspHoldsABottleForFiveSecondsWhileTheArmMoves) {
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "diameter": 0.06, "length": 0.18, "mass": 0.3,
                 "position": [0.5, -0.3, 0.3]}]})");
  SimRobot r(s, physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  JointArray<JointCommand> c = hold(q, 0.8);
  // Put the bottle between thumb and fingers, held by a fixture while the hand closes.
  r.setObjectPose("bottle", graspPose(r, 0.03));
  r.fixObjectToPalm("bottle", body::Side::right, true);
  closeRightHand(c, 0.3);
  for (int i = 0; i < 100; ++i) {
    r.setCommands(c);
    r.run(0.01);
  }
  r.fixObjectToPalm("bottle", body::Side::right, false);
  for (int i = 0; i < 30; ++i) {
    r.setCommands(c);
    r.run(0.01);
  }
  ASSERT_TRUE(r.objectInHand("bottle", body::Side::right));
  const Iso3 rel0 = r.bodyPose("right_palm").inverse() * r.objectPose("bottle");
  const double z0 = r.objectPose("bottle").translation().z();
  double worst = 0.0, worst_angle = 0.0, moved = 0.0;
  const Vec3 start = r.bodyPose("right_palm").translation();
  for (int i = 0; i < 500; ++i) {  // 5 s of shoulder and elbow motion
    const double w = 2.0 * M_PI * 0.4 * 0.01 * i;
    c[0].angle = q[0] + 0.35 * std::sin(w);
    c[3].angle = q[3] + 0.3 * std::sin(1.3 * w);
    c[2].angle = 0.3 * std::sin(0.7 * w);
    r.setCommands(c);
    r.run(0.01);
    const Iso3 rel = r.bodyPose("right_palm").inverse() * r.objectPose("bottle");
    worst = std::max(worst, (rel.translation() - rel0.translation()).norm());
    worst_angle = std::max(worst_angle, Eigen::AngleAxisd(rel.rotation() * rel0.rotation().transpose()).angle());
    moved = std::max(moved, (r.bodyPose("right_palm").translation() - start).norm());
  }
  EXPECT_GT(moved, 0.15);        // the hand really moved
  EXPECT_LT(worst, 0.008);       // the bottle stayed put in the hand (measured about 2.5 mm)
  EXPECT_LT(worst_angle, 0.15);  // and did not turn in it
  EXPECT_TRUE(r.objectInHand("bottle", body::Side::right));
  EXPECT_GT(r.objectPose("bottle").translation().z(), z0 - 0.3);  // not dropped
  EXPECT_EQ(r.instabilityCount(), 0u);
}

TEST(SimGrasp, AnOpenHandLetsTheBottleFall) {
  // The counterpart: without closing the hand the same bottle falls once the fixture lets go.
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "position": [0.5, -0.3, 0.3]}]})");
  SimRobot r(s, physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  const JointArray<JointCommand> c = hold(q, 0.8);
  r.setObjectPose("bottle", graspPose(r, 0.03));
  const double z0 = r.objectPose("bottle").translation().z();
  for (int i = 0; i < 80; ++i) {
    r.setCommands(c);
    r.run(0.01);
  }
  EXPECT_LT(r.objectPose("bottle").translation().z(), z0 - 0.3);
  EXPECT_FALSE(r.objectInHand("bottle", body::Side::right));
}

TEST(SimPerson, WaitsUntilTheRobotHoldsTheObjectAndUntilItLetsGo) {
  // wait_held ends once a robot hand has held the bottle for 0.5 s, wait_released once no hand has
  // touched it for 0.5 s; a wait_held nobody answers fails at its timeout.
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "diameter": 0.06, "length": 0.18, "mass": 0.3,
                 "position": [0.5, -0.3, 0.3]}],
    "person": {"script": [{"action": "wait_held", "object": "bottle", "timeout": 20},
                          {"action": "wait_released", "object": "bottle", "timeout": 20},
                          {"action": "wait_held", "object": "bottle", "timeout": 1.5}]}})");
  SimRobot r(s, physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  JointArray<JointCommand> c = hold(q, 0.8);
  auto step = [&](int n) {
    for (int i = 0; i < n; ++i) {
      r.setCommands(c);
      r.run(0.01);
    }
  };
  step(100);  // the bottle falls past the open hand: not held
  EXPECT_EQ(r.person().finishedCount(), 0);
  EXPECT_EQ(r.person().currentAction(), "wait_held");
  r.setObjectPose("bottle", graspPose(r, 0.03));
  r.fixObjectToPalm("bottle", body::Side::right, true);
  closeRightHand(c, 0.3);
  step(30);
  r.fixObjectToPalm("bottle", body::Side::right, false);
  EXPECT_EQ(r.person().finishedCount(), 0);  // held for less than 0.5 s
  step(60);
  ASSERT_TRUE(r.objectInHand("bottle", body::Side::right));
  EXPECT_EQ(r.person().finishedCount(), 1);
  EXPECT_EQ(r.person().currentAction(), "wait_released");
  step(100);  // still held
  EXPECT_EQ(r.person().finishedCount(), 1);
  for (std::size_t k = 0; k < 3; ++k)
    c[body::handBegin(body::Side::right) + k] = JointCommand{0.0, 1.0, 0.0, JointMode::angle};
  step(150);  // the hand opens, the bottle falls
  EXPECT_FALSE(r.objectInHand("bottle", body::Side::right));
  EXPECT_EQ(r.person().finishedCount(), 2);
  EXPECT_EQ(r.person().failedCount(), 0);
  step(200);  // the last wait_held: nothing holds the bottle on the floor
  EXPECT_TRUE(r.person().idle());
  EXPECT_EQ(r.person().finishedCount(), 3);
  EXPECT_EQ(r.person().failedCount(), 1);
}

TEST(SimPerson, HandsABottleIntoTheOpenStillHandAndLetsGoOnceHeld) {
  const Scenario s = parseScenario(R"({"seed": 5, "table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "diameter": 0.06, "length": 0.18, "mass": 0.3, "held_by": "person_right"}],
    "person": {"position": [1.1, -0.15, 0], "script": [
      {"action": "hand_over", "object": "bottle", "hand": "right", "side": "right", "orientation_error_deg": 9, "timeout": 12}]}})");
  SimRobot r(s, physicsOnly());
  RobotScript script(r, extendAndGrasp());
  EXPECT_EQ(r.person().holding(0), "bottle");
  // The person does not move the bottle toward the hand while the robot's arm is still moving.
  runScript(r, script, 2.0);
  EXPECT_EQ(r.person().holding(0), "bottle");
  EXPECT_GT((r.objectPose("bottle").translation() - r.graspPoint(body::Side::right)).norm(), 0.15);
  // Within a few seconds the bottle is in the hand, the robot closes, the person lets go.
  double released_at = -1.0;
  for (int i = 0; i < 600 && released_at < 0; ++i) {
    runScript(r, script, 0.01);
    if (r.person().holding(0).empty()) released_at = r.time();
  }
  ASSERT_GT(released_at, 0.0) << "the person never let go (" << r.person().currentAction() << ")";
  EXPECT_TRUE(r.objectInHand("bottle", body::Side::right));
  // The robot holds it after the person let go: still in the hand 2 s later, near the grasp point.
  runScript(r, script, 2.0);
  EXPECT_TRUE(r.objectInHand("bottle", body::Side::right));
  EXPECT_LT((r.objectPose("bottle").translation() - r.graspPoint(body::Side::right)).norm(), 0.05);
  EXPECT_LT(r.objectVelocity("bottle").norm(), 0.05);
  runScript(r, script, 2.0);
  EXPECT_TRUE(r.person().idle());
  EXPECT_EQ(r.person().failedCount(), 0);
  EXPECT_EQ(script.timeouts(), 0);
  // The orientation error is the drawn one (N(0, 9°)): finite and within a few σ.
  EXPECT_LT(r.person().lastHandOverError(), 4 * 9.0 * M_PI / 180.0);
  // The press drawn for it is in the default 2-8 N (this scripted robot closes its hand as soon as
  // the bottle is between the fingers, before the press builds up).
  EXPECT_GE(r.person().lastPressPeak(), 2.0);
  EXPECT_LE(r.person().lastPressPeak(), 8.0);
}

TEST(SimPerson, HandOverPressesWithTheConfiguredForceAndPresentationError) {
  // A fixed press (6 N over 0.3 s) and an exact presentation error of 20°; the robot never grasps,
  // so the person presses again after each unanswered press and gives up at the timeout.
  const Scenario s = parseScenario(R"({"seed": 3, "table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "diameter": 0.06, "length": 0.18, "mass": 0.3, "held_by": "person_right"}],
    "person": {"position": [1.1, -0.15, 0], "script": [
      {"action": "hand_over", "object": "bottle", "presentation_error_deg": 20, "press_force": [6, 6],
       "press_time": [0.3, 0.3], "timeout": 9}]}})");
  SimRobot r(s, physicsOnly());
  RobotScript script(r, extendAndNeverGrasp());
  runScript(r, script, 9.5);
  // The person regulates the force the palm and fingers feel from the bottle: it reaches the peak
  // (within 10 %, the low-passed contact force) against an arm that yields several centimetres.
  EXPECT_DOUBLE_EQ(r.person().lastPressPeak(), 6.0);
  EXPECT_NEAR(r.person().lastPressApplied(), 6.0, 0.6);
  EXPECT_NEAR(r.person().lastHandOverError(), 20.0 * M_PI / 180.0, 1e-12);
  runScript(r, script, 3.0);
  EXPECT_EQ(r.person().holding(0), "bottle");
  EXPECT_EQ(r.person().failedCount(), 1);
}

TEST(SimPerson, PicksUpATurnedBoxAndHandsItOverFlatAgainstThePalm) {
  // A box picked up from the table sits in the person's hand at whatever roll it had (here turned by
  // 0.6 rad and 1.1 rad about its long axis). It is laid flat on the palm — one face against it, seated
  // by that face's half-extent — so the fingers close around it; a box presented on an edge or seated
  // by a round-object radius jams the palm and the fingers close in front of it.
  for (const double roll : {0.6, 1.1}) {
    const std::string js =
        R"({"seed": 4, "table": {"position": [0.75, 0.0, -0.15], "size": [0.5, 1.0]}, "shelf": {"enabled": false},
      "objects": [{"name": "box", "kind": "box", "size": [0.085, 0.06, 0.2], "mass": 0.2, "position": [0.72, 0.05, -0.11],
                   "rpy": [1.5708, 0, )" +
        std::to_string(roll) + R"(]}],
      "person": {"position": [1.1, -0.15, 0], "script": [
        {"action": "pick_up", "object": "box", "hand": "right"},
        {"action": "hand_over", "object": "box", "hand": "right", "side": "right", "orientation_error_deg": 0, "timeout": 15}]}})";
    SimRobot r(parseScenario(js), physicsOnly());
    RobotScript script(r, extendAndGrasp());
    double released_at = -1.0;
    for (int i = 0; i < 1400 && released_at < 0; ++i) {
      runScript(r, script, 0.01);
      if (r.time() > 1.0 && r.person().currentAction() == "hand_over" && r.person().holding(0).empty())
        released_at = r.time();
    }
    ASSERT_GT(released_at, 0.0) << "roll " << roll << ": the person never let go (" << r.person().currentAction()
                                << ")";
    runScript(r, script, 2.0);
    EXPECT_TRUE(r.objectInHand("box", body::Side::right)) << "roll " << roll;
    EXPECT_LT((r.objectPose("box").translation() - r.graspPoint(body::Side::right)).norm(), 0.06) << "roll " << roll;
    // One of the box's short axes is along the palm normal (a face lies on the palm).
    const Mat3 Rb = r.objectPose("box").rotation();
    const Vec3 normal = r.bodyPose("right_palm").rotation() * Vec3::UnitY();
    const double flat = std::max(std::abs(Rb.col(0).dot(normal)), std::abs(Rb.col(1).dot(normal)));
    EXPECT_GT(flat, std::cos(15.0 * M_PI / 180.0)) << "roll " << roll;
    EXPECT_EQ(r.person().failedCount(), 0) << "roll " << roll;
  }
}

TEST(SimPerson, HandOverPresentsTheObjectWithTheDrawnOrientationError) {
  // With a large error the presented bottle's axis is off the hand's grasp axis by the drawn angle.
  const Scenario s = parseScenario(R"({"seed": 9, "table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "held_by": "person_right"}],
    "person": {"position": [1.1, -0.15, 0], "script": [
      {"action": "hand_over", "object": "bottle", "orientation_error_deg": 25, "timeout": 12}]}})");
  SimRobot r(s, physicsOnly());
  RobotScript script(r, extendAndNeverGrasp());
  // Wait for the approach to start, then for the object to arrive (2 s: approach + insert).
  double approach_start = -1.0;
  for (int i = 0; i < 800 && approach_start < 0; ++i) {
    const Vec3 before = r.objectPose("bottle").translation();
    runScript(r, script, 0.01);
    if (r.time() > 3.0 && (r.objectPose("bottle").translation() - before).norm() > 1e-4) approach_start = r.time();
  }
  ASSERT_GT(approach_start, 0.0);
  runScript(r, script, 2.05);
  const double drawn = r.person().lastHandOverError();
  const Vec3 axis = r.objectPose("bottle").rotation() * Vec3::UnitZ();
  const Vec3 grasp_axis = r.bodyPose("right_palm").rotation() * Vec3::UnitX();
  const double actual = std::acos(std::min(1.0, std::abs(axis.dot(grasp_axis))));
  EXPECT_GT(drawn, 0.02);
  EXPECT_NEAR(actual, drawn, 0.06);
  // The robot never grasped: the person gives up at the timeout and keeps the bottle.
  runScript(r, script, 10.0);
  EXPECT_EQ(r.person().holding(0), "bottle");
  EXPECT_EQ(r.person().failedCount(), 1);
}
