// The world and the person's other behaviours: objects rest on the table, the shelf moves with its
// fiducials, the person speaks (text always, audio with espeak-ng), walks, pushes and grabs the
// arm, pulls an object, takes an object away and takes one back when the robot offers it.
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

/// A robot holding `object` (a bottle) in a power grasp of the right hand at the reach posture.
void graspInRightHand(SimRobot& r, const std::string& object, JointArray<JointCommand>& c) {
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  c = hold(q, 0.8);
  const Iso3 palm = r.bodyPose("right_palm");
  Iso3 T = Iso3::Identity();
  T.linear() = palm.rotation() * Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  T.translation() = r.graspPoint(body::Side::right, 0.03);
  r.setObjectPose(object, T);
  r.fixObjectToPalm(object, body::Side::right, true);
  for (std::size_t k = 0; k < 3; ++k)
    c[body::handBegin(body::Side::right) + k] = JointCommand{1.4, 1.0, 0.3, JointMode::angle};
  runWith(r, c, 1.0);
  r.fixObjectToPalm(object, body::Side::right, false);
  runWith(r, c, 0.3);
}

}  // namespace

TEST(SimWorld, EveryObjectKindRestsOnTheTable) {
  // The objects of the thesis, dropped 5 mm above the table: they settle and stay.
  std::string objects;
  const char* kinds[] = {"bottle",      "paper_cup",   "bowl",         "mug",  "jar", "mixing_spoon",
                         "small_spoon", "paint_brush", "paint_roller", "hose", "box", "cracker_box"};
  for (int i = 0; i < 12; ++i) {
    const ObjectSpec d = objectDefaults(*objectKindFromString(kinds[i]));
    const bool lying = std::string(kinds[i]).find("spoon") != std::string::npos ||
                       std::string(kinds[i]).find("paint") == 0 || std::string(kinds[i]) == "hose";
    const double half = d.kind == ObjectKind::box || d.kind == ObjectKind::cracker_box ? 0.5 * d.size.z()
                        : lying ? 0.5 * std::max(d.diameter, 0.05)
                                : 0.5 * d.length;
    const double x = 0.6 + 0.18 * (i % 3), y = -0.55 + 0.33 * (i / 3);
    objects += std::string(i ? "," : "") + "{\"name\":\"o" + std::to_string(i) + "\",\"kind\":\"" + kinds[i] +
               "\",\"position\":[" + std::to_string(x) + "," + std::to_string(y) + "," +
               std::to_string(-0.15 + half + 0.005) + "]" + (lying ? ",\"rpy\":[1.5708,0,0]" : "") + "}";
  }
  const Scenario s = parseScenario(
      "{\"table\": {\"position\": [0.78, 0, -0.15], \"size\": [0.7, 1.4]}, \"shelf\": "
      "{\"enabled\": false}, \"objects\": [" +
      objects + "]}");
  SimRobot r(s, physicsOnly());
  r.run(1.5);
  for (int i = 0; i < 12; ++i) {
    const std::string n = "o" + std::to_string(i);
    const Vec3 p = r.objectPose(n).translation();
    EXPECT_GT(p.z(), -0.15) << kinds[i] << " fell through or off the table";
    EXPECT_LT(p.z(), 0.2) << kinds[i];
    EXPECT_LT(r.objectVelocity(n).norm(), 0.02) << kinds[i] << " is still moving";
  }
  EXPECT_EQ(r.instabilityCount(), 0u);
}

TEST(SimWorld, ContainersHaveARealOpening) {
  // A small ball dropped into the cup's opening stays inside it (below the rim, within the wall).
  const Scenario s = parseScenario(R"({"shelf": {"enabled": false},
    "objects": [{"name": "cup", "kind": "jar", "position": [0.7, 0, -0.085]},
                {"name": "ball", "kind": "box", "size": [0.02, 0.02, 0.02], "mass": 0.02, "position": [0.7, 0, 0.05]}]})");
  SimRobot r(s, physicsOnly());
  r.run(1.0);
  const Vec3 cup = r.objectPose("cup").translation();
  const Vec3 ball = r.objectPose("ball").translation();
  EXPECT_LT(ball.z(), cup.z());                                        // fell in, below the centre of the jar
  EXPECT_LT((ball - cup).head<2>().norm(), 0.045);                     // inside the wall (radius 45 mm)
  EXPECT_NEAR(r.objectFeaturePoint("cup").z() - cup.z(), 0.06, 1e-9);  // the opening is at the top
}

