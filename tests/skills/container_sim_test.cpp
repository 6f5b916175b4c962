// ContainerInsert (thesis §10.3, Fig. 10-10, Fig. 10-13) on the simulated Domo: the mixing spoon, put
// into the right hand by a fixture (ToolWiggleRig) with x̂_t from TipEstimate on the fixture's wiggle,
// goes into the paper cup standing on the table; the opening is found by OpeningDetector on the right
// eye's rendered frames near a prior 2.5 cm off. Every decision of ContainerInsert comes from the
// measured joints, x̂_t and the opening's sightings; the simulator's truth (the cup's pose, the true
// tip) only scores, and moving the cup mid-insert is a fixture.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "support/container_rig.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

void trace(const examples::ContainerRig& t) {
  const ContainerInsert& s = *t.insert;
  const Vec3 o = s.opening(), x = t.estimatedTipW(), tt = t.trueTipW(), c = t.trueOpeningW();
  std::printf(
      "t %.2f %s att %d refinds %d found %d opening %.3f %.3f %.3f (true %.3f %.3f %.3f) x_t %.3f %.3f %.3f "
      "true tip %.3f %.3f %.3f depth %.3f axis %.3f owner %s det resp %.3f cand %d/%d r %.1f/%.1f\n",
      t.rig.process->now(), std::string(slate::toString(s.stage())).c_str(), s.attempts(), s.refinds(),
      s.openingFound(), o.x(), o.y(), o.z(), c.x(), c.y(), c.z(), x.x(), x.y(), x.z(), tt.x(), tt.y(), tt.z(),
      t.tipDepth(), t.tipFromAxis(), t.armOwner().c_str(), t.detector->last().response, t.detector->last().candidates,
      t.detector->last().regions, t.detector->last().radius_px, t.detector->last().predicted_radius_px);
}

struct InsertRun {
  explicit InsertRun(const examples::ContainerSetup& s = {}) : t(s) {
    if (std::getenv("CONTAINER_DEBUG")) {
      t.after_cycle = [this] {
        if (++n % 50 == 0) trace(t);
      };
    }
  }
  examples::ContainerRig t;
  int n = 0;
};

/// Perfect camera calibration (the realistic error: WithTheRealisticCalibrationError... below).
examples::ContainerSetup calibrated() {
  examples::ContainerSetup s;
  s.perfect_calibration = true;
  return s;
}

TEST(ContainerSim, InsertsTheSpoonIntoTheCupOnTheTable) {
  InsertRun r(calibrated());
  examples::ContainerRig& t = r.t;
  ASSERT_TRUE(t.estimateTip());
  const double estimate_error = (t.rig.estimate->latest().tip_H.value - t.rig.trueTipH()).norm();
  ASSERT_TRUE(t.request());
  const double start = t.rig.process->now();
  double found_error = -1.0;  // the opening as the skill had it when the spoon got above it, from the truth then
  const bool finished = t.runUntil(40.0, [&] {
    if (found_error < 0.0 && t.insert->stage() == slate::Stage::control)
      found_error = (t.insert->opening() - t.trueOpeningW()).norm();
    return t.insert->outcome() != ContainerInsertOutcome::none;
  });
  trace(t);
  ASSERT_TRUE(finished) << slate::toString(t.insert->stage());
  EXPECT_EQ(t.insert->outcome(), ContainerInsertOutcome::inserted) << toString(t.insert->outcome());
  std::printf(
      "inserted in %.2f s, %d attempt(s); x_t %.1f mm off; opening found %.1f mm from the true rim centre "
      "(prior %.1f mm); sensed depth %.1f mm; true tip %.1f mm below the rim, %.1f mm from the axis; cup tilt %.3f\n",
      t.rig.process->now() - start, t.insert->attempts(), 1000 * estimate_error, 1000 * found_error,
      1000 * t.setup.prior_error.norm(), 1000 * t.insert->contactDepth(), 1000 * t.tipDepth(), 1000 * t.tipFromAxis(),
      t.containerTilt());
  // Scored with the truth: the spoon's tip below the rim, inside the opening; the cup still standing.
  EXPECT_GT(t.tipDepth(), 0.02);
  EXPECT_LT(t.tipFromAxis(), 0.035);  // the cup's inner radius 35 mm below the rim is 35 mm
  EXPECT_GE(found_error, 0.0);
  EXPECT_LT(found_error, 0.01);       // the prior was 25 mm off
  EXPECT_LT(t.containerTilt(), 0.2);  // standing (pressed by the spoon: it leans a little; fallen: ~1.4 rad)
  EXPECT_TRUE(t.rig.robot.objectInHand("tool", body::Side::right));
  EXPECT_EQ(t.rig.process->faults(), 0u);
}

