// The generalised tip and the tip size of thesis §9.3.
#include "domo/tip/tip_size.hpp"

#include <gtest/gtest.h>

#include "domo/core/se3.hpp"
#include "domo/tip/tip_estimator.hpp"
#include "test_data.hpp"

namespace domo::tip {
namespace {

TEST(GeneralisedTip, KeepsTheTopThreeOfTheTopTenRegions) {
  std::vector<InterestDetection> regions;
  for (int i = 0; i < 12; ++i) {
    InterestDetection d;
    d.pixel = Vec2(10.0 * i, 5.0);
    d.response = (i * 7) % 12;  // a permutation of 0..11
    d.radius = 3.0;
    regions.push_back(d);
  }
  regions[4].response = std::nan("");  // skipped
  const auto top = selectTipRegions(regions);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].response, 11.0);
  EXPECT_EQ(top[1].response, 10.0);
  EXPECT_EQ(top[2].response, 9.0);
  GeneralisedTipParams two;
  two.top_regions = 2;
  EXPECT_EQ(selectTipRegions(regions, two).size(), 2u);
  EXPECT_TRUE(selectTipRegions({}).empty());
  EXPECT_EQ(toTipObservations(top)[1].pixel, top[1].pixel);
}

TEST(TipSize, OneDetectionIsTwoRsZOverF) {
  const vision::CameraIntrinsics k;  // f = 277.1 px
  const Iso3 T = makeTranslation(Vec3(0.0, 0.0, 0.4));
  InterestDetection d;
  d.pixel = Vec2(k.uc, k.vc);
  d.radius = 10.0;
  d.T_C_H = T;
  const auto s = estimateTipSize(k, Vec3::Zero(), {d});
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.value.diameter, 2.0 * 10.0 * 0.4 / 277.1, 1e-12);
  EXPECT_EQ(s.value.probable, 1);
}

TEST(TipSize, AveragesOnlyTheProbableDetections) {
  // §9.3 protocol: InterestRegions-style detections of a 30 mm bottle mouth (r_s = D f / 2z) with
  // 3 px noise, and as many false regions with random radii elsewhere in the image.
  const synthetic::WristRig rig({}, synthetic::CalibrationError::none());
  const vision::CameraIntrinsics& k = rig.camera().intrinsics();
  const Vec3 tip = synthetic::thesisTools()[5].tip;
  const double D = 0.03;
  Rng rng(9);
  std::vector<InterestDetection> dets;
  for (const auto& s : rig.ramp(200, rng)) {
    InterestDetection d;
    d.T_C_H = s.T_C_H_model;
    if (rng.bernoulli(0.5)) {
      d.pixel = Vec2(rng.uniform(0, 320), rng.uniform(0, 240));
      d.radius = rng.uniform(2.0, 40.0);
    } else {
      const Vec3 p = s.T_C_H * tip;
      d.pixel = *rig.camera().project(p) + Vec2(rng.normal(0, 3), rng.normal(0, 3));
      d.radius = D * k.f / (2.0 * p.z()) * (1.0 + rng.normal(0, 0.05));
    }
    dets.push_back(d);
  }
  TipEstimator est(k);
  const auto x = est.estimate(toTipObservations(dets));
  ASSERT_TRUE(x.ok());
  const auto s = estimateTipSize(k, x.value.x_H, dets);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.value.diameter, D, 0.03 * D);
  EXPECT_GT(s.value.probable, 80);
  EXPECT_LT(s.value.probable, 130);
  // Counting every region would be badly off.
  TipSizeParams all;
  all.epsilon = 0.0;
  EXPECT_GT(std::abs(estimateTipSize(k, x.value.x_H, dets, all).value.diameter - D), 0.3 * D);
}

TEST(TipSize, NoProbableDetectionNoEstimate) {
  const vision::CameraIntrinsics k;
  InterestDetection d;
  d.pixel = Vec2(10.0, 10.0);
  d.radius = 5.0;
  d.T_C_H = makeTranslation(Vec3(0, 0, 0.5));
  EXPECT_EQ(estimateTipSize(k, Vec3::Zero(), {d}).status, Status::no_estimate);
  EXPECT_EQ(estimateTipSize(k, Vec3::Zero(), {}).status, Status::no_estimate);
  EXPECT_EQ(estimateTipSize(k, Vec3(std::nan(""), 0, 0), {d}).status, Status::invalid_input);
}

}  // namespace
}  // namespace domo::tip
