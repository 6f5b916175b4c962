// Virtual springs and TipPose (thesis §9.2.1) on the arms of data/domo.urdf: the spring wrench of
// Eq. 9.8 (and Eq. 9.9, the same function on the palm), its re-expression in {W} of Eq. 9.10, and
// the Jacobian-transpose step Δθ = σ Jᵀ f^W. M(R, t) of Eq. 9.6 and P(t) of Eq. 9.7: tests/core.
#include "domo/control/virtual_spring.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/random.hpp"

namespace domo::control {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

TEST(VirtualSpring, WrenchOfEq98ByHand) {
  Vec6 K;
  K << 2, 2, 2, 3, 3, 3;
  const Vec3 p(0.1, 0.0, 0.2), target(0.3, 0.1, 0.2);
  // Δ = (0.2, 0.1, 0); force K_f Δ = (0.4, 0.2, 0); moment K_m (p × Δ) = 3 (−0.02, 0.04, 0.01)
  const Vec6 f = springWrench(K, p, target);
  Vec6 expected;
  expected << 0.4, 0.2, 0.0, -0.06, 0.12, 0.03;
  EXPECT_LT((f - expected).norm(), 1e-15);
  // a spring at the {H} origin produces no moment
  EXPECT_LT(springWrench(K, Vec3::Zero(), target).tail<3>().norm(), 1e-15);
}

TEST(VirtualSpring, WrenchInWorldOfEq910ByHand) {
  Vec6 fH;
  fH << 1, 0, 0, 0, 0, 1;
  const Vec6 fW = handWrenchInWorld(rotZ(M_PI / 2), fH);  // {H} turned 90° about z in {W}
  Vec6 expected;
  expected << 0, 1, 0, 0, 0, 1;
  EXPECT_LT((fW - expected).norm(), 1e-15);
  // the spring object: target given in {W}
  VirtualSpring s;
  s.point_H = Vec3(0.0, 0.0, 0.1);
  Iso3 T = Iso3::Identity();
  T.linear() = rotX(0.3);
  T.translation() = Vec3(0.2, -0.1, 0.4);
  const Vec3 target_W(0.25, -0.05, 0.3);
  EXPECT_LT((s.wrench(T, target_W) - springWrench(s.stiffness, s.point_H, T.inverse() * target_W)).norm(), 1e-15);
}

TEST(VirtualSpring, JacobianTransposeStepDoesTheVirtualWork) {
  // τ = Jᵀ f is the torque whose work on any small joint motion equals the wrench's work on the
  // hand: τ·δq = f·δx + m·δα, with δx, δα from forward kinematics by finite differences.
  const body::ArmModel arm(domo(), body::Side::right);
  Rng rng(9201);
  for (int t = 0; t < 50; ++t) {
    ArmVec q;
    for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(arm.lowerLimits()[i], arm.upperLimits()[i]);
    Vec6 f;
    for (Eigen::Index i = 0; i < 6; ++i) f[i] = rng.normal();
    Iso3 T;
    Mat6 J;
    arm.handPoseAndJacobian(q, T, J);
    const ArmVec tau = jacobianTransposeStep(J, f, 1.0);
    for (Eigen::Index j = 0; j < 6; ++j) {
      const double h = 1e-6;
      ArmVec qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Iso3 Tp = arm.handPose(qp), Tm = arm.handPose(qm);
      const Vec3 dx = (Tp.translation() - Tm.translation()) / (2 * h);
      const Vec3 da = rotationLog(Tp.linear() * Tm.linear().transpose()) / (2 * h);
      EXPECT_NEAR(tau[j], f.head<3>().dot(dx) + f.tail<3>().dot(da), 1e-6);
    }
  }
}

class TipPoseArm : public ::testing::TestWithParam<body::Side> {};

TEST_P(TipPoseArm, DrivesTheTipAndPalmToTheirTargets) {
  const body::ArmModel arm(domo(), GetParam());
  const TipPose tip(arm);
  Rng rng(9202);
  int converged = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    // a reachable goal: tip and palm targets from a posture; the controller starts near it, as
    // the thesis assumes (and must, with a 2-DOF wrist)
    ArmVec goal;
    for (Eigen::Index i = 0; i < 6; ++i) {
      const double lo = arm.lowerLimits()[i], hi = arm.upperLimits()[i];
      goal[i] = rng.uniform(lo + 0.25 * (hi - lo), hi - 0.25 * (hi - lo));
    }
    TipPoseTargets tg;
    tg.tip_H = Vec3(0.02, 0.0, 0.18);  // a tool tip 18 cm past the wrist, beyond the fingers
    tg.palm_H = Vec3(0.015, 0.0, 0.05);
    const Iso3 T = arm.handPose(goal);
    tg.tip_target_W = T * tg.tip_H;
    tg.palm_target_W = T * tg.palm_H;
    ArmVec q = goal;
    for (Eigen::Index i = 0; i < 6; ++i) q[i] += rng.uniform(-0.15, 0.15);
    TipPoseResult r;
    for (int k = 0; k < 3000; ++k) {
      r = tip.step(q, tg);
      ASSERT_TRUE(r.ok());
      q = r.q_next;
    }
    r = tip.step(q, tg);
    converged += r.tip_error < 1e-3 && r.palm_error < 1e-3;
  }
  EXPECT_GE(converged, trials - 1);
}

