// TipServo's online tip update, thesis §9.2.2 (Fig. 9-8, right).
#include "domo/tip/online_tip.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "domo/core/se3.hpp"

namespace domo::tip {
namespace {

TEST(OnlineTip, YtIsThePointOfTheTrackedRayNearestTheEstimate) {
  // Camera looking down z at the hand 0.5 m away ({H} = {C} shifted): the ray through the
  // principal point is the z axis of {C}; x̂_t = (0.01, 0.02, 0.1) in {H} is (0.01, 0.02, 0.6) in {C},
  // so y_t = (0, 0, 0.6) in {C} = (0, 0, 0.1) in {H}.
  const vision::CameraIntrinsics k;
  const Iso3 T_C_H = makeTranslation(Vec3(0, 0, 0.5));
  OnlineTip online(k, Vec3(0.01, 0.02, 0.1));
  const auto y = online.updateTracked(Vec2(k.uc, k.vc), T_C_H, 2.0);
  ASSERT_TRUE(y.ok());
  EXPECT_NEAR((y.value - Vec3(0.0, 0.0, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(y.stamp, 2.0);
  // A rotated configuration: the tracked feature exactly at the projection of x̂_t gives y_t = x̂_t.
  const Iso3 T2 = makeTransform(rotationFromRpy(0.3, -0.2, 0.5), Vec3(0.02, -0.01, 0.45));
  const Vec2 pixel = *vision::PinholeCamera(k).project(T2 * online.xHat());
  EXPECT_NEAR((online.updateTracked(pixel, T2, 2.1).value - online.xHat()).norm(), 0.0, 1e-9);
}

TEST(OnlineTip, ReinitialisesTheTrackerOnlyOnProbableDetections) {
  const vision::CameraIntrinsics k;
  const Iso3 T = makeTranslation(Vec3(0, 0, 0.5));
  const Vec3 x_hat(0.0, 0.0, 0.0);  // projects onto the principal point
  OnlineTip online(k, x_hat);
  const TipLikelihood lik(k);
  const Vec2 c(k.uc, k.vc);
  // ε = 4e-5 px⁻² lies between Eq. 9.1 at 2.5 σ_t and at 3.5 σ_t from the prediction.
  EXPECT_GT(lik.likelihood(c + Vec2(12.5, 0), x_hat, T), online.params().epsilon);
  EXPECT_LT(lik.likelihood(c + Vec2(17.5, 0), x_hat, T), online.params().epsilon);
  EXPECT_TRUE(online.shouldReinitialiseTracker(c + Vec2(3.0, -4.0), T));
  EXPECT_TRUE(online.shouldReinitialiseTracker(c + Vec2(12.5, 0), T));
  EXPECT_FALSE(online.shouldReinitialiseTracker(c + Vec2(17.5, 0), T));
  EXPECT_FALSE(online.shouldReinitialiseTracker(c + Vec2(80.0, 40.0), T));
  EXPECT_FALSE(online.shouldReinitialiseTracker(Vec2(std::nan(""), 0.0), T));
}

TEST(OnlineTip, StaleEstimatesFallBackToTheBatchEstimate) {
  const vision::CameraIntrinsics k;
  const Iso3 T = makeTranslation(Vec3(0, 0, 0.5));
  OnlineTip online(k, Vec3(0.01, 0.0, 0.0));
  EXPECT_EQ(online.onlineEstimate(0.0).status, Status::no_estimate);
  EXPECT_EQ(online.tipForControl(0.0), online.xHat());
  online.updateTracked(Vec2(k.uc, k.vc), T, 1.0);
  EXPECT_TRUE(online.onlineEstimate(1.5).ok());
  EXPECT_NEAR((online.tipForControl(1.5) - Vec3(0.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(online.onlineEstimate(2.5).status, Status::stale);  // max_age 1 s
  EXPECT_EQ(online.tipForControl(2.5), online.xHat());
  // Invalid input is reported and keeps the last good y_t.
  EXPECT_EQ(online.updateTracked(Vec2(1.0, std::nan("")), T, 1.6).status, Status::invalid_input);
  EXPECT_TRUE(online.onlineEstimate(1.7).ok());
  online.resetEstimate(Vec3(0.0, 0.1, 0.0));
  EXPECT_EQ(online.onlineEstimate(1.7).status, Status::no_estimate);
  EXPECT_THROW(OnlineTip(k, Vec3(std::nan(""), 0, 0)), std::invalid_argument);
}

TEST(OnlineTip, TheServoLoopDoesNotAllocate) {
  const vision::CameraIntrinsics k;
  OnlineTip online(k, Vec3(0.02, 0.15, 0.0));
  Iso3 T = makeTransform(rotX(0.2), Vec3(0.0, 0.05, 0.5));
  double acc = 0.0;
  const domo::test::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) {
    T = T * makeTransform(rotZ(0.001), Vec3::Zero());
    const Vec2 d(150.0 + 0.01 * i, 90.0);
    if (online.shouldReinitialiseTracker(d, T)) acc += 1.0;
    acc += online.updateTracked(d, T, 0.01 * i).value.x();
    acc += online.tipForControl(0.01 * i).y();
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(acc));
}

}  // namespace
}  // namespace domo::tip
