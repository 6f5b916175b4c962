// TipServo on real perception (thesis §9.2.2-9.2.3): x̂_t from TipEstimate on a rendered wiggle, the fresh
// detections from TipPerception and the tracked pixels from TipTracker on the rendered frames, against
// TipPose from the same x̂_t around Fig. 9-9's square. The true tip (the simulator's feature point through
// the true camera) scores the run only. (A file of its own: tip_skills_sim_test.cpp is at its size limit;
// the same binary, domo_test_tip_control_sim.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "support/tip_servo_trace.hpp"

using namespace domo;

namespace {

double meanSquareError(const std::vector<examples::TraceSample>& s) {
  double m = 0.0;
  for (const auto& x : s) m += x.square_error / static_cast<double>(s.size());
  return m;
}
/// The mean distance between the controlled tip's projection (the robot's model) and the true tip's pixel.
double meanControlledOffset(const std::vector<examples::TraceSample>& s, bool online_only) {
  double m = 0.0;
  int n = 0;
  for (const auto& x : s)
    if (!online_only || x.online) {
      m += (x.controlled_px - x.true_px).norm();
      ++n;
    }
  return n ? m / n : -1.0;
}

}  // namespace

TEST(TipSkillsSim, TipServoOnRenderedFramesClosesTheLoopButDoesNotBeatTipPose) {
  // The mixing spoon rigidly held, the realistic calibration error (seed 3), x̂_t from a rendered wiggle.
  examples::TipServoTraceSetup setup;
  setup.wiggle.calibration_seed = 3;
  setup.wiggle.wiggle.seed = 3;
  setup.verbose = std::getenv("TIP_DEBUG") != nullptr;
  examples::TipServoRig rig(setup);
  ASSERT_TRUE(rig.estimate());
  const double x_hat_error = (rig.rig().estimate->latest().tip_H.value - rig.rig().trueTipH()).norm();
  const examples::TraceResult pose = rig.tracePose();
  const examples::TraceResult servo = rig.traceServo();
  ASSERT_GT(pose.samples.size(), 400u);  // 16 s at 30 Hz
  ASSERT_GT(servo.samples.size(), 400u);
  EXPECT_TRUE(servo.in_hand);
  int online = 0;
  for (const auto& s : servo.samples) online += s.online;
  const double e_pose = meanSquareError(pose.samples), e_servo = meanSquareError(servo.samples);
  // What each controller believed against the truth: x̂_t's projection (TipPose) and y_t's (TipServo,
  // the frames it used y_t) against the true tip's pixel.
  const double off_pose = meanControlledOffset(pose.samples, false);
  const double off_servo = meanControlledOffset(servo.samples, true);
  std::printf(
      "x̂_t %.1f mm from the truth; TipPose %.1f px mean from the square, TipServo %.1f px; x̂_t's projection %.1f px "
      "from the true tip, y_t's %.1f px; y_t used in %d of %zu frames; tracker: %lld detections forwarded, %lld "
      "tracks started, %lld tracked pixels, %lld dropped for drifting; TipServo used %llu sightings, rejected %llu\n",
      1000 * x_hat_error, e_pose, e_servo, off_pose, off_servo, online, servo.samples.size(),
      (long long)servo.tracker.detections, (long long)servo.tracker.reinitialised, (long long)servo.tracker.tracked,
      (long long)servo.tracker.drifted, (unsigned long long)servo.status.sightings_used,
      (unsigned long long)servo.status.sightings_rejected);
  std::printf("gate: %d fresh detections, %d near the true tip, %d admitted, %d of them near the tip\n",
              servo.gate_detections, servo.gate_near_tip, servo.gate_admitted, servo.gate_admitted_near_tip);
  RecordProperty("tippose_mean_px", static_cast<int>(std::lround(e_pose)));
  RecordProperty("tipservo_mean_px", static_cast<int>(std::lround(e_servo)));

  // The perception is in the loop: detections reach TipServo through the tracker, its gate re-initialises
  // the tracker, tracked pixels follow, and TipServo controls y_t for most of the lap.
  EXPECT_GT(servo.tracker.detections, 500);    // 870
  EXPECT_GT(servo.tracker.reinitialised, 60);  // measured 118
  EXPECT_GT(servo.tracker.tracked, 250);       // 422
  EXPECT_EQ(servo.tracker.frame_not_kept, 0);
  EXPECT_GT(servo.status.sightings_used, 350u);                     // 539
  EXPECT_GT(online, static_cast<int>(0.7 * servo.samples.size()));  // 419 of 480
  // x̂_t's own error shows in TipPose's lap (measured: 13.0 px mean with x̂_t 34 mm off).
  EXPECT_GT(e_pose, 8.0);
  // TipServo does not beat TipPose here (measured: 14.0 px against 13.0 px), and why: y_t is no nearer the
  // true tip than x̂_t is (measured: y_t's projection 23.5 px from the true tip, x̂_t's 22.5 px). Few fresh
  // detections are the tip, and with x̂_t's image error about as large as the ~15 px within which Eq. 9.1's
  // tip term exceeds ε (3 σ_t), most of what the gate admits is not the tip; the tracker restarts
  // there and y_t inherits x̂_t's error (docs/tip.md "TipServo on rendered frames"). Measured on this seed:
  // 32 of 870 fresh detections within 10 px of the true tip; the gate admitted 118, 3 of them the tip.
  EXPECT_LT(servo.gate_near_tip, servo.gate_detections / 10);
  EXPECT_LT(servo.gate_admitted_near_tip, servo.gate_admitted / 4);
  EXPECT_GT(off_servo, 0.8 * off_pose);
  EXPECT_LT(e_servo, 1.2 * e_pose);  // nor much worse: the gate and the drift check keep the loop stable
}
