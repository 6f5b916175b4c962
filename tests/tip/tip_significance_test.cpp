// The significance test of TipEstimator (docs/tip.md, protocol step 4): data that hold no tip —
// uniformly random detections paired with the poses of a real wiggle — are rejected, with either
// refiner, while synthetic wiggles of the thesis's tools (§9.1.4, 50 % false detections) are accepted
// as often as before the test existed.
#include <gtest/gtest.h>

#include <vector>

#include "domo/tip/tip_estimator.hpp"
#include "test_data.hpp"

namespace domo::tip {
namespace {

using synthetic::WristRig;

TipEstimatorParams refinedWith(TipRefiner r) {
  TipEstimatorParams p;
  p.refiner = r;
  return p;
}

// n detections, every one false (uniform over the 320×240 image), with the model poses of a wiggle.
std::vector<TipObservation> randomDetections(const WristRig& rig, int n, std::uint64_t seed) {
  return test::wristDetections(rig, Vec3(0.0, 0.15, 0.0), n, seed, 1.0);
}

bool isSignificanceRejection(TipRejection r) {
  return r == TipRejection::too_few_inliers || r == TipRejection::not_significant ||
         r == TipRejection::narrow_rotation || r == TipRejection::no_start_point;
}

class TipSignificance : public ::testing::TestWithParam<TipRefiner> {};

TEST_P(TipSignificance, RejectsEveryOneOf50RandomDetectionSets) {
  // Before the test existed: 40 (ceres_lm) and 42 (nelder_mead) of these 50 sets were ok, resting on a
  // median of 5 inliers with a Cramér-Rao σ of ~5 mm.
  const WristRig rig;
  TipEstimator est(rig.camera().intrinsics(), refinedWith(GetParam()));
  int accepted = 0;
  for (int k = 0; k < 50; ++k) {
    const auto r = est.estimate(randomDetections(rig, 150, 5000 + k));
    accepted += r.ok();
    EXPECT_EQ(r.status, Status::no_estimate) << "set " << k;
    EXPECT_TRUE(isSignificanceRejection(r.value.rejection)) << "set " << k << ": " << toString(r.value.rejection);
    // The diagnostics stay filled in.
    EXPECT_EQ(r.value.detections, 150);
    if (r.value.rejection != TipRejection::no_start_point) {
      EXPECT_GE(r.value.starts, 1);
      EXPECT_LT(r.value.log_likelihood_ratio, 30.0 + 0.25 * 150) << "set " << k;
    }
  }
  EXPECT_EQ(accepted, 0);
}

TEST_P(TipSignificance, RejectsRandomDetectionsFrom50To800) {
  // The threshold grows with n as chance coincidences do: 30 nats + 0.25 nats per detection.
  const WristRig rig;
  TipEstimator est(rig.camera().intrinsics(), refinedWith(GetParam()));
  for (int n : {50, 300, 800}) {
    int accepted = 0;
    for (int k = 0; k < 20; ++k) accepted += est.estimate(randomDetections(rig, n, 6000 + 100 * n + k)).ok();
    EXPECT_EQ(accepted, 0) << n << " detections";
  }
}

TEST_P(TipSignificance, AcceptsSyntheticWigglesAsOftenAsBefore) {
  // 100 seeded wiggles of the ten tools per size, with the §9.1.4 false-detection rate of 0.5 and the
  // default calibration error. `before` is the number that was ok before the significance test (the
  // same for both refiners); the rest were indeterminate (Cramér-Rao σ > 20 mm) or, at 30 detections,
  // had fewer than 3 inliers.
  struct Case {
    int n, before;
  };
  const WristRig rig;
  TipEstimator est(rig.camera().intrinsics(), refinedWith(GetParam()));
  for (const Case c : {Case{30, 79}, Case{40, 95}, Case{50, 98}, Case{100, 100}, Case{300, 100}}) {
    int ok = 0;
    for (int k = 0; k < 100; ++k) {
      const auto& tool = synthetic::thesisTools()[k % 10];
      const auto r = est.estimate(test::wristDetections(rig, tool.tip, c.n, 9000 + 100 * c.n + k, 0.5));
      ok += r.ok();
      if (r.ok()) {
        EXPECT_EQ(r.value.rejection, TipRejection::none);
        EXPECT_GE(r.value.log_likelihood_ratio, 30.0 + 0.25 * c.n);
        EXPECT_GE(r.value.inlier_rotation, 0.0873);
      }
    }
    EXPECT_GE(ok, c.before) << c.n << " detections";
  }
}

INSTANTIATE_TEST_SUITE_P(BothRefiners, TipSignificance,
                         ::testing::Values(TipRefiner::ceres_lm, TipRefiner::nelder_mead),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(TipSignificance, ATipSeenOnlyOverANarrowTurnOfTheHandIsRejected) {
  // 80 true detections of the tip, all from views within ±3° of one wrist pose (~2.5 cm of parallax
  // apart), then 20 false detections from the rest of a wiggle: the likelihood ratio is large, the
  // rotation the tip was seen over is not.
  const WristRig rig({}, synthetic::CalibrationError::none());
  const Vec3 tip = synthetic::thesisTools()[7].tip;
  Rng rng(11);
  std::vector<TipObservation> obs;
  for (int i = 0; i < 80; ++i) {
    const auto s = rig.sample(i / 30.0, 0.4 + rng.uniform(-0.05, 0.05), 0.3 + rng.uniform(-0.05, 0.05));
    obs.push_back(synthetic::detectTip(rig, s, tip, {2.0, 0.0}, rng));
  }
  for (const auto& s : rig.ramp(20, rng)) obs.push_back(synthetic::detectTip(rig, s, tip, {5.0, 1.0}, rng));
  TipEstimator est(rig.camera().intrinsics());
  const auto r = est.estimate(obs);
  EXPECT_EQ(r.status, Status::no_estimate);
  EXPECT_EQ(r.value.rejection, TipRejection::narrow_rotation);
  EXPECT_LT(r.value.inlier_rotation, 0.0873);
  EXPECT_GT(r.value.log_likelihood_ratio, 30.0 + 0.25 * 100);
  EXPECT_GE(r.value.inliers, 40);
  // Without the rotation check the same data pass the other significance checks.
  TipEstimatorParams p;
  p.min_inlier_rotation = 0.0;
  const auto q = TipEstimator(rig.camera().intrinsics(), p).estimate(obs);
  EXPECT_NE(q.value.rejection, TipRejection::narrow_rotation);
  EXPECT_NE(q.value.rejection, TipRejection::not_significant);
  EXPECT_NE(q.value.rejection, TipRejection::too_few_inliers);
}

TEST(TipSignificance, ReportsWhyAnEstimateIsNotOk) {
  const WristRig rig;
  TipEstimator est(rig.camera().intrinsics());
  const auto good = est.estimate(test::wristDetections(rig, synthetic::thesisTools()[2].tip, 300, 21));
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good.value.rejection, TipRejection::none);
  EXPECT_GT(good.value.log_likelihood_ratio, 500.0);  // ~150 inliers at ~5 nats each
  EXPECT_EQ(est.estimate({}).value.rejection, TipRejection::too_few_detections);
  auto bad = test::wristDetections(rig, Vec3(0.1, 0.2, 0.0), 50, 4);
  bad[1].pixel.x() = std::nan("");
  EXPECT_EQ(est.estimate(bad).value.rejection, TipRejection::invalid_input);
  // The same data demanding more inliers than there are detections: too_few_inliers.
  TipEstimatorParams strict;
  strict.min_inlier_fraction = 0.9;
  const auto r = TipEstimator(rig.camera().intrinsics(), strict)
                     .estimate(test::wristDetections(rig, synthetic::thesisTools()[2].tip, 300, 21));
  EXPECT_EQ(r.status, Status::no_estimate);
  EXPECT_EQ(r.value.rejection, TipRejection::too_few_inliers);
  EXPECT_EQ(r.value.x_H, good.value.x_H);  // the estimate itself is still there
}

TEST(TipSignificance, RejectsBadParameters) {
  TipEstimatorParams p;
  p.min_inlier_fraction = 1.5;
  EXPECT_THROW(TipEstimator({}, p), std::invalid_argument);
  p = {};
  p.log_likelihood_ratio_per_detection = -1.0;
  EXPECT_THROW(TipEstimator({}, p), std::invalid_argument);
  p = {};
  p.min_log_likelihood_ratio = std::nan("");
  EXPECT_THROW(TipEstimator({}, p), std::invalid_argument);
  p = {};
  p.min_inlier_rotation = -0.1;
  EXPECT_THROW(TipEstimator({}, p), std::invalid_argument);
}

}  // namespace
}  // namespace domo::tip
