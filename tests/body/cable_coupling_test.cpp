// Elbow–wrist cable coupling (thesis §4.3.1): C, its inverse and the torque map.
#include "domo/body/cable_coupling.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/random.hpp"

namespace domo::body {
namespace {

using ArmVec = CableCoupling::ArmVec;

TEST(CableCoupling, ElbowMotionMovesTheWristActuators) {
  const CableCoupling c(CableCouplingParams{0.8, 1.25});
  ArmVec q = ArmVec::Zero();
  q[3] = 0.5;  // elbow only, wrist joints held at zero
  const ArmVec qa = c.actuatorFromJoint(q);
  EXPECT_DOUBLE_EQ(qa[3], 0.5);
  EXPECT_DOUBLE_EQ(qa[4], 0.8 * 0.5);   // wrist-roll actuator must follow the elbow
  EXPECT_DOUBLE_EQ(qa[5], 1.25 * 0.5);  // wrist-pitch actuator
  EXPECT_DOUBLE_EQ(qa[0] + qa[1] + qa[2], 0.0);
  // an actuator that holds still while the elbow turns lets the wrist turn the other way
  ArmVec held = ArmVec::Zero();
  held[3] = 0.5;
  EXPECT_DOUBLE_EQ(c.jointFromActuator(held)[4], -0.4);
}

TEST(CableCoupling, RoundTripsAndConservesPower) {
  const CableCoupling c(CableCouplingParams{0.7, 1.3});
  EXPECT_LT((c.matrix() * c.inverse() - Mat6::Identity()).norm(), 1e-15);
  Rng rng(31);
  for (int t = 0; t < 50; ++t) {
    ArmVec q, qd, tau_a;
    for (int i = 0; i < 6; ++i) {
      q[i] = rng.uniform(-2, 2);
      qd[i] = rng.uniform(-2, 2);
      tau_a[i] = rng.uniform(-10, 10);
    }
    EXPECT_LT((c.jointFromActuator(c.actuatorFromJoint(q)) - q).norm(), 1e-14);
    EXPECT_LT((c.actuatorFromJoint(c.jointFromActuator(q)) - q).norm(), 1e-14);
    const ArmVec tau_j = c.jointTorqueFromActuator(tau_a);
    EXPECT_LT((c.actuatorTorqueFromJoint(tau_j) - tau_a).norm(), 1e-12);
    // virtual work: τ_aᵀ θ̇_a = τ_jᵀ θ̇_j
    EXPECT_NEAR(tau_a.dot(c.actuatorFromJoint(qd)), tau_j.dot(qd), 1e-12);
  }
}

TEST(CableCoupling, FullVectorMapsBothArmsAndPassesTheRestThrough) {
  const CableCoupling c;
  Rng rng(32);
  VecX q(29);
  for (Eigen::Index i = 0; i < 29; ++i) q[i] = rng.uniform(-1, 1);
  VecX qa(29), back(29);
  c.actuatorFromJoint(q, qa);
  EXPECT_LT((qa.segment<6>(0) - c.actuatorFromJoint(ArmVec(q.segment<6>(0)))).norm(), 1e-15);
  EXPECT_LT((qa.segment<6>(6) - c.actuatorFromJoint(ArmVec(q.segment<6>(6)))).norm(), 1e-15);
  EXPECT_EQ(qa.tail(17), q.tail(17));
  c.jointFromActuator(qa, back);
  EXPECT_LT((back - q).norm(), 1e-14);
  VecX inplace = q;
  test::AllocationCounter count;
  c.actuatorFromJoint(inplace, inplace);
  c.jointTorqueFromActuator(inplace, inplace);
  c.actuatorTorqueFromJoint(inplace, inplace);
  c.jointFromActuator(inplace, inplace);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_LT((inplace - q).norm(), 1e-13);
}

TEST(CableCoupling, TheModelCarriesItsCoupling) {
  RobotModelOptions opt;
  opt.cable_coupling.wrist_pitch_per_elbow = 0.6;
  const RobotModel m = RobotModel::loadDefault(opt);
  EXPECT_DOUBLE_EQ(m.cableCoupling().matrix()(5, 3), 0.6);
  EXPECT_DOUBLE_EQ(m.cableCoupling().matrix()(4, 3), CableCouplingParams{}.wrist_roll_per_elbow);
}

}  // namespace
}  // namespace domo::body
