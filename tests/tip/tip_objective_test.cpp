// Eq. 9.5 as evaluated by TipObjective: the value against TipLikelihood, the square-root residual
// form and the analytic derivatives against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>
#include <vector>

#include "domo/tip/tip_objective.hpp"
#include "test_data.hpp"

namespace domo::tip {
namespace {

struct Fixture {
  synthetic::WristRig rig;
  Vec3 tip = Vec3(0.1, 0.2, 0.0);
  std::vector<TipObservation> obs = test::wristDetections(rig, tip, 120, 5);
  PositionPriorParams prior = [] {
    PositionPriorParams p;
    p.body.push_back({Vec3(0, 0, 0), Vec3(0.08, 0, 0), 0.04});
    return p;
  }();
  TipObjective objective{rig.camera().intrinsics(), {}, prior};
  Fixture() { EXPECT_EQ(objective.setObservations(obs), Status::ok); }
};

double direct(const Fixture& f, const Vec3& x) {
  const TipLikelihood lik(f.rig.camera().intrinsics());
  double s = logPositionPrior(f.prior, x);
  for (const auto& o : f.obs) s += lik.logLikelihood(o, x);
  return s;
}

TEST(TipObjective, LogPosteriorIsEq95) {
  Fixture f;
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    const Vec3 x = f.tip + rng.normal3(0.05);
    EXPECT_NEAR(f.objective.logPosterior(x), direct(f, x), 1e-8 * std::abs(direct(f, x))) << k;
  }
  // Also behind the camera, beyond the support and inside the body.
  for (const Vec3& x : {Vec3(0.0, 0.0, -0.6), Vec3(0.0, 0.55, 0.0), Vec3(0.04, 0.01, 0.0)}) {
    EXPECT_NEAR(f.objective.logPosterior(x), direct(f, x), 1e-8 * std::abs(direct(f, x)));
  }
  EXPECT_NEAR(f.objective.logPosterior(f.tip), f.objective.logLikelihoodBound() - f.objective.cost(f.tip), 1e-9);
}

TEST(TipObjective, SampledScoreUsesEvenlySpacedDetections) {
  Fixture f;
  const TipLikelihood lik(f.rig.camera().intrinsics());
  double s = 0.0;
  for (int k = 0; k < 30; ++k) s += lik.logLikelihood(f.obs[static_cast<std::size_t>(k * 120 / 30)], f.tip);
  EXPECT_NEAR(f.objective.logPosteriorSample(f.tip, 30), s, 1e-8 * std::abs(s));
  EXPECT_DOUBLE_EQ(f.objective.logPosteriorSample(f.tip, 1000), f.objective.logPosterior(f.tip));
}

TEST(TipObjective, SquareRootResidualsReproduceTheCostAndTheirJacobian) {
  Fixture f;
  const int nr = f.objective.residualCount();
  ASSERT_EQ(nr, 2 * 120 + 1 + 1);
  std::vector<double> r(nr), J(3 * nr), rp(nr), rm(nr);
  Rng rng(11);
  for (int k = 0; k < 10; ++k) {
    const Vec3 x = f.tip + rng.normal3(k < 5 ? 0.003 : 0.05);
    f.objective.residuals(x, r.data(), J.data());
    double half = 0.0;
    for (double v : r) half += 0.5 * v * v;
    EXPECT_NEAR(half, f.objective.logLikelihoodBound() - f.objective.logPosterior(x), 1e-7 * (1 + half));
    for (int c = 0; c < 3; ++c) {
      Vec3 dx = Vec3::Zero();
      dx[c] = 1e-7;
      f.objective.residuals(x + dx, rp.data(), nullptr);
      f.objective.residuals(x - dx, rm.data(), nullptr);
      for (int i = 0; i < nr; ++i) {
        const double numeric = (rp[i] - rm[i]) / 2e-7;
        EXPECT_NEAR(J[i + c * nr], numeric, 1e-4 * (1.0 + std::abs(numeric))) << "row " << i << " col " << c;
      }
    }
  }
}

TEST(TipObjective, AnalyticGradientAndHessianMatchFiniteDifferences) {
  Fixture f;
  auto cost = [&](const Vec3& x) { return -f.objective.logPosterior(x); };
  Rng rng(12);
  for (int k = 0; k < 8; ++k) {
    const Vec3 x = f.tip + rng.normal3(k < 4 ? 0.002 : 0.02);
    const auto d = f.objective.derivatives(x);
    EXPECT_NEAR(d.cost, f.objective.logLikelihoodBound() - f.objective.logPosterior(x), 1e-8 * d.cost);
    const double h = 1e-6;
    Mat3 H;
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      Vec3 ei = Vec3::Zero();
      ei[i] = h;
      g[i] = (cost(x + ei) - cost(x - ei)) / (2 * h);
      for (int j = 0; j < 3; ++j) {
        Vec3 ej = Vec3::Zero();
        ej[j] = h;
        H(i, j) = (cost(x + ei + ej) - cost(x + ei - ej) - cost(x - ei + ej) + cost(x - ei - ej)) / (4 * h * h);
      }
    }
    EXPECT_LT((d.gradient - g).norm(), 1e-4 * (1.0 + g.norm())) << k;
    EXPECT_LT((d.hessian - H).norm(), 2e-3 * H.norm()) << k;
  }
}

TEST(TipObjective, FisherInformationWeighsDetectionsByTheirTipProbability) {
  Fixture f;
  const TipLikelihood lik(f.rig.camera().intrinsics());
  const vision::PinholeCamera& cam = f.rig.camera();
  Mat3 expected = Mat3::Zero();
  int inliers = 0;
  for (const auto& o : f.obs) {
    const Vec3 p = o.T_C_H * f.tip;
    const double w = lik.tipProbability(o.pixel, f.tip, o.T_C_H);
    const Eigen::Matrix<double, 2, 3> E = cam.projectionJacobian(p) * o.T_C_H.linear();
    expected += w / 25.0 * E.transpose() * E;
    inliers += w > 0.5;
  }
  int got = 0;
  const Mat3 I = f.objective.fisherInformation(f.tip, &got);
  EXPECT_LT((I - expected).norm(), 1e-9 * expected.norm());
  EXPECT_EQ(got, inliers);
  const auto d = f.objective.derivatives(f.tip);
  EXPECT_LT((d.fisher - expected).norm(), 1e-9 * expected.norm());
  EXPECT_EQ(d.inliers, inliers);
  EXPECT_GT(inliers, 30);
}

TEST(TipObjective, RejectsNonFiniteObservations) {
  Fixture f;
  auto bad = f.obs;
  bad[7].pixel.x() = std::nan("");
  EXPECT_EQ(f.objective.setObservations(bad), Status::invalid_input);
  EXPECT_EQ(f.objective.size(), 0);  // nothing half-loaded
  bad = f.obs;
  bad[9].T_C_H.translation().z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.objective.setObservations(bad), Status::invalid_input);
  EXPECT_EQ(f.objective.setObservations(f.obs), Status::ok);
  EXPECT_EQ(f.objective.size(), 120);
}

}  // namespace
}  // namespace domo::tip
