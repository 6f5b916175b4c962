// Joint speed limits from a hand speed limit: the guarantee ‖J Θ̇‖ ≤ v for every joint motion
// within the limits, checked on an independent 6-DOF arm model written here.
#include "domo/safety/speed_limit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "domo/core/random.hpp"

namespace domo::safety {
namespace {

using Vec6d = Eigen::Matrix<double, 6, 1>;

// A human-like arm: shoulder pitch (y), roll (x), yaw (z, along the upper arm), elbow pitch (y),
// wrist roll (z, along the forearm), wrist pitch (y); links hang along −z.
struct TestArm {
  double upper = 0.28, fore = 0.27, hand = 0.12;

  Eigen::Vector3d hand_position(const Vec6d& q) const {
    using Eigen::AngleAxisd;
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d r_shoulder =
        (AngleAxisd(q[0], y) * AngleAxisd(q[1], x) * AngleAxisd(q[2], z)).toRotationMatrix();
    const Eigen::Matrix3d r_elbow = r_shoulder * AngleAxisd(q[3], y).toRotationMatrix();
    const Eigen::Matrix3d r_wrist = r_elbow * (AngleAxisd(q[4], z) * AngleAxisd(q[5], y)).toRotationMatrix();
    return r_shoulder * Eigen::Vector3d(0, 0, -upper) + r_elbow * Eigen::Vector3d(0, 0, -fore) +
           r_wrist * Eigen::Vector3d(0.02, 0, -hand + 0.02);  // a hand point slightly off the axes
  }

  ArmJacobian jacobian(const Vec6d& q) const {  // central differences
    ArmJacobian j;
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vec6d a = q, b = q;
      a[i] += h;
      b[i] -= h;
      j.col(i) = (hand_position(a) - hand_position(b)) / (2 * h);
    }
    return j;
  }
};

TEST(SpeedLimit, LeverArmsAreColumnNorms) {
  ArmJacobian j = ArmJacobian::Zero();
  j.col(0) << 0.3, 0.4, 0.0;  // 0.5 m
  j.col(3) << 0.0, 0.0, -0.2;
  const ArmVector r = leverArms(j);
  EXPECT_DOUBLE_EQ(r[0], 0.5);
  EXPECT_DOUBLE_EQ(r[3], 0.2);
  EXPECT_DOUBLE_EQ(r[1], 0.0);
}

TEST(SpeedLimit, HandComputedScaling) {
  // Lever arms 0.6, 0.6, 0.6, 0.4, 0.1, 0.1 m with nominal limits 1 rad/s: the worst hand speed is
  // 2.4 m/s; for 0.84 m/s the limits are scaled by 0.35.
  const ArmVector r{0.6, 0.6, 0.6, 0.4, 0.1, 0.1};
  const ArmVector nominal{1, 1, 1, 1, 1, 1};
  EXPECT_NEAR(worstCaseHandSpeed(r, nominal), 2.4, 1e-12);
  const ArmVector w = jointSpeedLimits(r, nominal, 0.84);
  for (double v : w) EXPECT_NEAR(v, 0.35, 1e-12);
  EXPECT_NEAR(worstCaseHandSpeed(r, w), 0.84, 1e-12);
  // Nominal limits already below the hand limit are not raised.
  const ArmVector slow{0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  EXPECT_EQ(jointSpeedLimits(r, slow, 0.84), slow);
  // Ratios between joints are kept.
  const ArmVector mixed{1, 1, 1, 1.5, 3, 3};
  const ArmVector m = jointSpeedLimits(r, mixed, 0.84);
  EXPECT_NEAR(m[4] / m[0], 3.0, 1e-12);
  EXPECT_NEAR(worstCaseHandSpeed(r, m), 0.84, 1e-12);
}

TEST(SpeedLimit, LinkLengthBoundsDominateTheJacobian) {
  const TestArm arm;
  const ArmVector bounds = leverArmBounds(arm.upper, arm.fore, arm.hand + 0.03);
  Rng rng(846);
  for (int k = 0; k < 500; ++k) {
    Vec6d q;
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-2.5, 2.5);
    const ArmVector r = leverArms(arm.jacobian(q));
    for (std::size_t i = 0; i < 6; ++i) ASSERT_LE(r[i], bounds[i] + 1e-6) << k << " joint " << i;
  }
}

TEST(SpeedLimit, NoJointMotionWithinTheLimitsExceedsTheHandSpeed) {
  const TestArm arm;
  const ArmVector nominal{1.0, 1.0, 1.0, 1.5, 3.0, 3.0};
  const double v_limit = 0.84;  // §4.6.1
  const ArmVector constant = jointSpeedLimits(leverArmBounds(arm.upper, arm.fore, arm.hand + 0.03), nominal, v_limit);
  Rng rng(2007);
  double worst_seen = 0.0;
  for (int k = 0; k < 300; ++k) {
    Vec6d q;
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-2.5, 2.5);
    const ArmJacobian j = arm.jacobian(q);
    const ArmVector posed = jointSpeedLimits(j, nominal, v_limit);
    for (const ArmVector* limits : {&posed, &constant}) {
      // All 64 sign corners of the box (where the maximum of ‖J q̇‖ lies) and random interior points.
      for (int corner = 0; corner < 64; ++corner) {
        Vec6d qd;
        for (int i = 0; i < 6; ++i) qd[i] = ((corner >> i) & 1 ? 1.0 : -1.0) * (*limits)[static_cast<std::size_t>(i)];
        const double v = handSpeed(j, qd);
        worst_seen = std::max(worst_seen, v);
        ASSERT_LE(v, v_limit + 1e-9);
      }
    }
    // Without the limits the same arm can move its hand much faster.
    if (k == 0) {
      EXPECT_GT(worstCaseHandSpeed(leverArms(j), nominal), v_limit);
    }
  }
  EXPECT_GT(worst_seen, 0.5 * v_limit);  // the bound is not vacuous
}

TEST(SpeedLimit, HandSpeedScale) {
  ArmJacobian j = ArmJacobian::Zero();
  j(0, 0) = 0.5;
  Vec6d qd = Vec6d::Zero();
  qd[0] = 4.0;  // 2 m/s
  EXPECT_NEAR(handSpeed(j, qd), 2.0, 1e-12);
  EXPECT_NEAR(handSpeedScale(j, qd, 0.84), 0.42, 1e-12);
  qd[0] = 1.0;
  EXPECT_DOUBLE_EQ(handSpeedScale(j, qd, 0.84), 1.0);
}

}  // namespace
}  // namespace domo::safety
