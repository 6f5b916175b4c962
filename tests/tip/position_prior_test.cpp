// The support prior p(x_t) of Eq. 9.5 (§9.1.3).
#include "domo/tip/position_prior.hpp"

#include <gtest/gtest.h>

namespace domo::tip {
namespace {

TEST(PositionPrior, UniformWithinHalfAMetreOfTheHand) {
  PositionPriorParams p;  // 0.5 m
  p.softness = 1e-3;
  EXPECT_EQ(logPositionPrior(p, Vec3(0.1, 0.2, 0.3)), 0.0);
  EXPECT_EQ(logPositionPrior(p, Vec3(0.0, 0.4999, 0.0)), 0.0);
  // 2 mm beyond: −½ (2/1)² = −2; 1 cm beyond: −50.
  EXPECT_NEAR(logPositionPrior(p, Vec3(0.0, 0.502, 0.0)), -2.0, 1e-9);
  EXPECT_NEAR(logPositionPrior(p, Vec3(0.51, 0.0, 0.0)), -50.0, 1e-9);
}

TEST(PositionPrior, ApproximatelyZeroInsideTheBody) {
  PositionPriorParams p;
  p.softness = 1e-3;
  p.body.push_back({Vec3(0, 0, 0), Vec3(0.1, 0, 0), 0.04});              // a palm capsule along x
  EXPECT_EQ(logPositionPrior(p, Vec3(0.05, 0.05, 0.0)), 0.0);            // 1 cm outside
  EXPECT_NEAR(supportViolation(p, Vec3(0.05, 0.03, 0.0)), 0.01, 1e-12);  // 1 cm deep
  EXPECT_NEAR(logPositionPrior(p, Vec3(0.05, 0.03, 0.0)), -50.0, 1e-9);
  EXPECT_NEAR(supportViolation(p, Vec3(0.12, 0.0, 0.0)), 0.02, 1e-12);  // beyond the end cap
  // Two violated constraints add in quadrature.
  p.body.push_back({Vec3(0.05, 0.0, 0.0), Vec3(0.05, 0.0, 0.0), 0.035});
  EXPECT_NEAR(supportViolation(p, Vec3(0.05, 0.03, 0.0)), std::sqrt(0.01 * 0.01 + 0.005 * 0.005), 1e-12);
}

TEST(PositionPrior, ValidatesItsParameters) {
  PositionPriorParams p;
  p.max_distance = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.softness = -1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.body.push_back({Vec3::Zero(), Vec3::Zero(), -0.1});
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace domo::tip
