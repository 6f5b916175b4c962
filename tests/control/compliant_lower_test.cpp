// CompliantLower (thesis §7.4): Kps = 0 and τ_bias = Jᵀ[0, 0, −f_z, 0, 0, 0].
#include "domo/control/compliant_lower.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"

namespace domo::control {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

TEST(CompliantLower, BiasTorqueIsJTransposeOfADownwardForceAndStiffnessIsZero) {
  for (body::Side side : {body::Side::right, body::Side::left}) {
    const body::ArmModel arm(domo(), side);
    CompliantLowerParams p;
    p.force = 5.0;
    CompliantLower lower(arm, p);
    const ArmVec q = (ArmVec() << 0.9, 0.3, 0.2, 1.4, 0.1, -0.3).finished();
    ASSERT_EQ(lower.start(q), Status::ok);
    const CompliantLower::Result r = lower.step(q);
    ASSERT_TRUE(r.ok());
    // independent: the whole-body model's Jacobian of the hand frame, and the torque of a point
    // force F at the hand about each joint axis, τ_i = (a_i × (p − o_i)) · F
    body::RobotData data(domo());
    VecX q29 = VecX::Zero(29);
    q29.segment<6>(static_cast<Eigen::Index>(body::armBegin(side))) = q;
    body::forwardKinematics(domo(), data, q29);
    body::Matrix6X J;
    body::chainJacobian(domo(), data, domo().armChain(side), J);
    const Vec3 F(0.0, 0.0, -5.0);
    const Vec3 hand = body::linkPose(data, domo().armChain(side).tip_link).translation();
    for (std::size_t i = 0; i < 6; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(r.command.joints[i].bias_torque, J.col(k).head<3>().dot(F), 1e-12);
      const int mj =
          domo().chain(side == body::Side::right ? body::kRightArmChain : body::kLeftArmChain).model_joints[i];
      const Vec3 a = data.joint_axes[static_cast<std::size_t>(mj)];
      const Vec3 o = data.link_poses[static_cast<std::size_t>(domo().joint(mj).child_link)].translation();
      EXPECT_NEAR(r.command.joints[i].bias_torque, a.cross(hand - o).dot(F), 1e-12);
      EXPECT_EQ(r.command.joints[i].stiffness, 0.0);  // Kps = 0: zero-gravity mode
      EXPECT_EQ(r.command.joints[i].angle, q[k]);
      EXPECT_EQ(r.command.joints[i].mode, actuation::JointMode::angle);
    }
    // the shoulder pitch works against lifting: a downward push with the arm forward needs a torque
    // that lowers the arm, i.e. opposite in sign to raising it (+pitch raises the arm forward)
    EXPECT_LT(r.command.joints[0].bias_torque, 0.0);
  }
}

TEST(CompliantLower, DampingAddsAViscousForceAgainstTheHandsVelocity) {
  const body::ArmModel arm(domo(), body::Side::right);
  CompliantLowerParams p;
  p.force = 4.0;
  p.damping = 60.0;
  CompliantLower lower(arm, p);
  const ArmVec q = (ArmVec() << 0.9, 0.3, 0.2, 1.4, 0.1, -0.3).finished();
  const ArmVec qd = (ArmVec() << -0.2, 0.1, 0.05, 0.3, 0.4, -0.2).finished();
  ASSERT_EQ(lower.start(q), Status::ok);
  const CompliantLower::Result r = lower.step(q, qd);
  ASSERT_TRUE(r.ok());
  Iso3 T;
  Mat6 J;
  arm.handPoseAndJacobian(q, T, J);
  const Vec3 v = J.topRows<3>() * qd;
  const Vec3 F = Vec3(0.0, 0.0, -4.0) - 60.0 * v;  // [0, 0, −f_z] − b·v
  for (std::size_t i = 0; i < 6; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_NEAR(r.command.joints[i].bias_torque, J.col(k).head<3>().dot(F), 1e-12);
    EXPECT_EQ(r.command.joints[i].stiffness, 0.0);
  }
  // At rest the damping adds nothing; a non-finite rate gives no command.
  const CompliantLower::Result still = lower.step(q, ArmVec::Zero());
  EXPECT_NEAR(still.command.joints[0].bias_torque, J.col(0).head<3>().dot(Vec3(0.0, 0.0, -4.0)), 1e-12);
  ArmVec bad = qd;
  bad[2] = std::nan("");
  EXPECT_FALSE(lower.step(q, bad).ok());
  p.damping = -1.0;
  EXPECT_THROW(CompliantLower(arm, p), std::invalid_argument);
}

TEST(CompliantLower, ReportsTheDescentAndTheMissingSurface) {
  const body::ArmModel arm(domo(), body::Side::right);
  CompliantLowerParams p;
  p.max_descent = 0.1;
  CompliantLower lower(arm, p);
  EXPECT_EQ(lower.step(ArmVec::Zero()).status, Status::invalid_input);  // not started
  const ArmVec q0 = (ArmVec() << 1.2, 0.2, 0.0, 0.8, 0.0, 0.0).finished();
  lower.start(q0);
  ArmVec q = q0;
  q[0] = 1.1;  // the arm drops a little
  CompliantLower::Result r = lower.step(q);
  EXPECT_NEAR(r.descent, arm.handPose(q0).translation().z() - arm.handPose(q).translation().z(), 1e-15);
  EXPECT_GT(r.descent, 0.0);
  EXPECT_EQ(r.phase, CompliantLower::Phase::lowering);
  q[0] = 0.6;  // a long way down: nothing was there
  r = lower.step(q);
  EXPECT_GT(r.descent, p.max_descent);
  EXPECT_EQ(r.phase, CompliantLower::Phase::no_surface);
  EXPECT_EQ(lower.step(ArmVec::Constant(NAN)).status, Status::invalid_input);
  CompliantLowerParams bad;
  bad.force = -1.0;
  EXPECT_THROW(CompliantLower(arm, bad), std::invalid_argument);
}

TEST(CompliantLower, StepDoesNotAllocate) {
  const body::ArmModel arm(domo(), body::Side::left);
  CompliantLower lower(arm);
  const ArmVec q = (ArmVec() << 1.0, 0.2, 0.0, 0.8, 0.0, 0.0).finished();
  lower.start(q);
  static_assert(noexcept(lower.step(q)));
  test::AllocationCounter count;
  double sink = 0.0;
  for (int k = 0; k < 100; ++k) sink += lower.step(q).command.joints[0].bias_torque;
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace domo::control
