// The fixed-size one-arm fast path against the whole model, and its no-allocation guarantee.
#include "domo/body/arm_model.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/core/random.hpp"

namespace domo::body {
namespace {

const RobotModel& domo() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

VecX randomPosture(Rng& rng, const RobotModel& m) {
  VecX q(29);
  for (Eigen::Index i = 0; i < 29; ++i) q[i] = rng.uniform(m.lowerLimits()[i], m.upperLimits()[i]);
  return q;
}

class ArmVsModel : public ::testing::TestWithParam<Side> {};

TEST_P(ArmVsModel, KinematicsGravityAndInertiaEqualTheWholeModel) {
  const RobotModel& m = domo();
  const Side s = GetParam();
  const auto a0 = static_cast<Eigen::Index>(armBegin(s));
  const ArmModel::HandVec hand(0.3, 0.5, 0.7, 0.4);  // a reference grasp posture
  const ArmModel arm(m, s, hand);
  RobotData d(m);
  Rng rng(21);
  Matrix6X Jc;
  for (int trial = 0; trial < 20; ++trial) {
    VecX q = randomPosture(rng, m);
    q.segment<4>(static_cast<Eigen::Index>(handBegin(s))) = hand;
    const ArmModel::ArmVec qa = q.segment<6>(a0);
    forwardKinematics(m, d, q);
    Iso3 T;
    Mat6 J;
    arm.handPoseAndJacobian(qa, T, J);
    const Iso3& Tm = linkPose(d, m.armChain(s).tip_link);
    EXPECT_LT((T.matrix() - Tm.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    chainJacobian(m, d, m.armChain(s), Jc);
    EXPECT_LT((J - Jc).cwiseAbs().maxCoeff(), 1e-12);
    const VecX& G = computeGravityTorques(m, d);
    EXPECT_LT((arm.gravityTorques(qa) - G.segment<6>(a0)).cwiseAbs().maxCoeff(), 1e-10);
    const MatX& M = computeMassMatrix(m, d);
    EXPECT_LT((arm.massMatrix(qa) - M.block<6, 6>(a0, a0)).cwiseAbs().maxCoeff(), 1e-10);
    ArmModel::ArmVec qdd;
    for (Eigen::Index i = 0; i < 6; ++i) qdd[i] = rng.uniform(-3, 3);
    EXPECT_LT((arm.inverseDynamics(qa, qdd) - (arm.massMatrix(qa) * qdd + arm.gravityTorques(qa))).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(BothArms, ArmVsModel, ::testing::Values(Side::right, Side::left));

TEST(ArmModel, SwivelIkGeometry) {
  const ArmModel arm(domo(), Side::right);
  EXPECT_NEAR(arm.upperArmLength(), 0.28, 1e-12);
  EXPECT_NEAR(arm.forearmLength(), 0.27, 1e-12);
  EXPECT_LT((arm.shoulderCentre() - Vec3(0, -0.19, 0.42)).norm(), 1e-12);
  ArmModel::Kinematics k;
  arm.forwardKinematics(ArmModel::ArmVec(0.3, 0.2, -0.4, 1.1, 0.5, -0.3), k);
  EXPECT_NEAR((ArmModel::elbow(k) - arm.shoulderCentre()).norm(), 0.28, 1e-12);
  EXPECT_NEAR((ArmModel::wristCentre(k) - ArmModel::elbow(k)).norm(), 0.27, 1e-12);
  EXPECT_LT((ArmModel::wristCentre(k) - k.T_W_H.translation()).norm(), 1e-12);
}

TEST(ArmModel, MassesFollowFig4_12) {
  const ArmModel arm(domo(), Side::left);
  EXPECT_NEAR(arm.bodyMass(2), 1.2 + 1.2, 1e-12);     // bicep mb with the wrist actuators mw
  EXPECT_NEAR(arm.bodyMass(5), 0.45, 1e-12);          // the hand mh
  EXPECT_LT(arm.bodyMass(0) + arm.bodyMass(1), 0.2);  // shoulder actuators ms are in the torso
}

TEST(ArmModel, FastPathsDoNotAllocate) {
  const ArmModel arm(domo(), Side::right);
  const ArmModel::ArmVec q(0.3, 0.2, -0.4, 1.1, 0.5, -0.3), qdd(1, 2, 3, 4, 5, 6);
  Iso3 T;
  Mat6 J;
  ArmModel::ArmVec G, tau;
  Mat6 M;
  test::AllocationCounter count;
  arm.handPoseAndJacobian(q, T, J);
  G = arm.gravityTorques(q);
  M = arm.massMatrix(q);
  tau = arm.inverseDynamics(q, qdd);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(G.allFinite() && M.allFinite() && tau.allFinite() && J.allFinite());
}

}  // namespace
}  // namespace domo::body
