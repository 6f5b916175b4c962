// The shipped models of data/learning/ (written by domo_train_contact and domo_train_grasp_aperture
// on the simulated robot) checked on fresh simulated data that they were not trained on: g_a(Θ) on
// held-out cylinder diameters (§7.3: "within 10mm"), g_v(Kps) on new ramp moves (§7.2.1), the
// force detector on new free reaching and on pushes (§7.2.2), GraspDetect on a real grasp and an
// empty closed hand.
#include <gtest/gtest.h>

#include <cmath>

#include "domo/body/arm_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/grasp_setup.hpp"

using namespace domo;
using learning::ArmVec;
using learning::HandVec;

namespace {

constexpr body::Side kRight = body::Side::right;

ArmVec arm(const sim::SimRobot& r, int field) {
  ArmVec v;
  for (int i = 0; i < 6; ++i) {
    const auto& m = r.measurements()[std::size_t(i)];
    v[i] = field == 0 ? m.angle : field == 1 ? m.velocity : m.spring_torque;
  }
  return v;
}

HandVec hand(const sim::SimRobot& r, int field) {
  HandVec v;
  const std::size_t b = body::handBegin(kRight);
  for (int i = 0; i < 4; ++i) {
    const auto& m = r.measurements()[b + std::size_t(i)];
    v[i] = field == 0 ? m.angle : field == 1 ? m.velocity : m.spring_torque;
  }
  return v;
}

// The grasp rigs below are the trials domo_train_grasp_aperture learns from (examples::CylinderGrasp):
// a cylinder held in a force-controlled power grasp of the right hand (a fixture holds it while the
// fingers close), the arm at a seeded random posture.
constexpr const char* kRigScenario = "shipped_models_test";

}  // namespace

TEST(ShippedModels, GraspApertureIsWithinTenMillimetresOnHeldOutCylinders) {
  const learning::GraspAperture ga = learning::GraspAperture::loadDefault();
  Rng rng(424242);                   // not the training seed
  for (double d : {0.033, 0.066}) {  // neither is a training cylinder (25, 37.5, 50, 62.5, 75 mm)
    examples::CylinderGrasp rig(d, kRigScenario, rng);
    rig.hold();
    rig.run(1.0);
    rig.robot.fixObjectToPalm("cylinder", kRight, false);
    rig.run(0.5);
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (int i = 0; i < 200; ++i) {  // 2 s of gentle pushes on the object
      if (i % 40 == 0) {
        rig.robot.clearExternalForces();
        rig.robot.applyExternalForce("cylinder", Vec3(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1)),
                                     rig.robot.objectPose("cylinder").translation());
      }
      rig.run(0.01);
      if (i % 10 == 0 && rig.robot.objectInHand("cylinder", kRight, 3)) {
        double a = 0.0;
        ASSERT_EQ(ga.estimate(hand(rig.robot, 0), a), Status::ok);
        sum += a;
        worst = std::max(worst, std::abs(a - d));
        ++n;
      }
    }
    ASSERT_GT(n, 10) << "the cylinder of " << d << " m was not held";
    EXPECT_LT(worst, 0.010) << "diameter " << d;         // §7.3: within 10 mm
    EXPECT_NEAR(sum / n, d, 0.005) << "diameter " << d;  // and close on average
  }
}

TEST(ShippedModels, GraspDetectSignalsAHeldCylinderAndNotAnEmptyHand) {
  learning::GraspDetect detect = learning::GraspDetect::loadDefault();
  Rng rng(7);
  {
    examples::CylinderGrasp rig(0.06, kRigScenario, rng);
    rig.hold();
    rig.run(1.0);
    rig.robot.fixObjectToPalm("cylinder", kRight, false);
    Stamped<learning::GraspState> s;
    for (int i = 0; i < 80; ++i) {
      rig.run(0.01);
      s = detect.update(hand(rig.robot, 0), hand(rig.robot, 1), hand(rig.robot, 2), rig.robot.time());
    }
    EXPECT_TRUE(rig.robot.objectInHand("cylinder", kRight));
    EXPECT_TRUE(s.value.grasped) << "torque " << s.value.net_torque << " speed " << s.value.net_speed << " aperture "
                                 << s.value.aperture;
    EXPECT_NEAR(s.value.aperture, 0.06, 0.01);
  }
  detect.reset();
  {
    examples::CylinderGrasp rig(0.06, kRigScenario, rng);  // the same grasp closing on nothing
    Stamped<learning::GraspState> s;
    int signalled = 0;
    for (int i = 0; i < 150; ++i) {
      rig.run(0.01);
      s = detect.update(hand(rig.robot, 0), hand(rig.robot, 1), hand(rig.robot, 2), rig.robot.time());
      signalled += s.value.grasped;
    }
    EXPECT_EQ(signalled, 0);
    EXPECT_FALSE(s.value.wrapped) << "aperture " << s.value.aperture;
  }
}

