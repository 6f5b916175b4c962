// WristWiggle (thesis §9.5.3) and TipEstimate (§9.1.2-9.1.3) on the simulated Domo: rendered eye frames,
// the motion model's fastest point, configurations from the measured joints, the MLE (Ceres). The true
// tip (SimRobot::objectFeaturePoint in the true {H}) only scores the runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/tip_estimate.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/process.hpp"
#include "allocation_counter.hpp"
#include "tool_in_hand_fixture.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

sim::SimParams eyes320(bool perfect_calibration) {
  sim::SimParams p;
  if (!perfect_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}

struct WiggleRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<TipRequest> requests;
  LatestValue<ObjectTip> results;
  WristWiggle* wiggle = nullptr;
  TipEstimate* estimate = nullptr;
  skills::test::WiggleFixture* fixture = nullptr;
  std::unique_ptr<TipPerception> perception;
  std::map<std::int64_t, Vec2> true_px;  // the true tip's pixel per frame index (scoring only)

  /// The spoon across the palm 8 cm off its middle (the bowl's side out), the hand 0.33 m in front of
  /// the right eye, the head fixating the middle of the tool.
  WiggleRig(const std::string& kind, bool perfect_calibration, double gaze_offset = 0.12)
      : robot(skills::test::toolScenario(kind), eyes320(perfect_calibration)) {
    const actuation::JointArray<double> q =
        skills::test::presentationPosture(kit, Vec3(0.40, -0.05, 0.35), Vec2(1.5, 0.4), Vec3(0.0, gaze_offset, 0.0));
    skills::test::fixtureToolInRightHand(robot, q, 0.006, Mat3::Identity(), 0.08);
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    const BodyModules body = BodyModules::declare(*process, *bridge, kit);
    const ArmPrimitives right = ArmPrimitives::declare(*process, body, body::Side::right);
    WristWiggleParams w;
    w.camera = robot.eyeIntrinsics();
    wiggle = &process->add<WristWiggle>(body, body::Side::right, w);
    estimate = &process->add<TipEstimate>(body::Side::right, wiggle->wiggleStatus(), requests, results);
    fixture =
        &process->add<skills::test::WiggleFixture>(*bridge, *wiggle, right.power_grasp, skills::test::holdHead(q));
    perception = std::make_unique<TipPerception>(robot, robot.robotModel(), body::Side::right, requests, results);
    process->start();
  }

  /// The true tip in the true {H}.
  Vec3 trueTipH() const {
    return robot.handPose(body::Side::right).inverse(Eigen::Isometry) * robot.objectFeaturePoint("tool");
  }

  void cycle() {
    process->runCycles(1);
    perception->poll();
    const std::int64_t fi = robot.latestFrameIndex(robot::Eye::right);
    if (!true_px.count(fi)) {
      const vision::PinholeCamera cam(robot.trueEyeIntrinsics(robot::Eye::right));
      const Vec3 tip_C =
          robot.cameraPose(robot::Eye::right).inverse(Eigen::Isometry) * robot.objectFeaturePoint("tool");
      if (const auto k = cam.project(tip_C)) true_px[fi] = *k;
    }
  }

  /// Detections within `radius` px of the true tip's projection.
  int detectionsNearTheTip(double radius) const {
    int n = 0;
    for (const TipDetectionRecord& d : perception->detections()) {
      const auto it = true_px.find(d.frame);
      if (it != true_px.end() && (d.observation.pixel - it->second).norm() < radius) ++n;
    }
    return n;
  }

  /// Wiggles until TipEstimate publishes (at most `seconds`); returns the largest displacement of the
  /// wrist from where it was when the wiggle began (m).
  double wiggleUntilEstimated(double seconds) {
    for (int i = 0; i < 30; ++i) cycle();
    const Vec3 wrist0 = robot.bodyPose("right_wrist_roll_link").translation();
    double worst = 0.0;
    fixture->wiggle = true;
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)) && estimate->latest().sequence == 0; ++i) {
      cycle();
      worst = std::max(worst, (robot.bodyPose("right_wrist_roll_link").translation() - wrist0).norm());
    }
    fixture->wiggle = false;
    return worst;
  }

  void report(const char* what) const {
    const ObjectTip& tip = estimate->latest();
    const Vec3 truth = trueTipH();
    std::printf(
        "%s: %s x_t (%.3f %.3f %.3f), true (%.3f %.3f %.3f), %.1f mm; %d of %d detections probable, "
        "%d within 10 px of the true tip\n",
        what, std::string(toString(tip.tip_H.status)).c_str(), tip.tip_H.value.x(), tip.tip_H.value.y(),
        tip.tip_H.value.z(), truth.x(), truth.y(), truth.z(), 1000 * (tip.tip_H.value - truth).norm(), tip.inliers,
        tip.detections, detectionsNearTheTip(10.0));
    if (const char* dir = std::getenv("DOMO_TIP_IMAGES")) {  // a picture like the thesis's Fig. 9-4
      cv::Mat img = perception->frame().image.clone();
      for (const TipDetectionRecord& d : perception->detections())
        cv::circle(img, cv::Point2d(d.observation.pixel.x(), d.observation.pixel.y()), 1, cv::Scalar(0, 255, 0), -1);
      const vision::PinholeCamera cam(robot.eyeIntrinsics());
      if (const auto k = cam.project(perception->detections().back().observation.T_C_H * tip.tip_H.value))
        cv::drawMarker(img, cv::Point2d(k->x(), k->y()), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 12, 2);
      cv::imwrite(std::string(dir) + "/" + what + ".png", img);
    }
  }
};