TEST(SimWorld, TheHoseBendsByItsBendAngle) {
  // The hose (2 x 150 mm): its tip is the far end of the second segment, which leaves the first at z = +75 mm
  // of the object frame, turned by `bend` toward +x. Straight: 225 mm up the axis; 60°: 75 mm + 150 mm ×
  // (sin 60°, 0, cos 60°) = (129.9, 0, 150.0) mm.
  const Scenario s = parseScenario(R"({"shelf": {"enabled": false}, "table": {"enabled": false},
    "objects": [{"name": "bent", "kind": "hose", "position": [0.7, 0.3, 0.5]},
                {"name": "straight", "kind": "hose", "bend": 0, "position": [0.7, -0.3, 0.5]}]})");
  EXPECT_DOUBLE_EQ(s.objects[0].bend, 60.0);
  EXPECT_DOUBLE_EQ(s.objects[1].bend, 0.0);
  SimRobot r(s, physicsOnly());
  const Vec3 bent = r.objectPose("bent").inverse() * r.objectFeaturePoint("bent");
  const Vec3 straight = r.objectPose("straight").inverse() * r.objectFeaturePoint("straight");
  EXPECT_NEAR(bent.x(), 0.15 * std::sin(M_PI / 3), 1e-9);
  EXPECT_NEAR(bent.y(), 0.0, 1e-9);
  EXPECT_NEAR(bent.z(), 0.075 + 0.15 * 0.5, 1e-9);
  EXPECT_NEAR(straight.x(), 0.0, 1e-9);
  EXPECT_NEAR(straight.z(), 0.225, 1e-9);
}

TEST(SimWorld, ShelfMovesDuringARunWithItsFiducials) {
  const Scenario s = parseScenario(R"({"shelf": {"position": [0.55, 0.5, 0.05], "yaw": 0.0, "fiducial_spacing": 0.3,
      "moves": [{"time": 0.2, "position": [0.65, 0.4, 0.1], "duration": 0.5}]}})");
  SimRobot r(s, physicsOnly());
  r.run(0.05);
  const auto f0 = r.fiducialPositions();
  EXPECT_NEAR((f0[0] - f0[1]).norm(), 0.3, 1e-9);  // on the leading edge, 0.3 m apart
  EXPECT_NEAR(0.5 * (f0[0] + f0[1]).y(), 0.5, 1e-9);
  r.run(1.0);
  const auto f1 = r.fiducialPositions();
  EXPECT_NEAR(0.5 * (f1[0] + f1[1]).x() - 0.5 * (f0[0] + f0[1]).x(), 0.1, 1e-6);
  EXPECT_NEAR(0.5 * (f1[0] + f1[1]).z() - 0.5 * (f0[0] + f0[1]).z(), 0.05, 1e-6);
  r.moveShelf(Vec3(0.5, 0.6, 0.0), 0.2);
  r.run(0.5);
  const auto f2 = r.fiducialPositions();
  EXPECT_NEAR(0.5 * (f2[0] + f2[1]).y(), 0.6, 1e-6);
}

TEST(SimPerson, SpeaksOnTheTextChannelAndIntoTheMicrophone) {
  const Scenario s = parseScenario(R"({"person": {"script": [{"action": "say", "text": "domo take", "at": 0.3}]}})");
  SimParams p = physicsOnly();
  p.speech_audio = true;
  SimRobot r(s, p);
  r.run(0.2);
  EXPECT_TRUE(r.takeUtterances().empty());
  robot::AudioChunk chunk;
  double quiet = 0.0, loud = 0.0;
  std::size_t quiet_n = 0, loud_n = 0;
  auto drain = [&](double& acc, std::size_t& n) {
    while (r.readAudio(chunk) == Status::ok && chunk.count > 0) {
      for (std::size_t i = 0; i < chunk.count; ++i) acc += double(chunk.samples[i]) * chunk.samples[i];
      n += chunk.count;
    }
  };
  drain(quiet, quiet_n);
  r.run(1.0);
  const std::vector<HeardSpeech> heard = r.takeUtterances();
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(heard[0].text, "domo take");
  EXPECT_NEAR(heard[0].time, 0.3, 1e-9);
  EXPECT_TRUE(r.takeUtterances().empty());  // reported once
  if (!r.speechAudioEnabled()) GTEST_SKIP() << "built without espeak-ng (DOMO_WITH_SPEECH off)";
  drain(loud, loud_n);
  ASSERT_GT(quiet_n, 3000u);  // 0.2 s at 16 kHz of the noise floor
  ASSERT_GT(loud_n, 15000u);  // 1 s with the utterance in it
  const double rms_quiet = std::sqrt(quiet / quiet_n), rms_loud = std::sqrt(loud / loud_n);
  EXPECT_GT(rms_quiet, 10.0);  // dithered: never digital silence (docs/sim.md, "Measured settings")
  EXPECT_GT(rms_loud, 5.0 * rms_quiet);
}

