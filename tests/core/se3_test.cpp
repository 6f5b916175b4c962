#include "domo/core/se3.hpp"

#include <gtest/gtest.h>

#include "domo/core/random.hpp"

namespace domo {
namespace {

TEST(CrossMatrix, MatchesHandComputedEq97) {
  // P(t) for t = (1, 2, 3), written out by hand from Eq. 9.7.
  Mat3 expected;
  expected << 0, -3, 2, 3, 0, -1, -2, 1, 0;
  EXPECT_TRUE(crossMatrix(Vec3(1, 2, 3)).isApprox(expected));
}

TEST(CrossMatrix, IsTheCrossProduct) {
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    const Vec3 t = rng.normal3(1.0), v = rng.normal3(1.0);
    EXPECT_TRUE((crossMatrix(t) * v).isApprox(t.cross(v), 1e-12));
    EXPECT_TRUE(crossVector(crossMatrix(t)).isApprox(t, 1e-12));
  }
}

TEST(ForceMomentTransform, PureTranslationAddsLeverArmMoment) {
  // A 10 N force along x applied 0.5 m along y from {A}'s origin: moment about {A} is
  // t × f = (0, 0.5, 0) × (10, 0, 0) = (0, 0, -5) N·m.
  Vec6 wrench_B;
  wrench_B << 10, 0, 0, 0, 0, 0;
  const Vec6 wrench_A = forceMomentTransform(Mat3::Identity(), Vec3(0, 0.5, 0)) * wrench_B;
  Vec6 expected;
  expected << 10, 0, 0, 0, 0, -5;
  EXPECT_TRUE(wrench_A.isApprox(expected));
}

TEST(ForceMomentTransform, AgreesWithIndependentWrenchTransform) {
  // Independent statement: f_A = R f_B, m_A = R m_B + t × (R f_B).
  Rng rng(11);
  for (int i = 0; i < 100; ++i) {
    const Mat3 R = rotationAbout(rng.unitVector(), rng.uniform(-M_PI, M_PI));
    const Vec3 t = rng.normal3(0.3);
    Vec6 w;
    w << rng.normal3(1.0), rng.normal3(1.0);
    const Vec6 out = forceMomentTransform(makeTransform(R, t)) * w;
    const Vec3 f = R * w.head<3>();
    const Vec3 m = R * w.tail<3>() + t.cross(f);
    EXPECT_TRUE(out.head<3>().isApprox(f, 1e-12));
    EXPECT_TRUE(out.tail<3>().isApprox(m, 1e-12));
  }
}

TEST(ForceMomentTransform, ComposesLikeTransforms) {
  Rng rng(3);
  const Iso3 T_A_B = makeTransform(rotationAbout(rng.unitVector(), 0.7), rng.normal3(0.2));
  const Iso3 T_B_C = makeTransform(rotationAbout(rng.unitVector(), -1.1), rng.normal3(0.2));
  const Mat6 lhs = forceMomentTransform(T_A_B * T_B_C);
  const Mat6 rhs = forceMomentTransform(T_A_B) * forceMomentTransform(T_B_C);
  EXPECT_TRUE(lhs.isApprox(rhs, 1e-12));
}

TEST(Rotations, RpyMatchesUrdfConvention) {
  // URDF rpy = (0, 0, π/2) maps x to y.
  EXPECT_TRUE((rotationFromRpy(0, 0, M_PI / 2) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  // rpy = (π/2, 0, 0) maps y to z.
  EXPECT_TRUE((rotationFromRpy(M_PI / 2, 0, 0) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_NEAR(rotationDistance(rotZ(0.3), rotZ(-0.2)), 0.5, 1e-12);
  EXPECT_TRUE(rotationLog(rotY(0.4)).isApprox(Vec3(0, 0.4, 0), 1e-12));
}

TEST(WrapAngle, StaysInHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace domo
