// The tip estimator of Eq. 9.5 (thesis §9.1.3-9.1.4), with either refiner, on synthetic data with
// ground truth.
#include "domo/tip/tip_estimator.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "test_data.hpp"

namespace domo::tip {
namespace {

using synthetic::CalibrationError;
using synthetic::WristRig;

TipEstimatorParams nelderMead() {
  TipEstimatorParams p;
  p.refiner = TipRefiner::nelder_mead;
  return p;
}

TEST(TipEstimator, RefinesWithCeresByDefault) {
  EXPECT_EQ(TipEstimatorParams{}.refiner, TipRefiner::ceres_lm);
  EXPECT_EQ(TipEstimator().params().refiner, TipRefiner::ceres_lm);
  EXPECT_EQ(TipEstimator({}, nelderMead()).params().refiner, TipRefiner::nelder_mead);
}

TEST(TipEstimator, RecoversEveryToolTipWithoutCalibrationError) {
  const WristRig rig({}, CalibrationError::none());
  TipEstimator est(rig.camera().intrinsics());
  int seed = 0;
  for (const auto& tool : synthetic::thesisTools()) {
    const auto obs = test::wristDetections(rig, tool.tip, 300, 100 + seed++);  // 5 px noise, 50 % outliers
    const auto r = est.estimate(obs);
    ASSERT_TRUE(r.ok()) << tool.name << ": " << toString(r.status);
    const double err = (r.value.x_H - tool.tip).norm();
    EXPECT_LT(err, 8e-3) << tool.name;
    EXPECT_LT(err, 4.0 * r.value.worst_stddev) << tool.name << " (error beyond the Cramér-Rao bound)";
    EXPECT_GT(r.value.inliers, 100) << tool.name;
    EXPECT_LT(r.value.inliers, 200) << tool.name;  // the false detections are recognised as such
  }
}

TEST(TipEstimator, CeresAndNelderMeadAgreeOnTheOptimum) {
  const WristRig rig;  // with the default calibration error
  TipEstimator lm(rig.camera().intrinsics());
  TipEstimator nm(rig.camera().intrinsics(), nelderMead());
  int seed = 0;
  for (const auto& tool : synthetic::thesisTools()) {
    const auto obs = test::wristDetections(rig, tool.tip, 300, 200 + seed++);
    const auto a = lm.estimate(obs);
    const auto b = nm.estimate(obs);
    ASSERT_TRUE(a.ok() && b.ok()) << tool.name;
    EXPECT_LT((a.value.x_H - b.value.x_H).norm(), 5e-4) << tool.name;  // NM stops at xtol 0.1 mm
    EXPECT_GE(a.value.log_posterior, b.value.log_posterior - 1e-3) << tool.name;
    EXPECT_LT(a.value.log_posterior - b.value.log_posterior, 0.05) << tool.name;
    EXPECT_LT(a.value.evaluations * 5, b.value.evaluations) << tool.name;
  }
}

TEST(TipEstimator, FindsTheGlobalOptimumOfEq95) {
  // Reference: many more start points and refinements. The default protocol must not end in a
  // worse local optimum, also with 100 detections and 70 % false detections.
  const WristRig rig;
  TipEstimatorParams many;
  many.seed_pairs = 128;
  many.seed_attempts = 4000;
  many.seed_score_detections = 1000;
  many.refinements = 12;
  TipEstimator fast(rig.camera().intrinsics()), reference(rig.camera().intrinsics(), many);
  int compared = 0;
  for (int k = 0; k < 24; ++k) {
    const auto& tool = synthetic::thesisTools()[k % 10];
    const auto obs = test::wristDetections(rig, tool.tip, k % 2 ? 100 : 300, 300 + k, k % 3 ? 0.5 : 0.7);
    const auto a = fast.estimate(obs);
    const auto b = reference.estimate(obs);
    if (!b.ok()) continue;
    ++compared;
    EXPECT_GE(a.value.log_posterior, b.value.log_posterior - 1e-3) << "dataset " << k;
  }
  EXPECT_GE(compared, 20);
}

TEST(TipEstimator, ATaskPriorStartSufficesWithoutTriangulatedStarts) {
  const WristRig rig;
  const Vec3 tip = synthetic::thesisTools()[7].tip;
  const auto obs = test::wristDetections(rig, tip, 100, 17);  // §9.5.2: 100 detections with a prior
  TipEstimatorParams p;
  p.seed_pairs = 0;  // no ray-pair start points: only x_q
  TipEstimator est(rig.camera().intrinsics(), p);
  const auto none = est.estimate(obs);
  EXPECT_EQ(none.status, Status::no_estimate);
  const Vec3 x_q = tip + Vec3(0.015, -0.02, 0.01);  // the category's expected tip, 2.7 cm off
  const auto r = est.estimate(obs, x_q, 3.5);
  ASSERT_TRUE(r.ok()) << toString(r.status);
  EXPECT_TRUE(r.value.from_prior);
  EXPECT_EQ(r.stamp, 3.5);
  TipEstimator full(rig.camera().intrinsics());
  const auto ref = full.estimate(obs);
  ASSERT_TRUE(ref.ok());
  EXPECT_LT((r.value.x_H - ref.value.x_H).norm(), 1e-5);
}

TEST(TipEstimator, FewerThanTwoDistinctViewsAreIndeterminate) {
  const WristRig rig;
  const auto samples = [&] {
    Rng rng(1);
    return rig.ramp(50, rng);
  }();
  const Vec3 tip(0.1, 0.2, 0.0);
  std::vector<TipObservation> one_view;
  Rng rng(2);
  for (int i = 0; i < 50; ++i) one_view.push_back(synthetic::detectTip(rig, samples[10], tip, {5.0, 0.0}, rng));
  TipEstimator est(rig.camera().intrinsics());
  EXPECT_EQ(est.estimate(one_view).status, Status::indeterminate);
  TipEstimator nm(rig.camera().intrinsics(), nelderMead());
  EXPECT_EQ(nm.estimate(one_view).status, Status::indeterminate);
  EXPECT_EQ(est.estimate({one_view[0]}).status, Status::no_estimate);
  EXPECT_EQ(est.estimate({}).status, Status::no_estimate);
}

std::vector<TipObservation> inPlaneRotations(const Vec3& hand_in_camera, int n, double noise, std::uint64_t seed) {
  // The hand turns only about an axis parallel to the optical axis (image-plane rotation, §9.1.4).
  const vision::PinholeCamera cam;
  const Vec3 tip(0.0, 0.15, 0.0);
  Rng rng(seed);
  std::vector<TipObservation> obs;
  for (int i = 0; i < n; ++i) {
    TipObservation o;
    o.T_C_H = makeTransform(rotZ(rng.uniform(-1.0, 1.0)), hand_in_camera);
    o.pixel = *cam.project(o.T_C_H * tip) + Vec2(rng.normal(0, noise), rng.normal(0, noise));
    obs.push_back(o);
  }
  return obs;
}

TEST(TipEstimator, RotationsOnlyInTheImagePlaneLeaveTheDepthIndeterminate) {
  TipEstimator est;
  // About the optical axis itself: the focal point does not move relative to the hand.
  EXPECT_EQ(est.estimate(inPlaneRotations(Vec3(0, 0, 0.5), 200, 5.0, 1)).status, Status::indeterminate);
  // About a parallel axis 3 cm away: the depth is only weakly observable (Cramér-Rao > 20 mm).
  const auto off = est.estimate(inPlaneRotations(Vec3(0.03, 0, 0.5), 200, 5.0, 2));
  EXPECT_EQ(off.status, Status::indeterminate);
  EXPECT_GT(off.value.worst_stddev, 0.02);
  // Out-of-plane rotations of the same size determine it.
  const WristRig rig({}, CalibrationError::none());
  EXPECT_TRUE(est.estimate(test::wristDetections(rig, Vec3(0.0, 0.15, 0.0), 200, 3)).ok());
}

TEST(TipEstimator, RejectsNonFiniteInput) {
  const WristRig rig;
  auto obs = test::wristDetections(rig, Vec3(0.1, 0.2, 0.0), 50, 4);
  TipEstimator est(rig.camera().intrinsics());
  EXPECT_EQ(est.estimate(obs, Vec3(std::nan(""), 0, 0)).status, Status::invalid_input);
  obs[3].T_C_H.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(est.estimate(obs).status, Status::invalid_input);
  TipEstimatorParams bad;
  bad.refinements = 0;
  EXPECT_THROW(TipEstimator(rig.camera().intrinsics(), bad), std::invalid_argument);
  bad = nelderMead();
  bad.likelihood.m = 1.5;
  EXPECT_THROW(TipEstimator(rig.camera().intrinsics(), bad), std::invalid_argument);
}

TEST(TipEstimator, ThePriorKeepsTheEstimateOutOfTheBodyAndWithinHalfAMetre) {
  const WristRig rig({}, CalibrationError::none());
  // Data generated by a "tip" inside the palm capsule: the estimate is pushed to its surface.
  TipEstimatorParams p;
  p.prior.body.push_back({Vec3(0.0, 0.0, 0.0), Vec3(0.1, 0.0, 0.0), 0.05});
  const Vec3 inside(0.06, 0.03, 0.0);
  TipEstimator est(rig.camera().intrinsics(), p);
  const auto r = est.estimate(test::wristDetections(rig, inside, 300, 5, 0.3), inside);
  EXPECT_LT(supportViolation(p.prior, r.value.x_H), 3e-3);
  EXPECT_GT(supportViolation(p.prior, inside), 0.019);
  // A tip 0.6 m from the hand is outside the prior's support; the estimate stays at its boundary.
  const Vec3 far(0.1, 0.59, 0.0);
  TipEstimator plain(rig.camera().intrinsics());
  const auto q = plain.estimate(test::wristDetections(rig, far, 300, 6, 0.3), Vec3(0.08, 0.48, 0.0));
  EXPECT_LT(q.value.x_H.norm(), 0.5 + 3e-3);
}

TEST(TipEstimator, SameDataSameEstimate) {
  const WristRig rig;
  const auto obs = test::wristDetections(rig, Vec3(0.12, 0.08, 0.03), 200, 7);
  TipEstimator a(rig.camera().intrinsics()), b(rig.camera().intrinsics());
  const auto ra = a.estimate(obs), rb = b.estimate(obs), rc = a.estimate(obs);
  EXPECT_EQ(ra.value.x_H, rb.value.x_H);
  EXPECT_EQ(ra.value.x_H, rc.value.x_H);
}

}  // namespace
}  // namespace domo::tip
