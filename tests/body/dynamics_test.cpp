// G(Θ), M(Θ) and τ = M(Θ)Θ̈ + G(Θ) of the whole model (thesis §4.3.2, §7.2.2, Fig. 4-12).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"

namespace domo::body {
namespace {

constexpr double kG = 9.81;

const RobotModel& domo() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

VecX randomPosture(Rng& rng, const RobotModel& m) {
  VecX q(29);
  for (Eigen::Index i = 0; i < 29; ++i) q[i] = rng.uniform(m.lowerLimits()[i], m.upperLimits()[i]);
  return q;
}

TEST(Gravity, EqualsTheGradientOfThePotentialEnergy) {
  const RobotModel& m = domo();
  RobotData d(m);
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = randomPosture(rng, m);
    forwardKinematics(m, d, q);
    const VecX G = computeGravityTorques(m, d);
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < 29; ++i) {
      VecX qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      forwardKinematics(m, d, qp);
      const double Up = potentialEnergy(m, d);
      forwardKinematics(m, d, qm);
      const double Um = potentialEnergy(m, d);
      EXPECT_NEAR(G[i], (Up - Um) / (2 * h), 1e-6) << kJointNames[static_cast<std::size_t>(i)];
    }
  }
}

// The right arm raised straight forward (shoulder pitch 90°), fingers open: every mass lies on the
// horizontal line through the shoulder except the thumb, which stands out of the palm sideways.
// Link masses and centres of mass from docs/body-model.md.
TEST(Gravity, HandComputedRightArmRaisedForward) {
  const RobotModel& m = domo();
  RobotData d(m);
  VecX q = VecX::Zero(29);
  q[index(Joint::right_shoulder_pitch)] = M_PI / 2;
  forwardKinematics(m, d, q);
  const VecX& G = computeGravityTorques(m, d);

  const double l1 = 0.28, l2 = 0.27;
  // Σ m·x along the hand's z_H, measured from the wrist centre
  const double hand_moment = 0.26 * 0.05                                       // palm
                             + 2 * 0.005 * 0.09                                // spread bases
                             + 2 * (0.03 * 0.11 + 0.02 * 0.145 + 0.01 * 0.17)  // fingers 1, 2
                             + (0.03 + 0.02 + 0.01) * 0.03;                    // thumb at z_H = 0.03
  const double hand_mass = 0.45;
  const double wrist_side = 0.1 * (l2 / 2) + 0.05 * l2 + hand_mass * l2 + hand_moment;  // about the elbow
  const double pitch = 2.4 * (l1 / 2) + 0.1 * (l1 + l2 / 2) + 0.05 * (l1 + l2) + hand_mass * (l1 + l2) + hand_moment;
  EXPECT_NEAR(G[index(Joint::right_shoulder_pitch)], kG * pitch, 1e-9);
  EXPECT_NEAR(G[index(Joint::right_elbow_pitch)], kG * wrist_side, 1e-9);
  EXPECT_NEAR(G[index(Joint::right_shoulder_roll)], 0.0, 1e-12);  // roll axis is vertical here
  // yaw about the (horizontal) upper-arm axis lowers the thumb, which stands out at +y
  const double thumb_side = 0.03 * 0.035 + 0.02 * 0.07 + 0.01 * 0.095;
  EXPECT_NEAR(G[index(Joint::right_shoulder_yaw)], -kG * thumb_side, 1e-9);
  // the left arm hangs: no torque on its pitch; the hanging arm is in equilibrium
  EXPECT_NEAR(G[index(Joint::left_shoulder_pitch)], 0.0, 1e-12);
  EXPECT_NEAR(G[index(Joint::left_elbow_pitch)], 0.0, 1e-12);
}

TEST(MassMatrix, IsSymmetricPositiveDefinite) {
  const RobotModel& m = domo();
  RobotData d(m);
  Rng rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    forwardKinematics(m, d, randomPosture(rng, m));
    const MatX& M = computeMassMatrix(m, d);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::SelfAdjointEigenSolver<MatX> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
}