TEST(ContainerSim, TheCupMovedDuringTheApproachIsFoundAgain) {
  // Fixture: once the opening is found and the spoon is on its way, the cup is moved 6.4 cm on the table.
  InsertRun r(calibrated());
  examples::ContainerRig& t = r.t;
  ASSERT_TRUE(t.estimateTip());
  ASSERT_TRUE(t.request());
  ASSERT_TRUE(t.runUntil(10.0, [&] { return t.insert->openingFound(); }));
  t.runUntil(1.0, [] { return false; });
  ASSERT_EQ(t.insert->stage(), slate::Stage::precondition);
  const Vec3 before = t.trueOpeningW();
  t.moveContainer(Vec2(0.04, 0.05));
  const double moved_at = t.rig.process->now();
  double refound_at = -1.0;
  const bool finished = t.runUntil(40.0, [&] {
    if (refound_at < 0.0 && t.insert->refinds() > 0) refound_at = t.rig.process->now();
    return t.insert->outcome() != ContainerInsertOutcome::none;
  });
  trace(t);
  ASSERT_TRUE(finished);
  const double found_error = (t.insert->opening() - t.trueOpeningW()).norm();
  std::printf(
      "cup moved %.1f mm; found again after %.2f s (%d time(s)), %.1f mm from the new rim centre; %s, %d "
      "attempt(s); true tip %.1f mm below the rim, %.1f mm from the axis\n",
      1000 * (t.trueOpeningW() - before).norm(), refound_at - moved_at, t.insert->refinds(), 1000 * found_error,
      toString(t.insert->outcome()), t.insert->attempts(), 1000 * t.tipDepth(), 1000 * t.tipFromAxis());
  EXPECT_GE(t.insert->refinds(), 1);
  EXPECT_LT(found_error, 0.025);
  EXPECT_EQ(t.insert->outcome(), ContainerInsertOutcome::inserted) << toString(t.insert->outcome());
  EXPECT_GT(t.tipDepth(), 0.02);  // in the cup where it is now
  EXPECT_LT(t.tipFromAxis(), 0.035);
  EXPECT_LT(t.containerTilt(), 0.2);
}

TEST(ContainerSim, NoOpeningNearThePriorIsReportedAndTheArmHandedBack) {
  // The prior 25 cm to the left of the cup, on the bare table: nothing there to find.
  examples::ContainerSetup s = calibrated();
  s.prior_error = Vec3(0.0, 0.25, 0.0);
  InsertRun r(s);
  examples::ContainerRig& t = r.t;
  ASSERT_TRUE(t.estimateTip());
  ASSERT_TRUE(t.request());
  const bool finished = t.untilOutcome(10.0);
  trace(t);
  ASSERT_TRUE(finished);
  EXPECT_EQ(t.insert->outcome(), ContainerInsertOutcome::no_opening) << toString(t.insert->outcome());
  EXPECT_FALSE(t.insert->openingFound());
  t.runUntil(0.5, [] { return false; });
  EXPECT_EQ(t.armOwner(), "RetractArm.right");
  EXPECT_EQ(t.insert->stage(), slate::Stage::wait);
}

TEST(ContainerSim, WithTheRealisticCalibrationErrorARimContactIsFeltAndReattempted) {
  // Calibration seed 1: x̂_t (31.8 mm off) and the opening (25.7 mm off, both through the miscalibrated
  // cameras) disagree by about 3 cm in {W}, and the spoon comes down on the rim. The skill must feel that
  // the contact came above the rim and re-attempt; it must never report "inserted" with the tip outside.
  InsertRun r;
  examples::ContainerRig& t = r.t;
  ASSERT_TRUE(t.estimateTip());
  ASSERT_TRUE(t.request());
  bool rim_felt = false;
  double depth_at_rim = 1.0;
  const bool finished = t.runUntil(60.0, [&] {
    if (!rim_felt && t.insert->lastRetry() == ContainerInsertRetry::rim_contact) {
      rim_felt = true;
      depth_at_rim = t.tipDepth();
    }
    return t.insert->outcome() != ContainerInsertOutcome::none;
  });
  trace(t);
  ASSERT_TRUE(finished);
  std::printf("%s after %d attempt(s); the first felt contact had the true tip %.1f mm below the rim\n",
              toString(t.insert->outcome()), t.insert->attempts(), 1000 * depth_at_rim);
  EXPECT_TRUE(rim_felt);
  EXPECT_LT(depth_at_rim, 0.02);  // it was indeed not in the cup
  EXPECT_GE(t.insert->attempts(), 2);
  if (t.insert->outcome() == ContainerInsertOutcome::inserted) {
    EXPECT_GT(t.tipDepth(), 0.02);
    EXPECT_LT(t.tipFromAxis(), 0.035);
  } else {
    EXPECT_EQ(t.insert->outcome(), ContainerInsertOutcome::missed);
    t.runUntil(0.5, [] { return false; });
    EXPECT_EQ(t.armOwner(), "RetractArm.right");
  }
}