TEST(SimPerson, WalksAndKeepsFacingTheRobot) {
  const Scenario s = parseScenario(R"({"seed": 3, "person": {"position": [1.2, 0.0, 0], "script": [
      {"action": "move_to", "position": [1.0, 0.5, 0], "duration": 1.0},
      {"action": "wait", "duration": 0.2},
      {"action": "wander", "area_min": [0.9, -0.6, 0], "area_max": [1.5, 0.6, 0], "duration": 2.0}]}})");
  SimRobot r(s, physicsOnly());
  r.run(1.05);
  EXPECT_NEAR(r.person().feetPosition().x(), 1.0, 1e-6);
  EXPECT_NEAR(r.person().feetPosition().y(), 0.5, 1e-6);
  const Vec3 to_robot = -r.person().feetPosition().normalized();
  EXPECT_GT(r.person().faceNormal().dot(Vec3(to_robot.x(), to_robot.y(), 0).normalized()), 0.99);
  const Vec3 before = r.person().feetPosition();
  r.run(2.3);
  EXPECT_GT((r.person().feetPosition() - before).norm(), 0.05);
  EXPECT_TRUE(r.person().idle());
  EXPECT_EQ(r.person().finishedCount(), 3);
}

TEST(SimPerson, PushesTheArmOfACompliantRobot) {
  const Scenario s = parseScenario(R"({"person": {"position": [1.0, -0.2, 0], "script": [
      {"action": "push_arm", "side": "right", "force": 8, "duration": 1.0}]}})");
  SimRobot r(s, physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  const JointArray<JointCommand> c = hold(q, 0.15);  // low stiffness: the arm yields (§7.1)
  runWith(r, c, 0.8);                                // the person's hand reaches the forearm
  const Vec3 start = r.bodyPose("right_forearm").translation();
  double most = 0.0;
  for (int i = 0; i < 100; ++i) {
    runWith(r, c, 0.01);
    const Vec3 d = r.bodyPose("right_forearm").translation() - start;
    most = std::max(most, -d.x());  // pushed away from the person (−x)
  }
  EXPECT_GT(most, 0.02);
  runWith(r, c, 4.0);  // released: the compliant arm swings back to its commanded posture
  EXPECT_NEAR(r.measurements()[0].angle, q[0], 0.08);
}

TEST(SimPerson, GrabsTheArmAndHoldsItWhereItWas) {
  auto wristTravel = [](bool grab) {
    const std::string script =
        grab ? R"([{"action": "grab_arm", "side": "right", "stiffness": 800, "duration": 3.0}])" : "[]";
    const Scenario s = parseScenario("{\"person\": {\"position\": [1.0, -0.2, 0], \"script\": " + script + "}}");
    SimRobot r(s, physicsOnly());
    const JointArray<double> q = reachPosture();
    r.setPosture(q);
    JointArray<JointCommand> c = hold(q, 0.3);
    runWith(r, c, 1.0);  // grabbed by now
    const Vec3 start = r.bodyPose("right_palm").translation();
    c[0].angle = q[0] + 0.5;  // the robot tries to raise the arm
    runWith(r, c, 1.5);
    return (r.bodyPose("right_palm").translation() - start).norm();
  };
  const double free = wristTravel(false), grabbed = wristTravel(true);
  EXPECT_GT(free, 0.15);
  EXPECT_LT(grabbed, 0.5 * free);
}

