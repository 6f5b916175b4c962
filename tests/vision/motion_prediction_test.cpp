#include "domo/vision/motion_prediction.hpp"

#include <gtest/gtest.h>

#include "domo/core/random.hpp"

namespace domo::vision {
namespace {

Iso3 rotation(const Vec3& axis, double angle) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return T;
}

TEST(MotionPrediction, CentredToPixelConjugatesByThePrincipalPoint) {
  Mat23 A;
  A << 1.1, 0.2, 3.0, -0.1, 0.9, -2.0;
  const Mat23 B = centredToPixel(A, 10.0, 20.0);
  for (const Vec2& k : {Vec2(0, 0), Vec2(5, -7), Vec2(-30, 12)}) {
    // k' = k + c maps to A k + c.
    EXPECT_TRUE(applyAffine(B, k + Vec2(10, 20)).isApprox(applyAffine(A, k) + Vec2(10, 20), 1e-12));
  }
}

TEST(MotionPrediction, NoHeadMotionPredictsTheIdentity) {
  const CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);
  EXPECT_TRUE(egoMotionPrediction(Iso3::Identity(), cam).isApprox(identityAffine(), 1e-15));
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(0.3, -0.2, 0.1);  // translation is neglected by Eq. 6.3
  EXPECT_TRUE(egoMotionPrediction(T, cam).isApprox(identityAffine(), 1e-15));
}

TEST(MotionPrediction, Eq63ForAPan) {
  // A rotation of the camera by ψ about its y axis: C2_R_C1 = R_y(−ψ) for a camera that turned by
  // +ψ, and Eq. 6.3 gives u2 = cos ψ u1 − f sin ψ (relative to the principal point), v2 = v1.
  CameraIntrinsics cam;
  cam.f = 300.0;
  cam.uc = 160.0;
  cam.vc = 120.0;
  const double psi = 0.05;
  const Mat23 A = egoMotionPrediction(rotation(Vec3::UnitY(), -psi), cam);
  Mat23 expected;
  expected << std::cos(psi), 0.0, -cam.f * std::sin(psi), 0.0, 1.0, 0.0;
  EXPECT_TRUE(A.isApprox(centredToPixel(expected, cam.uc, cam.vc), 1e-12)) << A;
}

TEST(MotionPrediction, EgoMotionMatchesTheProjectionOfDistantPoints) {
  // Eq. 6.2 exactly (distant points, so the camera translation does not matter) against Eq. 6.3.
  const CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);  // 160×120, f ≈ 138.6
  const PinholeCamera camera(cam);
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Iso3 T_W_C1 = rotation(rng.unitVector(), rng.uniform(-1, 1));
    const Iso3 T_W_C2 = T_W_C1 * rotation(rng.unitVector(), rng.uniform(-0.03, 0.03));
    const Mat23 A = egoMotionPrediction(T_W_C1, T_W_C2, cam);
    for (int k = 0; k < 10; ++k) {
      const Vec2 k1(rng.uniform(40, 120), rng.uniform(30, 90));
      const Vec3 p_W = T_W_C1 * (camera.ray(k1) * 1e4);
      const auto k2 = camera.project(T_W_C2, p_W);
      ASSERT_TRUE(k2.has_value());
      // Weak perspective: good to a fraction of a pixel for rotations of a couple of degrees.
      EXPECT_LT((applyAffine(A, k1) - *k2).norm(), 0.3);
    }
  }
}

TEST(MotionPrediction, HandPredictionIsTheProjectedTranslation) {
  CameraIntrinsics cam;
  cam.f = 200.0;
  cam.uc = 80.0;
  cam.vc = 60.0;
  const Vec3 p1(0.1, 0.05, 1.0), p2(0.12, 0.02, 0.8);
  const auto A = handMotionPrediction(p1, p2, cam);
  ASSERT_TRUE(A.has_value());
  // k2 − k1 = f (x2/z2 − x1/z1, y2/z2 − y1/z1) = 200 (0.15 − 0.1, 0.025 − 0.05).
  Mat23 expected;
  expected << 1, 0, 10.0, 0, 1, -5.0;
  EXPECT_TRUE(A->isApprox(expected, 1e-12)) << *A;
  EXPECT_FALSE(handMotionPrediction(Vec3(0, 0, -1), p2, cam).has_value());
  EXPECT_FALSE(handMotionPrediction(p1, Vec3(0, 0, NAN), cam).has_value());
}

TEST(MotionPrediction, EndpointErrorIsTheMeanDisplacementDifference) {
  Mat23 B = identityAffine();
  B(0, 2) = 0.3;
  B(1, 2) = -0.4;
  EXPECT_NEAR(affineEndpointError(identityAffine(), B, 40, 30), 0.5, 1e-12);
  EXPECT_EQ(affineEndpointError(B, B, 40, 30), 0.0);
}

}  // namespace
}  // namespace domo::vision
