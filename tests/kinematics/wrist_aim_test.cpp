// WristAim: the 2-DOF wrist points a hand axis along a direction (thesis §9.2.1 caveat, §10.2.1).
#include "domo/kinematics/wrist_aim.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/random.hpp"

namespace domo::kinematics {
namespace {

using ArmVec = body::ArmModel::ArmVec;

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

class WristAimArm : public ::testing::TestWithParam<body::Side> {};

TEST_P(WristAimArm, PointsTheHandAxisAlongReachableDirections) {
  const body::ArmModel arm(domo(), GetParam());
  const WristAim aim(arm);
  Rng rng(4320);
  for (int t = 0; t < 2000; ++t) {
    ArmVec q;
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(arm.lowerLimits()[i], arm.upperLimits()[i]);
    const Vec3 axis = t % 2 ? kPalmNormal_H : kFingerAxis_H;
    // a direction the wrist can reach: the axis at a random wrist posture
    const Vec3 d = arm.handPose(q).linear() * axis;
    const WristAimResult r = aim.aim(q, axis, d, Vec2::Zero());
    ASSERT_TRUE(r.valid);
    EXPECT_TRUE(r.exact);
    ArmVec qa = q;
    qa.tail<2>() = r.angles;
    EXPECT_LT((arm.handPose(qa).linear() * axis - d).norm(), 1e-9);
    EXPECT_LT(r.error, 1e-6);
    EXPECT_EQ(r.limit_violations, 0) << "the solution inside the limits exists and is preferred";
  }
}

TEST_P(WristAimArm, ReportsLimitsAndTheClampedResidualOfADirectionPastTheStops) {
  const body::ArmModel arm(domo(), GetParam());
  const WristAim aim(arm);
  const ArmVec q = (ArmVec() << 0.8, 0.2, 0.1, 1.2, 0.0, 0.0).finished();
  // the fingers pointing back along the forearm need a wrist pitch of π, past the ±1 rad stops
  body::ArmModel::Kinematics k;
  arm.forwardKinematics(q, k);
  const Vec3 back = (body::ArmModel::elbow(k) - body::ArmModel::wristCentre(k)).normalized();
  const WristAimResult r = aim.aim(q, kFingerAxis_H, back, Vec2::Zero());
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.exact);
  EXPECT_LT(r.error, 1e-6);
  EXPECT_TRUE(r.limit_violations & 2u);
  EXPECT_NEAR(std::abs(r.angles[1]), M_PI, 1e-6);
  EXPECT_LE(std::abs(r.clamped[1]), arm.upperLimits()[5] + 1e-15);
  EXPECT_GT(r.clamped_error, 1.0);
  ArmVec qa = q;
  qa.tail<2>() = r.clamped;
  const double achieved = std::acos(std::clamp((arm.handPose(qa).linear() * kFingerAxis_H).dot(back), -1.0, 1.0));
  EXPECT_NEAR(achieved, r.clamped_error, 1e-9);
}

TEST(TwoAxisSubproblem, ReportsTheResidualOutsideTheReachableCone) {
  // axes 45° apart: rotating z about (x+z)/√2 then about z reaches only directions within 90° of z
  const Vec3 w1 = Vec3::UnitZ(), w2 = Vec3(1, 0, 1).normalized();
  const Vec3 p = Vec3::UnitZ();
  const Vec3 reachable = Vec3(1, 0, 0);
  const TwoAxisSolution a = rotationAnglesAbout(w1, w2, p, reachable);
  EXPECT_TRUE(a.exact);
  EXPECT_LT((axisAngle(w1, a.theta1[0]) * axisAngle(w2, a.theta2[0]) * p - reachable).norm(), 1e-12);
  EXPECT_LT((axisAngle(w1, a.theta1[1]) * axisAngle(w2, a.theta2[1]) * p - reachable).norm(), 1e-12);
  const TwoAxisSolution b = rotationAnglesAbout(w1, w2, p, -Vec3::UnitZ());
  EXPECT_FALSE(b.exact);
  EXPECT_GT(b.residual, 0.1);
}

INSTANTIATE_TEST_SUITE_P(BothArms, WristAimArm, ::testing::Values(body::Side::right, body::Side::left),
                         [](const auto& info) { return std::string(body::sideName(info.param)); });

TEST(WristAim, RejectsInvalidInputAndDoesNotAllocate) {
  const body::ArmModel arm(domo(), body::Side::right);
  const WristAim aim(arm);
  const ArmVec q = ArmVec::Zero();
  EXPECT_FALSE(aim.aim(q, kPalmNormal_H, Vec3::Zero(), Vec2::Zero()).valid);
  EXPECT_FALSE(aim.aim(q, kPalmNormal_H, Vec3(NAN, 0, 0), Vec2::Zero()).valid);
  const Vec3 d = Vec3::UnitX();
  const Vec2 c = Vec2::Zero();
  static_assert(noexcept(aim.aim(q, kPalmNormal_H, d, c)));
  test::AllocationCounter count;
  double sink = 0.0;
  for (int i = 0; i < 100; ++i) sink += aim.aim(q, kPalmNormal_H, Vec3(1.0, 0.01 * i, 0.2), c).angles.sum();
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace domo::kinematics