TEST(SimPerson, PullsAnObjectTowardThemselves) {
  const Scenario s = parseScenario(R"({"shelf": {"enabled": false},
    "objects": [{"name": "box", "kind": "box", "position": [0.75, 0, -0.07]}],
    "person": {"position": [1.3, 0, 0], "script": [{"action": "pull_object", "object": "box", "force": 6, "duration": 1.0}]}})");
  SimRobot r(s, physicsOnly());
  r.run(0.3);
  const Vec3 start = r.objectPose("box").translation();
  r.run(2.5);
  EXPECT_GT(r.objectPose("box").translation().x() - start.x(), 0.05);
}

TEST(SimPerson, DisplacesAnObjectByTheGivenDistanceThenLetsGo) {
  // A free box on a table: the grip moves 0.1 m toward the person and holds (the table's friction
  // resists 3 N, the 1000 N/m grip lags it by a few millimetres), then lets go and the box stays.
  const Scenario s = parseScenario(R"({"shelf": {"enabled": false},
    "objects": [{"name": "box", "kind": "box", "position": [0.75, 0, -0.07]}],
    "person": {"position": [1.3, 0, 0], "script": [{"action": "displace_object", "object": "box", "distance": 0.1,
                                                   "stiffness": 1000, "duration": 1.5}]}})");
  SimRobot r(s, physicsOnly());
  r.run(0.3);
  const Vec3 start = r.objectPose("box").translation();
  r.run(0.5 + 1.5);  // the reach (0.8 s from the start) and the displacement (1 s)
  const double moved = r.objectPose("box").translation().x() - start.x();
  EXPECT_GT(moved, 0.09);
  EXPECT_LT(moved, 0.105);
  r.run(2.0);  // let go (0.5 s) and retract
  EXPECT_NEAR(r.objectPose("box").translation().x() - start.x(), moved, 0.01);
  EXPECT_EQ(r.person().finishedCount(), 1);
}

TEST(SimPerson, TakesAnObjectAwayMidTask) {
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "position": [0.5, -0.3, 0.3]}],
    "person": {"position": [1.0, -0.25, 0], "script": [{"action": "take_away", "object": "bottle", "hand": "right", "at": 1.5}]}})");
  SimRobot r(s, physicsOnly());
  JointArray<JointCommand> c;
  graspInRightHand(r, "bottle", c);
  ASSERT_TRUE(r.objectInHand("bottle", body::Side::right));
  runWith(r, c, 3.0);  // the robot keeps gripping; the person takes it anyway
  EXPECT_EQ(r.person().holding(0), "bottle");
  EXPECT_FALSE(r.objectInHand("bottle", body::Side::right, 1));
  EXPECT_GT((r.objectPose("bottle").translation() - r.graspPoint(body::Side::right)).norm(), 0.15);
}

TEST(SimPerson, TakesAnObjectBackWhenTheRobotOffersIt) {
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "objects": [{"name": "bottle", "kind": "bottle", "position": [0.5, -0.3, 0.3]}],
    "person": {"position": [1.0, -0.25, 0], "script": [{"action": "take_back", "object": "bottle", "hand": "right", "timeout": 10}]}})");
  SimRobot r(s, physicsOnly());
  JointArray<JointCommand> c;
  graspInRightHand(r, "bottle", c);
  // The robot holds its hand out still; the person reaches, takes hold and pulls (tugs of the drawn
  // peak force, 3-8 N by default) while the robot holds on; then the robot releases.
  double pulling_at = -1.0;
  for (int i = 0; i < 400 && pulling_at < 0; ++i) {
    runWith(r, c, 0.01);
    if (r.person().lastPressApplied() > 0.9 * r.person().lastPressPeak() && r.person().lastPressPeak() > 0.0)
      pulling_at = r.time();
  }
  ASSERT_GT(pulling_at, 0.0);
  EXPECT_GE(r.person().lastPressPeak(), 3.0);
  EXPECT_LE(r.person().lastPressPeak(), 8.0);
  EXPECT_TRUE(r.person().holding(0).empty());  // pulling, not yet holding
  EXPECT_TRUE(r.objectInHand("bottle", body::Side::right));
  for (std::size_t k = 0; k < 3; ++k)
    c[body::handBegin(body::Side::right) + k] = JointCommand{0.0, 1.0, 0.0, JointMode::angle};
  runWith(r, c, 2.5);
  EXPECT_EQ(r.person().holding(0), "bottle");
  EXPECT_GT((r.objectPose("bottle").translation() - r.graspPoint(body::Side::right)).norm(), 0.15);
  EXPECT_EQ(r.person().failedCount(), 0);
}