TEST(ShippedModels, MaxHandSpeedOfNewRampMovesIsNearTheLearnedBound) {
  const learning::ContactMotionDetector gv = learning::ContactMotionDetector::loadDefault();
  const body::RobotModel& model = body::RobotModel::loadDefault();
  const body::ArmModel armModel(model, kRight);
  sim::SimRobot r(sim::emptyScenario(), examples::physicsOnlyParams());
  // Two postures ~0.5 m apart at the hand (the ramp experiment's targets, from the swivel IK).
  ArmVec qa, qb;
  qa << 0.419, 0.726, 0.238, 1.071, 0.0, 0.0;
  qb << 0.790, -0.180, 1.135, 0.912, 0.0, 0.0;
  EXPECT_NEAR((armModel.handPose(qa).translation() - armModel.handPose(qb).translation()).norm(), 0.5, 0.02);
  actuation::JointArray<double> start{};
  for (int i = 0; i < 6; ++i) start[std::size_t(i)] = qa[i];
  r.setPosture(start);
  for (double kps : {0.9, 0.4}) {
    for (int move = 0; move < 2; ++move) {
      const ArmVec& q = move % 2 == 0 ? qb : qa;
      double vmax = 0.0;
      for (int i = 0; i < 300; ++i) {
        actuation::JointArray<actuation::JointCommand> c{};
        for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {0.0, 1.0, 0.0, actuation::JointMode::angle};
        for (int j = 0; j < 6; ++j) c[std::size_t(j)] = {q[j], kps, 0.0, actuation::JointMode::angle};
        r.setCommands(c);
        r.run(0.01);
        vmax = std::max(vmax, learning::handSpeed(armModel, arm(r, 0), arm(r, 1)));
      }
      EXPECT_NEAR(vmax, gv.expectedSpeed(kps), 0.12) << "Kps " << kps << " move " << move;
    }
  }
}

TEST(ShippedModels, ForceDetectorIsQuietWhileReachingFreelyAndFeelsAPush) {
  const body::RobotModel& model = body::RobotModel::loadDefault();
  const body::ArmModel armModel(model, kRight);
  learning::ContactForceDetector detect(
      armModel, learning::ContactForceModel::load(dataPath(learning::ContactForceModel::defaultFile())));
  sim::SimRobot r(sim::emptyScenario(), examples::physicsOnlyParams());
  ArmVec targets[3];
  targets[0] << 0.6, 0.2, 0.1, 1.0, 0.2, 0.0;
  targets[1] << 1.0, 0.4, -0.2, 0.7, -0.3, 0.2;
  targets[2] << 0.4, 0.1, 0.3, 1.3, 0.0, -0.2;
  int false_alarms = 0;
  for (int i = 0; i < 600; ++i) {  // three free reaches of 2 s at Kps 0.7
    actuation::JointArray<actuation::JointCommand> c{};
    for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {0.0, 1.0, 0.0, actuation::JointMode::angle};
    for (int j = 0; j < 6; ++j) c[std::size_t(j)] = {targets[i / 200][j], 0.7, 0.0, actuation::JointMode::angle};
    r.setCommands(c);
    r.run(0.01);
    const learning::ContactForceResult res = detect.update(arm(r, 0), arm(r, 1), arm(r, 2), r.time());
    if (i > 50) false_alarms += res.contact;
  }
  EXPECT_EQ(false_alarms, 0);
  // Held still, a 12 N push on the forearm is felt within 0.2 s.
  const Iso3 forearm = r.bodyPose("right_forearm");
  r.applyExternalForce("right_forearm", Vec3(0.0, 0.0, -12.0), forearm * Vec3(0, 0, -0.15));
  int first = -1;
  for (int i = 0; i < 50 && first < 0; ++i) {
    actuation::JointArray<actuation::JointCommand> c{};
    for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = {0.0, 1.0, 0.0, actuation::JointMode::angle};
    for (int j = 0; j < 6; ++j) c[std::size_t(j)] = {targets[2][j], 0.7, 0.0, actuation::JointMode::angle};
    r.setCommands(c);
    r.run(0.01);
    if (detect.update(arm(r, 0), arm(r, 1), arm(r, 2), r.time()).contact) first = i;
  }
  EXPECT_GE(first, 0) << "the push was not felt";
  EXPECT_LT(first, 20);
}