INSTANTIATE_TEST_SUITE_P(BothArms, TipPoseArm, ::testing::Values(body::Side::right, body::Side::left),
                         [](const auto& info) { return std::string(body::sideName(info.param)); });

TEST(TipPose, TipSpringAloneMovesTheTipStraightToTheTarget) {
  const body::ArmModel arm(domo(), body::Side::right);
  TipPoseParams p;
  p.palm_stiffness.setZero();
  const TipPose tip(arm, p);
  const ArmVec q0 = (ArmVec() << 0.8, 0.3, 0.1, 1.2, 0.1, -0.2).finished();
  TipPoseTargets tg;
  tg.tip_H = Vec3(0.0, 0.0, 0.15);
  tg.palm_H = Vec3::Zero();
  const Vec3 start = arm.handPose(q0) * tg.tip_H;
  tg.tip_target_W = start + Vec3(0.05, -0.03, 0.04);
  tg.palm_target_W = Vec3(5, 5, 5);  // ignored: zero palm stiffness
  ArmVec q = q0;
  TipPoseResult r = tip.step(q, tg);
  // the first step moves the tip toward the target (Jᵀ is a descent direction of the spring energy)
  const Vec3 moved = arm.handPose(r.q_next) * tg.tip_H - start;
  EXPECT_GT(moved.dot(tg.tip_target_W - start), 0.0);
  EXPECT_LT(r.palm_wrench_H.norm(), 1e-15);
  for (int k = 0; k < 2000; ++k) q = tip.step(q, tg).q_next;
  EXPECT_LT((arm.handPose(q) * tg.tip_H - tg.tip_target_W).norm(), 1e-3);
}

TEST(TipPose, LimitsTheStepAndRejectsBadInput) {
  const body::ArmModel arm(domo(), body::Side::left);
  TipPoseParams p;
  p.tip_stiffness.setConstant(1e6);
  const TipPose tip(arm, p);
  const ArmVec q = (ArmVec() << 0.5, 0.3, 0.0, 1.0, 0.0, 0.0).finished();
  TipPoseTargets tg;
  tg.tip_H = Vec3(0, 0, 0.1);
  tg.tip_target_W = arm.handPose(q) * tg.tip_H + Vec3(0.2, 0, 0);
  tg.palm_target_W = arm.handPose(q) * tg.palm_H;
  const TipPoseResult r = tip.step(q, tg);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.limited);
  EXPECT_LE(r.delta.cwiseAbs().maxCoeff(), p.max_step + 1e-15);
  tg.tip_target_W.x() = NAN;
  const TipPoseResult bad = tip.step(q, tg);
  EXPECT_EQ(bad.status, Status::invalid_input);
  EXPECT_EQ(bad.q_next, q);
  EXPECT_EQ(bad.delta, ArmVec::Zero());
  TipPoseParams neg;
  neg.sigma = -1.0;
  EXPECT_THROW(TipPose(arm, neg), std::invalid_argument);
}

TEST(TipPose, StepDoesNotAllocate) {
  const body::ArmModel arm(domo(), body::Side::right);
  const TipPose tip(arm);
  ArmVec q = (ArmVec() << 0.8, 0.3, 0.1, 1.2, 0.1, -0.2).finished();
  TipPoseTargets tg;
  tg.tip_H = Vec3(0, 0, 0.15);
  tg.tip_target_W = arm.handPose(q) * tg.tip_H + Vec3(0.02, 0.0, 0.0);
  tg.palm_target_W = arm.handPose(q) * tg.palm_H;
  static_assert(noexcept(tip.step(q, tg)));
  test::AllocationCounter count;
  for (int k = 0; k < 100; ++k) q = tip.step(q, tg).q_next;
  const Vec3 f(0, 0, 1);
  const ArmVec b = forceBias(arm, q, Vec3::Zero(), f, 0.01);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(b.allFinite());
}

}  // namespace
}  // namespace domo::control
