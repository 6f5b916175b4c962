// WristWiggle (thesis §9.5.3) and TipEstimate (§9.1.2-9.1.3) on the simulated Domo: rendered eye frames,
// the motion model's fastest point, configurations from the measured joints, the MLE (Ceres). The true
// tip (SimRobot::objectFeaturePoint in the true {H}) only scores the runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/tip_estimate.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/process.hpp"
#include "allocation_counter.hpp"
#include "support/tool_wiggle.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

/// The spoon across the palm 8 cm off its middle (the bowl's side out), the hand 0.33 m in front of the
/// right eye, the head fixating the middle of the tool.
examples::ToolWiggleSetup spoon(bool perfect_calibration) {
  examples::ToolWiggleSetup s;
  s.kind = "mixing_spoon";
  s.perfect_calibration = perfect_calibration;
  return s;
}

void report(const examples::ToolWiggleRig& rig, const char* what) {
  const ObjectTip& tip = rig.estimate->latest();
  const Vec3 truth = rig.trueTipH();
  std::printf(
      "%s: %s x_t (%.3f %.3f %.3f), true (%.3f %.3f %.3f), %.1f mm; %d of %d detections probable, "
      "%d within 10 px of the true tip\n",
      what, std::string(toString(tip.tip_H.status)).c_str(), tip.tip_H.value.x(), tip.tip_H.value.y(),
      tip.tip_H.value.z(), truth.x(), truth.y(), truth.z(), 1000 * (tip.tip_H.value - truth).norm(), tip.inliers,
      tip.detections, rig.detectionsNearTheTip(10.0));
}

TEST(TipEstimateSim, AWiggleOfTheMixingSpoonFindsItsTipFromRenderedFrames) {
  // Perfect camera calibration: the error left is the detector's and the estimator's (measured 10 mm).
  examples::ToolWiggleRig rig(spoon(true));
  const double wrist = rig.wiggleUntilEstimated(15.0);
  report(rig, "spoon_perfect_calibration");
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
  examples::ToolWiggleRig rig(spoon(false));
  rig.wiggleUntilEstimated(15.0);
  report(rig, "spoon_realistic_calibration");
  const ObjectTip& tip = rig.estimate->latest();
  ASSERT_TRUE(tip.tip_H.ok()) << toString(tip.tip_H.status);
  EXPECT_LT((tip.tip_H.value - rig.trueTipH()).norm(), 0.03);
}

TEST(TipEstimateSim, WristWiggleAndTipEstimateTicksDoNotAllocate) {
  examples::ToolWiggleRig rig(spoon(true));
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