// ½ q̇ᵀ M q̇ against the kinetic energy of the links from finite-difference twists.
TEST(MassMatrix, IsConsistentWithTheKineticEnergy) {
  const RobotModel& m = domo();
  RobotData d(m), dp(m), dm(m);
  Rng rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = randomPosture(rng, m);
    VecX qd(29);
    for (Eigen::Index i = 0; i < 29; ++i) qd[i] = rng.uniform(-1.0, 1.0);
    const double h = 1e-6;
    forwardKinematics(m, d, q);
    forwardKinematics(m, dp, q + h * qd);
    forwardKinematics(m, dm, q - h * qd);
    double T = 0.0;
    for (std::size_t l = 0; l < m.links().size(); ++l) {
      const LinkInfo& li = m.links()[l];
      const Vec3 v = (dp.link_poses[l] * li.com - dm.link_poses[l] * li.com) / (2 * h);
      const Vec3 w = rotationLog(dp.link_poses[l].linear() * dm.link_poses[l].linear().transpose()) / (2 * h);
      const Mat3& R = d.link_poses[l].linear();
      T += 0.5 * li.mass * v.squaredNorm() + 0.5 * w.dot(R * li.inertia * R.transpose() * w);
    }
    const MatX& M = computeMassMatrix(m, d);
    EXPECT_NEAR(0.5 * qd.dot(M * qd), T, 1e-7 * (1.0 + T));
  }
}

// Fig. 4-12: "a point mass model estimates Domo's manipulator inertia as I_link = 0.24 kg m²"
// with the arm outstretched. Our links put mb + mw at mid upper arm and mh at the hand.
TEST(MassMatrix, OutstretchedArmInertiaMatchesFig4_12) {
  const RobotModel& m = domo();
  RobotData d(m);
  VecX q = VecX::Zero(29);
  q[index(Joint::right_shoulder_pitch)] = M_PI / 2;
  forwardKinematics(m, d, q);
  const double I = computeMassMatrix(m, d)(index(Joint::right_shoulder_pitch), index(Joint::right_shoulder_pitch));
  EXPECT_NEAR(I, 0.24, 0.03) << "outstretched-arm inertia about the shoulder pitch axis";
}

TEST(InverseDynamics, IsMTimesAccelerationPlusGravity) {
  const RobotModel& m = domo();
  RobotData d(m);
  Rng rng(14);
  const VecX q = randomPosture(rng, m);
  VecX qdd(29);
  for (Eigen::Index i = 0; i < 29; ++i) qdd[i] = rng.uniform(-2.0, 2.0);
  forwardKinematics(m, d, q);
  const VecX tau = inverseDynamics(m, d, qdd);
  const VecX G = computeGravityTorques(m, d);
  const MatX M = computeMassMatrix(m, d);
  EXPECT_LT((tau - (M * qdd + G)).norm(), 1e-12);
  // at rest (Θ̈ = 0) only gravity is left
  EXPECT_LT((inverseDynamics(m, d, VecX::Zero(29)) - G).norm(), 1e-14);
  EXPECT_THROW(inverseDynamics(m, d, VecX::Zero(6)), std::invalid_argument);
}

TEST(WholeModel, AlgorithmsDoNotAllocateAfterConstruction) {
  const RobotModel& m = domo();
  RobotData d(m);
  Matrix6X J(6, 29);
  Rng rng(15);
  const VecX q = randomPosture(rng, m);
  const VecX qdd = VecX::Constant(29, 0.5);
  const int hand = m.linkIndex("right_hand");
  const Chain& arm = m.armChain(Side::right);
  Matrix6X Jc(6, 6);
  test::AllocationCounter count;
  forwardKinematics(m, d, q);
  linkJacobian(m, d, hand, J);
  chainJacobian(m, d, arm, Jc);
  computeGravityTorques(m, d);
  computeMassMatrix(m, d);
  inverseDynamics(m, d, qdd);
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::body
