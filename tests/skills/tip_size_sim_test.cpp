// The generalised tip and its size (thesis §9.3) on the simulated Domo: InterestRegions on the motion
// model's weighted edges of rendered frame pairs, x̂_t from the region detections (Eq. 9.5) and the
// size 2 r_s z / f. The true tip (the object's feature point in the true {H}) and its true size (the
// scenario spec) only score the runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "domo/skills/hand_volume.hpp"
#include "domo/skills/tip_estimate.hpp"
#include "domo/tip/position_prior.hpp"
#include "support/broad_tip.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

double trueDiameter(const examples::ToolWiggleRig& rig) {
  for (const sim::ObjectSpec& s : rig.robot.scenario().objects)
    if (s.name == "tool") return examples::trueTipDiameter(s);
  return 0.0;
}

struct Outcome {
  Stamped<tip::TipEstimate> tip;
  Stamped<tip::TipSize> size;
  double error = 0.0;               // m
  Stamped<tip::TipEstimate> point;  // the fastest-point tip of the same wiggle
  double point_error = 0.0;         // m
  double true_diameter = 0.0;
  int regions = 0;
};

Outcome wiggle(const std::string& kind, bool perfect_calibration) {
  const examples::BroadTipObject o = examples::broadTipObject(kind);
  examples::ToolWiggleRig rig(examples::broadTipSetup(o, o.nominal_shift, 0.0, perfect_calibration, 1));
  rig.wiggleUntilEstimated(20.0);
  Outcome out;
  out.tip = rig.perception->lastGeneralisedEstimate();
  out.size = rig.perception->lastTipSize();
  out.error = (out.tip.value.x_H - rig.trueTipH()).norm();
  out.point = rig.perception->lastEstimate();
  out.point_error = (out.point.value.x_H - rig.trueTipH()).norm();
  out.true_diameter = trueDiameter(rig);
  out.regions = static_cast<int>(rig.perception->interestDetections().size());
  const ObjectTip& published = rig.estimate->latest();
  EXPECT_EQ(published.tip_H.status, out.tip.status) << "ObjectTip carries the generalised tip";
  EXPECT_DOUBLE_EQ(published.radius, out.size.ok() ? 0.5 * out.size.value.diameter : 0.0);
  std::printf(
      "%s (%s): %s, %.1f mm from the true tip, %d region detections, %d inliers; size %.1f mm (sd %.1f, %d "
      "probable), true %.1f mm; the point tip %s, %.1f mm\n",
      kind.c_str(), perfect_calibration ? "perfect calibration" : "realistic calibration",
      std::string(toString(out.tip.status)).c_str(), 1e3 * out.error, out.regions, out.tip.value.inliers,
      1e3 * out.size.value.diameter, 1e3 * out.size.value.stddev, out.size.value.probable, 1e3 * out.true_diameter,
      std::string(toString(out.point.status)).c_str(), 1e3 * out.point_error);
  return out;
}

TEST(TipSizeSim, ThePaintRollersGeneralisedTipAndSizeFromRenderedFrames) {
  // Perfect camera calibration: what is left is the detector's and the estimator's error. The feature
  // point is the middle of the 100 mm wide roller; the regions fire on its outline and mostly on one of
  // its ends, so x̂_t lies on the roller within half its width of the middle (measured 42 mm). The
  // size comes out 24 % small (36.5 mm for 48 mm; 30 % small over the experiment's trials).
  const Outcome r = wiggle("paint_roller", true);
  ASSERT_TRUE(r.tip.ok()) << toString(r.tip.status) << " " << tip::toString(r.tip.value.rejection);
  EXPECT_EQ(r.regions, 600);
  EXPECT_LT(r.error, 0.05);
  ASSERT_TRUE(r.size.ok());
  EXPECT_GT(r.size.value.probable, 100);
  EXPECT_NEAR(r.size.value.diameter, r.true_diameter, 0.3 * r.true_diameter);
}

