// The shipped models of data/learning/ (written by domo_train_contact and domo_train_grasp_aperture
// on the simulated robot) checked on fresh simulated data that they were not trained on: g_a(Θ) on
// held-out cylinder diameters (§7.3: "within 10mm"), g_v(Kps) on new ramp moves (§7.2.1: a bound
// on the arm's own speed that falls with Kps as the arm's does), the force detector on new free
// reaching and on pushes (§7.2.2), GraspDetect on a real grasp and an empty closed hand.
#include <gtest/gtest.h>

#include <cmath>

#include "domo/body/arm_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"
#include "domo/learning/contact_detect.hpp"
#include "domo/learning/grasp_detect.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/contact_trials.hpp"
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

TEST(ShippedModels, MaxHandSpeedOfNewRampMovesIsBoundedByGvAndFallsWithStiffnessAsGvDoes) {
  // Fresh ramp-experiment moves (§7.2.1: targets 0.5 m apart, 3 s each) on four pairs of targets at
  // fixed stiffnesses; g_v was trained on the thesis's pair and on random reaches while Kps ramped.
  const body::RobotModel& model = body::RobotModel::loadDefault();
  const examples::ContactArm arm(model);
  const learning::ContactMotionDetector& gv = arm.motion;
  double vmax[2] = {0.0, 0.0};
  const double kps[2] = {0.1, 0.5};
  for (int k = 0; k < 2; ++k) {
    for (int pair = 0; pair < examples::kRampPairs; ++pair) {
      examples::RampMoveSpec spec;
      spec.kps = kps[k];
      spec.pair = pair;
      spec.params = examples::physicsOnlyParams();
      const examples::RampMoveRecord rec = examples::runRampMove(arm, spec);
      EXPECT_GT(rec.reach_ab, 0.45) << "pair " << pair << " Kps " << kps[k];  // the move was made
      vmax[k] = std::max({vmax[k], rec.vmax_ab, rec.vmax_ba});
    }
    // g_v bounds the arm's own speed (no motion signal from its own moves) and is not loose.
    EXPECT_LE(vmax[k], gv.expectedSpeed(kps[k]) + gv.params().threshold) << "Kps " << kps[k];
    EXPECT_GT(vmax[k], gv.expectedSpeed(kps[k]) - 0.2) << "Kps " << kps[k];
  }
  // The shape, which a constant g_v lacks: on the simulated arm the hand is faster at Kps 0.1 than at
  // 0.5 (Eq. 4.4's damping shrinks with Kps and the arm overshoots its rate-limited reference), and
  // g_v falls the same way (docs/experiments/contact_detect.md).
  EXPECT_GT(vmax[0] - vmax[1], 0.04);
  EXPECT_GT(gv.expectedSpeed(0.1) - gv.expectedSpeed(0.5), 0.04);
  EXPECT_LT(gv.expectedSpeed(0.1) - gv.expectedSpeed(0.5), 3.0 * (vmax[0] - vmax[1]));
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