TEST(ContainerSim, TicksAllocateNothing) {
  InsertRun r(calibrated());
  examples::ContainerRig& t = r.t;
  ASSERT_TRUE(t.estimateTip());
  ASSERT_TRUE(t.request());
  std::size_t allocations = 0;
  // From the request to the outcome (the perception front ends, outside the tick, may allocate).
  for (int i = 0; i < 4000 && t.insert->outcome() == ContainerInsertOutcome::none; ++i) {
    {
      domo::test::AllocationCounter count;
      t.rig.process->runCycles(1);
      allocations += count.allocations();
    }
    t.rig.perception->poll();
    t.opening_runner->poll();
  }
  EXPECT_EQ(t.insert->outcome(), ContainerInsertOutcome::inserted);
  EXPECT_EQ(allocations, 0u);
}

TEST(ContainerInsertParams, RejectBadValues) {
  ContainerInsertParams p;
  EXPECT_NO_THROW(p.validate());
  p.opening_W = Vec3(0.5, std::nan(""), 0.0);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.above = 0.2;  // above approach_above
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.min_sightings = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.opening_gain = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_STREQ(toString(ContainerInsertOutcome::no_opening), "no_opening");
  EXPECT_STREQ(toString(ContainerInsertRetry::opening_moved), "opening_moved");
}

TEST(OpeningDetector, NoPriorNoFrameOrANanPriorGiveNoSighting) {
  OpeningDetector d;
  robot::CameraFrame f;
  f.image = cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  OpeningPrior prior;
  EXPECT_EQ(d.process(f, prior).status, Status::no_estimate);  // no prior
  prior.valid = true;
  prior.centre_W = Vec3(0.5, 0.0, std::nan(""));
  EXPECT_EQ(d.process(f, prior).status, Status::no_estimate);
  prior.centre_W = Vec3(0.0, 0.0, 1.0);                        // the camera at the origin looks along +z of {W}
  EXPECT_EQ(d.process(f, prior).status, Status::no_estimate);  // a blank image: no region
  f.image = cv::Mat();
  EXPECT_EQ(d.process(f, prior).status, Status::no_estimate);
  OpeningDetectorParams bad;
  bad.max_scale = 0.1;
  EXPECT_THROW(OpeningDetector{bad}, std::invalid_argument);
}

TEST(OpeningDetector, FindsADrawnRingNearThePriorAndPutsItOnTheRimPlane) {
  // A synthetic frame: the camera at 1 m above the plane z = 0 looking straight down; a ring of radius 4 cm
  // at (0.05, 0.02) on the plane, and a second, stronger ring far from the prior.
  robot::CameraFrame f;
  f.intrinsics = vision::CameraIntrinsics{};
  f.image = cv::Mat(240, 320, CV_8UC3, cv::Scalar(60, 60, 60));
  f.T_W_C = Iso3::Identity();
  f.T_W_C.translation() = Vec3(0.0, 0.0, 1.0);
  f.T_W_C.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix();  // z_C down
  const vision::PinholeCamera cam(f.intrinsics);
  const Vec3 ring_W(0.05, 0.02, 0.0);
  const Vec2 px = *cam.project(f.T_W_C, ring_W);
  const int r_px = int(std::lround(f.intrinsics.f * 0.04));
  cv::circle(f.image, cv::Point(int(px.x()), int(px.y())), r_px, cv::Scalar(230, 230, 230), 3);
  const Vec2 far = *cam.project(f.T_W_C, Vec3(-0.2, -0.15, 0.0));
  cv::circle(f.image, cv::Point(int(far.x()), int(far.y())), r_px, cv::Scalar(255, 255, 255), 6);
  OpeningPrior prior;
  prior.valid = true;
  prior.centre_W = Vec3(0.07, 0.0, 0.0);  // 2.8 cm off
  prior.radius = 0.04;
  OpeningDetector d;
  const OpeningSighting& s = d.process(f, prior);
  ASSERT_EQ(s.status, Status::ok);
  std::printf("ring at %.1f %.1f px found at %.1f %.1f px (r %.1f px of %d); centre_W %.3f %.3f %.3f\n", px.x(), px.y(),
              s.pixel.x(), s.pixel.y(), s.radius_px, r_px, s.centre_W.x(), s.centre_W.y(), s.centre_W.z());
  EXPECT_LT((s.centre_W - ring_W).norm(), 0.01);
  EXPECT_NEAR(s.centre_W.z(), 0.0, 1e-9);
}

}  // namespace