TEST(TipEstimateSim, AWiggleOfTheMixingSpoonFindsItsTipFromRenderedFrames) {
  // Perfect camera calibration: the error left is the detector's and the estimator's (measured 10 mm).
  WiggleRig rig("mixing_spoon", true);
  const double wrist = rig.wiggleUntilEstimated(15.0);
  rig.report("spoon_perfect_calibration");
  const ObjectTip& tip = rig.estimate->latest();
  ASSERT_EQ(tip.sequence, 1u) << "no estimate within 15 s";
  EXPECT_TRUE(rig.robot.objectInHand("tool", body::Side::right));
  ASSERT_TRUE(tip.tip_H.ok()) << toString(tip.tip_H.status);
  EXPECT_EQ(tip.detections, 300);
  EXPECT_LT((tip.tip_H.value - rig.trueTipH()).norm(), 0.02);
  // WristWiggle moves the wrist only: the wrist centre stays within 1 cm (measured 4.8 mm).
  EXPECT_LT(wrist, 0.01);
}

TEST(TipEstimateSim, WithTheRealisticCalibrationErrorTheSpoonTipIsWithinThreeCentimetres) {
  // The hand-calibrated head and eyes (1° per head joint, 5 mm / 1° per eye mount, 2 % focal length):
  // the 13-DOF chain from hand to eye turns them into a 3D error (the thesis: 15-50 mm, §9.1.4;
  // measured here 22 mm).
  WiggleRig rig("mixing_spoon", false);
  rig.wiggleUntilEstimated(15.0);
  rig.report("spoon_realistic_calibration");
  const ObjectTip& tip = rig.estimate->latest();
  ASSERT_TRUE(tip.tip_H.ok()) << toString(tip.tip_H.status);
  EXPECT_LT((tip.tip_H.value - rig.trueTipH()).norm(), 0.03);
}

TEST(TipEstimateSim, WristWiggleAndTipEstimateTicksDoNotAllocate) {
  WiggleRig rig("mixing_spoon", true);
  rig.fixture->wiggle = true;
  std::size_t allocations = 0;
  for (int i = 0; i < 200; ++i) {
    domo::test::AllocationCounter count;
    rig.process->runCycles(1);
    if (i > 10) allocations += count.allocations();
    rig.perception->poll();  // outside the tick: allowed to allocate
  }
  EXPECT_GT(rig.wiggle->status().value().activations, 0u);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}

}  // namespace
