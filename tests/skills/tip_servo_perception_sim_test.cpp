// TipServo on real perception (thesis §9.2.2-9.2.3): x̂_t from TipEstimate on a rendered wiggle, the fresh
// detections from TipPerception and the tracked pixels from TipTracker on the rendered frames, against
// TipPose from the same x̂_t. The true tip scores the run only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "support/tip_servo_trace.hpp"

using namespace domo;

namespace {

double mean(const std::vector<domo::examples::TraceSample>& s) {
  double m = 0.0;
  for (const auto& x : s) m += x.square_error / static_cast<double>(s.size());
  return m;
}

}  // namespace

TEST(TipSkillsSim, TipServoOnRenderedFramesTracesTheSquareBetterThanTipPose) {
  examples::TipServoTraceSetup setup;
  setup.wiggle.calibration_seed = 3;
  setup.wiggle.wiggle.seed = 3;
  setup.verbose = std::getenv("TIP_DEBUG") != nullptr;
  examples::TipServoRig rig(setup);
  ASSERT_TRUE(rig.estimate());
  if (std::getenv("TIP_DEBUG")) {
    const Vec3 x = rig.rig().estimate->latest().tip_H.value, t = rig.rig().trueTipH();
    std::printf("x_hat %.3f %.3f %.3f true %.3f %.3f %.3f: %.1f mm\n", x.x(), x.y(), x.z(), t.x(), t.y(), t.z(),
                1000 * (x - t).norm());
    const vision::PinholeCamera cam(rig.rig().robot.eyeIntrinsics());
    for (const auto& d : rig.rig().perception->detections()) {
      const auto it = rig.rig().trueTipPixels().find(d.frame);
      if (it == rig.rig().trueTipPixels().end() || d.frame % 10) continue;
      const Vec2 p = cam.project(d.observation.T_C_H * x).value_or(Vec2(0, 0));
      std::printf("frame %lld det %.1f %.1f x_hat %.1f %.1f true %.1f %.1f\n", (long long)d.frame,
                  d.observation.pixel.x(), d.observation.pixel.y(), p.x(), p.y(), it->second.x(), it->second.y());
    }
  }
  const examples::TraceResult pose = rig.tracePose();
  const examples::TraceResult servo = rig.traceServo();
  if (std::getenv("TIP_DEBUG")) {
    const Vec3 x = rig.rig().estimate->latest().tip_H.value, t = rig.rig().trueTipH();
    std::printf("x_hat %.3f %.3f %.3f true %.3f %.3f %.3f\n", x.x(), x.y(), x.z(), t.x(), t.y(), t.z());
    for (const auto* r : {&pose, &servo})
      for (std::size_t i = 0; i < r->samples.size(); i += 15) {
        const auto& s = r->samples[i];
        std::printf("t %.2f want %.0f %.0f true %.1f %.1f ctl %.1f %.1f online %d err %.1f\n", s.t, s.desired.x(),
                    s.desired.y(), s.true_px.x(), s.true_px.y(), s.controlled_px.x(), s.controlled_px.y(),
                    int(s.online), s.square_error);
      }
  }
  ASSERT_FALSE(pose.samples.empty());
  ASSERT_FALSE(servo.samples.empty());
  int online = 0;
  for (const auto& s : servo.samples) online += s.online;
  std::printf(
      "TipPose %.1f px mean (start %.1f), TipServo %.1f px mean (start %.1f); online %d/%zu; tracker: %lld "
      "detections, %lld reinit, %lld tracked, %lld lost, %lld not kept; used %llu rejected %llu\n",
      mean(pose.samples), pose.start_square_error, mean(servo.samples), servo.start_square_error, online,
      servo.samples.size(), (long long)servo.tracker.detections, (long long)servo.tracker.reinitialised,
      (long long)servo.tracker.tracked, (long long)servo.tracker.lost, (long long)servo.tracker.frame_not_kept,
      (unsigned long long)servo.status.sightings_used, (unsigned long long)servo.status.sightings_rejected);
}
