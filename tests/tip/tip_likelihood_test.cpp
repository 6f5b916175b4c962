// Eq. 9.1 (thesis §9.1.3): the detection mixture, checked against values computed by hand.
#include "domo/tip/tip_likelihood.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "domo/core/se3.hpp"

namespace domo::tip {
namespace {

vision::CameraIntrinsics camera() {
  vision::CameraIntrinsics k;
  k.f = 300.0;
  k.uc = 160.0;
  k.vc = 120.0;
  return k;
}

TEST(TipLikelihood, MatchesTheMixtureComputedByHand) {
  const TipLikelihood lik(camera());  // σ_t = 5, σ_f = 150, m = 0.5
  const Iso3 T_C_H = makeTransform(rotZ(0.3), Vec3(0.02, -0.01, 0.4));
  const Vec3 x(0.05, 0.1, 0.02);
  // Projection by hand: p = R x + t, k' = f p_xy / p_z + (uc, vc).
  const Vec3 p = rotZ(0.3) * x + Vec3(0.02, -0.01, 0.4);
  const Vec2 k(300.0 * p.x() / p.z() + 160.0, 300.0 * p.y() / p.z() + 120.0);
  const Vec2 d = k + Vec2(4.0, -3.0);  // 5 px from the prediction
  const double nt = std::exp(-25.0 / (2 * 25.0)) / (2 * M_PI * 25.0);
  const Vec2 dc = d - Vec2(160.0, 120.0);
  const double nf = std::exp(-dc.squaredNorm() / (2 * 150.0 * 150.0)) / (2 * M_PI * 150.0 * 150.0);
  const double expected = 0.5 * nt + 0.5 * nf;
  EXPECT_NEAR(lik.likelihood(d, x, T_C_H), expected, 1e-12 * expected);
  EXPECT_NEAR(lik.logLikelihood(d, x, T_C_H), std::log(expected), 1e-12);
  EXPECT_NEAR(lik.tipProbability(d, x, T_C_H), 0.5 * nt / expected, 1e-12);
  ASSERT_TRUE(lik.predict(x, T_C_H));
  EXPECT_NEAR((*lik.predict(x, T_C_H) - k).norm(), 0.0, 1e-9);
}

TEST(TipLikelihood, MixingWeightAndSigmasEnterAsInEq91) {
  TipLikelihoodParams p;
  p.sigma_t = 3.0;
  p.sigma_f = 80.0;
  p.m = 0.2;
  const TipLikelihood lik(camera(), p);
  const Iso3 T = makeTranslation(Vec3(0, 0, 0.5));
  const Vec3 x = Vec3::Zero();  // projects onto the principal point
  const Vec2 d(160.0 + 6.0, 120.0);
  const double nt = std::exp(-36.0 / 18.0) / (2 * M_PI * 9.0);
  const double nf = std::exp(-36.0 / (2 * 6400.0)) / (2 * M_PI * 6400.0);
  EXPECT_NEAR(lik.likelihood(d, x, T), 0.8 * nt + 0.2 * nf, 1e-15);
}

TEST(TipLikelihood, FarDetectionsStayFiniteAndExact) {
  // With m = 0 the log-likelihood of a detection 1000 px away is −q/(2σ²) − log(2πσ²) = −20000 − …;
  // the direct product exp(−20000) underflows to 0 and its log to −∞.
  TipLikelihoodParams p;
  p.m = 0.0;
  const TipLikelihood lik(camera(), p);
  const Iso3 T = makeTranslation(Vec3(0, 0, 0.5));
  const Vec2 d(160.0 + 1000.0, 120.0);
  const double expected = -1e6 / 50.0 - std::log(2 * M_PI * 25.0);
  ASSERT_EQ(std::log(std::exp(expected)), -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(lik.logLikelihood(d, Vec3::Zero(), T), expected, 1e-9);

  // With both terms tiny (8000 px from everything) log-sum-exp keeps the exact value.
  const TipLikelihood mixed(camera());
  const Vec2 far(160.0 + 8000.0, 120.0);
  const double a = std::log(0.5) - 64e6 / 50.0 - std::log(2 * M_PI * 25.0);
  const double b = std::log(0.5) - 64e6 / (2 * 22500.0) - std::log(2 * M_PI * 22500.0);
  EXPECT_NEAR(mixed.logLikelihood(far, Vec3::Zero(), T),
              std::max(a, b) + std::log1p(std::exp(std::min(a, b) - std::max(a, b))), 1e-9);
  EXPECT_TRUE(std::isfinite(mixed.logLikelihood(far, Vec3::Zero(), T)));
}

TEST(TipLikelihood, PointBehindTheCameraLeavesOnlyTheFalseDetectionTerm) {
  const TipLikelihood lik(camera());
  const Iso3 T = makeTranslation(Vec3(0, 0, -0.5));  // the hand is behind the camera
  const Vec2 d(170.0, 110.0);
  EXPECT_FALSE(lik.predict(Vec3::Zero(), T));
  EXPECT_EQ(lik.logTipTerm(d, Vec3::Zero(), T), -std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(lik.logLikelihood(d, Vec3::Zero(), T), lik.logFalseTerm(d));
  EXPECT_EQ(lik.tipProbability(d, Vec3::Zero(), T), 0.0);
}

TEST(TipLikelihood, LogSumExpHandlesInfinities) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(logSumExp(-inf, -inf), -inf);
  EXPECT_DOUBLE_EQ(logSumExp(-inf, 2.0), 2.0);
  EXPECT_NEAR(logSumExp(1000.0, 1000.0), 1000.0 + std::log(2.0), 1e-12);
  EXPECT_NEAR(logSumExp(std::log(3.0), std::log(5.0)), std::log(8.0), 1e-15);
}

TEST(TipLikelihood, RejectsBadParameters) {
  TipLikelihoodParams p;
  p.sigma_t = 0.0;
  EXPECT_THROW(TipLikelihood(camera(), p), std::invalid_argument);
  p = {};
  p.sigma_f = -1.0;
  EXPECT_THROW(TipLikelihood(camera(), p), std::invalid_argument);
  p = {};
  p.m = 1.0;  // no tip information left
  EXPECT_THROW(TipLikelihood(camera(), p), std::invalid_argument);
  p.m = std::nan("");
  EXPECT_THROW(TipLikelihood(camera(), p), std::invalid_argument);
}

}  // namespace
}  // namespace domo::tip