TEST(TipSizeSim, TheBottlesGeneralisedTipAndSizeWithTheRealisticCalibrationError) {
  // The hand-calibrated head and eyes alone put the hand-labelled tip 16 mm off (the experiment's
  // median); the generalised tip is 22.5 mm off, its size 26 % small (20 mm for the 27 mm cap). The
  // fastest point, on this wide object, gave no tip in any of the experiment's 10 bottle trials; here
  // it gives one, 26.6 mm off: §9.3's "this feature detector outperforms our previous method", by a
  // little on this grasp.
  const Outcome r = wiggle("bottle", false);
  ASSERT_TRUE(r.tip.ok()) << toString(r.tip.status) << " " << tip::toString(r.tip.value.rejection);
  EXPECT_LT(r.error, 0.03);
  ASSERT_TRUE(r.size.ok());
  EXPECT_NEAR(r.size.value.diameter, r.true_diameter, 0.3 * r.true_diameter);
  EXPECT_TRUE(!r.point.ok() || r.point_error > r.error) << "the point tip is better";
}

TEST(TipSizeSim, WithTheOptionOffTheFrontEndKeepsToThePointTip) {
  examples::ToolWiggleSetup s;  // the spoon, the default front end
  examples::ToolWiggleRig rig(s);
  rig.fixture->wiggle = true;
  for (int i = 0; i < 150; ++i) rig.cycle();
  EXPECT_FALSE(rig.perception->params().generalised.enabled);
  EXPECT_FALSE(rig.perception->detections().empty());
  EXPECT_TRUE(rig.perception->interestDetections().empty());
  EXPECT_EQ(rig.perception->lastGeneralisedEstimate().status, Status::no_estimate);
  EXPECT_EQ(rig.perception->lastTipSize().status, Status::no_estimate);
}

TEST(TipSizeSim, BadGeneralisedTipOptionsAreRejectedByName) {
  TipPerceptionParams p;
  p.generalised.enabled = true;
  p.generalised.selection.tip_regions = 11;  // more than the top 10
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tip_regions"), std::string::npos) << e.what();
  }
  p.generalised.selection.tip_regions = 3;
  p.generalised.detections = 1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.generalised.enabled = false;  // not used: not checked
  EXPECT_NO_THROW(p.validate());
}

TEST(HandVolume, CoversThePalmAndFingersAndNotTheSpaceBeyond) {
  const body::RobotModel model = body::RobotModel::loadDefault();
  robot::JointVector q = robot::JointVector::Zero();
  const std::vector<tip::BodyCapsule> hand = handVolume(model, body::Side::right, q, 0.0);
  ASSERT_GE(hand.size(), 10u);  // the palm's box (several capsules) and the finger links
  tip::PositionPriorParams prior;
  prior.body = hand;
  // Points inside the palm's collision box (data/domo.urdf: 8 × 3 × 8 cm, 5 cm from {H}'s origin along
  // z_H): inside the hand.
  body::RobotData data(model);
  body::forwardKinematics(model, data, VecX(q));
  const Iso3 T_H_W = body::linkPose(data, model.linkIndex("right_hand")).inverse(Eigen::Isometry);
  const Iso3 T_H_palm = T_H_W * body::linkPose(data, model.linkIndex("right_palm"));
  for (const Vec3& p_palm : {Vec3(0, 0, -0.05), Vec3(0.03, 0.0, -0.03), Vec3(-0.03, 0.01, -0.07)}) {
    const Vec3 x = T_H_palm * p_palm;
    EXPECT_GT(tip::supportViolation(prior, x), 0.0) << x.transpose();
  }
  // The centre of every fingertip's collision shape is inside some capsule.
  for (const char* link : {"right_finger0_distal", "right_finger1_distal", "right_finger2_distal"}) {
    const int i = model.linkIndex(link);
    ASSERT_FALSE(model.link(i).collisions.empty()) << link;
    const Vec3 x = T_H_W * body::linkPose(data, i) * model.link(i).collisions[0].origin.translation();
    EXPECT_GT(tip::supportViolation(prior, x), 0.0) << link;
  }
  // 15 cm out along the palm normal, or 20 cm along the grasp axis: free.
  EXPECT_EQ(tip::supportViolation(prior, Vec3(0.15, 0.0, 0.05)), 0.0);
  EXPECT_EQ(tip::supportViolation(prior, Vec3(0.05, 0.2, 0.06)), 0.0);
}

}  // namespace
