// Whole-model forward kinematics and Jacobians against hand-computed postures and finite
// differences (thesis §4.1, Fig. 4-1, Fig. 4-2). Dimensions: docs/body-model.md.
#include "domo/body/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "domo/core/random.hpp"
#include "domo/core/se3.hpp"

namespace domo::body {
namespace {

// Dimensions of data/domo.urdf (docs/body-model.md, "Dimensions").
constexpr double kShoulderY = 0.19, kShoulderZ = 0.42, kL1 = 0.28, kL2 = 0.27;
constexpr double kNeckZ = 0.46, kNeckUj = 0.03, kNeckLen = 0.12, kEyeX = 0.07, kEyeZ = 0.05;
constexpr double kBaseline = 0.10, kFocalX = 0.025;

const RobotModel& domo() {
  static const RobotModel m = RobotModel::loadDefault();
  return m;
}

VecX zeros() { return VecX::Zero(29); }

VecX randomPosture(Rng& rng, const RobotModel& m) {
  VecX q(29);
  for (Eigen::Index i = 0; i < 29; ++i) q[i] = rng.uniform(m.lowerLimits()[i], m.upperLimits()[i]);
  return q;
}

void expectNear(const Vec3& a, const Vec3& b, double tol, const char* what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": got " << a.transpose() << ", expected " << b.transpose();
}

class Fk : public ::testing::Test {
 protected:
  const RobotModel& m = domo();
  RobotData d{domo()};
  const Iso3& pose(const char* link) { return framePose(m, d, link); }
};

TEST_F(Fk, RestPostureArmsHangWithPalmsTowardTheBody) {
  forwardKinematics(m, d, zeros());
  expectNear(pose("right_hand").translation(), Vec3(0, -kShoulderY, kShoulderZ - kL1 - kL2), 1e-12, "right wrist");
  expectNear(pose("left_hand").translation(), Vec3(0, kShoulderY, kShoulderZ - kL1 - kL2), 1e-12, "left wrist");
  const Mat3& R = pose("right_hand").linear();
  expectNear(R.col(2), Vec3(0, 0, -1), 1e-12, "right z_H toward the fingers (down)");
  expectNear(R.col(0), Vec3(0, 1, 0), 1e-12, "right x_H out of the palm (toward the body)");
  const Mat3& L = pose("left_hand").linear();
  expectNear(L.col(2), Vec3(0, 0, -1), 1e-12, "left z_H");
  expectNear(L.col(0), Vec3(0, -1, 0), 1e-12, "left x_H");
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(L.determinant(), 1.0, 1e-12);
}

TEST_F(Fk, SingleJointPosturesOfTheRightArm) {
  const double elbow_z = kShoulderZ - kL1;
  VecX q = zeros();
  q[index(Joint::right_elbow_pitch)] = M_PI / 2;  // forearm forward
  forwardKinematics(m, d, q);
  expectNear(pose("right_hand").translation(), Vec3(kL2, -kShoulderY, elbow_z), 1e-12, "elbow 90");
  expectNear(pose("right_hand").linear().col(2), Vec3(1, 0, 0), 1e-12, "z_H forward");

  q = zeros();
  q[index(Joint::right_shoulder_pitch)] = M_PI / 2;  // arm raised forward
  forwardKinematics(m, d, q);
  expectNear(pose("right_hand").translation(), Vec3(kL1 + kL2, -kShoulderY, kShoulderZ), 1e-12, "pitch 90");

  q = zeros();
  q[index(Joint::right_shoulder_roll)] = M_PI / 2;  // arm abducted sideways
  forwardKinematics(m, d, q);
  expectNear(pose("right_hand").translation(), Vec3(0, -kShoulderY - kL1 - kL2, kShoulderZ), 1e-12, "roll 90");

  q = zeros();
  q[index(Joint::right_elbow_pitch)] = M_PI / 2;
  q[index(Joint::right_shoulder_yaw)] = M_PI / 2;  // forearm swings inward, across the belly
  forwardKinematics(m, d, q);
  expectNear(pose("right_hand").translation(), Vec3(0, -kShoulderY + kL2, elbow_z), 1e-12, "yaw 90");

  q = zeros();
  q[index(Joint::right_wrist_pitch)] = 0.4;  // the hand bends toward the palm (+y for the right hand)
  forwardKinematics(m, d, q);
  expectNear(pose("right_hand").linear().col(2), Vec3(0, std::sin(0.4), -std::cos(0.4)), 1e-12, "wrist pitch");
  expectNear(pose("right_hand").translation(), Vec3(0, -kShoulderY, kShoulderZ - kL1 - kL2), 1e-12,
             "wrist pitch turns about the wrist centre");
}

TEST_F(Fk, TheLeftArmMirrorsTheRightArm) {
  Rng rng(7);
  const Mat3 Mir = Vec3(1, -1, 1).asDiagonal();
  for (int trial = 0; trial < 20; ++trial) {
    VecX q = randomPosture(rng, m);
    q.segment<6>(6) = q.segment<6>(0);
    q.segment<4>(16) = q.segment<4>(12);
    forwardKinematics(m, d, q);
    for (const char* part : {"hand", "forearm", "upper_arm", "finger0_distal", "finger1_distal", "finger2_distal"}) {
      const Iso3& R = pose((std::string("right_") + part).c_str());
      const Iso3& L = pose((std::string("left_") + part).c_str());
      expectNear(L.translation(), Mir * R.translation(), 1e-12, part);
    }
  }
}

TEST_F(Fk, SphericalShoulderAndWristCentre) {
  // pitch, roll, yaw axes meet at one shoulder centre; wrist roll and pitch meet at {H}'s origin
  Rng rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    forwardKinematics(m, d, randomPosture(rng, m));
    for (Side s : {Side::right, Side::left}) {
      const Chain& c = m.armChain(s);
      const auto origin = [&](int i) {
        return d.link_poses[static_cast<std::size_t>(m.joint(c.model_joints[static_cast<std::size_t>(i)]).child_link)]
            .translation();
      };
      expectNear(origin(0), Vec3(0, s == Side::right ? -kShoulderY : kShoulderY, kShoulderZ), 1e-12, "shoulder");
      expectNear(origin(1), origin(0), 1e-12, "roll at the shoulder centre");
      expectNear(origin(2), origin(0), 1e-12, "yaw at the shoulder centre");
      EXPECT_NEAR((origin(3) - origin(0)).norm(), kL1, 1e-12);
      EXPECT_NEAR((origin(4) - origin(3)).norm(), kL2, 1e-12);
      expectNear(origin(5), origin(4), 1e-12, "wrist pitch at the wrist centre");
      expectNear(d.link_poses[static_cast<std::size_t>(c.tip_link)].translation(), origin(4), 1e-12, "{H} origin");
      // the yaw axis is the upper-arm axis, the wrist-roll axis the forearm axis
      const Vec3 upper = (origin(3) - origin(0)).normalized();
      const Vec3 fore = (origin(4) - origin(3)).normalized();
      EXPECT_NEAR(std::abs(d.joint_axes[static_cast<std::size_t>(c.model_joints[2])].dot(upper)), 1.0, 1e-12);
      EXPECT_NEAR(std::abs(d.joint_axes[static_cast<std::size_t>(c.model_joints[4])].dot(fore)), 1.0, 1e-12);
    }
  }
}

TEST_F(Fk, CameraFramesFollowFig4_2) {
  forwardKinematics(m, d, zeros());
  const double z = kNeckZ + kNeckUj + kNeckLen + kEyeZ;
  expectNear(pose("right_camera").translation(), Vec3(kEyeX + kFocalX, -kBaseline / 2, z), 1e-12, "right focal point");
  expectNear(pose("left_camera").translation(), Vec3(kEyeX + kFocalX, kBaseline / 2, z), 1e-12, "left focal point");
  const Mat3& C = pose("right_camera").linear();
  expectNear(C.col(2), Vec3(1, 0, 0), 1e-12, "optical axis forward");
  expectNear(C.col(0), Vec3(0, -1, 0), 1e-12, "image x to the right");
  expectNear(C.col(1), Vec3(0, 0, -1), 1e-12, "image y down");

  VecX q = zeros();
  q[index(Joint::neck_pan)] = M_PI / 2;  // look left
  forwardKinematics(m, d, q);
  expectNear(pose("right_camera").translation(), Vec3(kBaseline / 2, kEyeX + kFocalX, z), 1e-12, "pan 90");
  expectNear(pose("right_camera").linear().col(2), Vec3(0, 1, 0), 1e-12, "optical axis left");

  q = zeros();
  q[index(Joint::right_eye_pan)] = 0.3;  // only the right eye verges
  q[index(Joint::eye_tilt)] = 0.2;       // both eyes look down
  forwardKinematics(m, d, q);
  const Vec3 zr = pose("right_camera").linear().col(2), zl = pose("left_camera").linear().col(2);
  expectNear(zl, Vec3(std::cos(0.2), 0, -std::sin(0.2)), 1e-12, "left optical axis (tilt only)");
  expectNear(zr, Vec3(std::cos(0.2) * std::cos(0.3), std::sin(0.3), -std::sin(0.2) * std::cos(0.3)), 1e-12,
             "right optical axis (tilt then pan)");
}

TEST_F(Fk, MimicKnucklesCurlWithTheTopKnuckle) {
  VecX q = zeros();
  const double a = 0.5;
  q[index(Joint::right_finger1)] = a;
  q[index(Joint::right_spread)] = 0.3;
  forwardKinematics(m, d, q);
  const Mat3 Rp = pose("right_palm").linear();
  const double k3 = m.joint(m.jointIndex("right_finger1_knuckle3")).multiplier;
  // finger 1's distal link turns by a (1 + 1 + k3) about its flexion axis after the spread
  const Mat3 rel1 = Rp.transpose() * pose("right_finger1_distal").linear();
  const Mat3 base1 = Rp.transpose() * pose("right_finger1_base").linear();
  EXPECT_NEAR(rotationDistance(base1, rel1), a * (2.0 + k3), 1e-12);
  EXPECT_NEAR(rotationDistance(Mat3::Identity(), base1), 0.3, 1e-12);
  // finger 2 spreads symmetrically: same angle, opposite sense
  const Mat3 base2 = Rp.transpose() * pose("right_finger2_base").linear();
  EXPECT_NEAR(rotationDistance(base1, base2), 0.6, 1e-12);
  EXPECT_NEAR(rotationDistance(Mat3::Identity(), base2), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(d.joint_positions[m.jointIndex("right_spread_mirror")], -0.3);
}

TEST_F(Fk, RejectsAWrongSizedPosture) { EXPECT_THROW(forwardKinematics(m, d, VecX::Zero(28)), std::invalid_argument); }

// Finite-difference Jacobian of a point fixed on a link: [dp/dq; rotation rate].
Matrix6X numericJacobian(const RobotModel& m, const VecX& q, int link, const Vec3& p_link) {
  RobotData d(m);
  Matrix6X J(6, 29);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < 29; ++i) {
    VecX qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    forwardKinematics(m, d, qp);
    const Iso3 Tp = linkPose(d, link);
    forwardKinematics(m, d, qm);
    const Iso3 Tm = linkPose(d, link);
    J.block<3, 1>(0, i) = (Tp * p_link - Tm * p_link) / (2 * h);
    J.block<3, 1>(3, i) = rotationLog(Tp.linear() * Tm.linear().transpose()) / (2 * h);
  }
  return J;
}

TEST(Jacobian, MatchesFiniteDifferencesOnEveryKindOfLink) {
  const RobotModel& m = domo();
  RobotData d(m);
  Rng rng(42);
  Matrix6X J;
  for (int trial = 0; trial < 8; ++trial) {
    const VecX q = randomPosture(rng, m);
    forwardKinematics(m, d, q);
    for (const char* link : {"right_hand", "left_forearm", "right_finger1_distal", "left_finger2_distal",
                             "right_finger0_middle", "right_camera", "left_camera", "eyelids_link"}) {
      const int l = m.linkIndex(link);
      const Vec3 p_link = rng.uniformInBox(Vec3::Constant(-0.05), Vec3::Constant(0.05));
      linkJacobian(m, d, l, linkPose(d, l) * p_link, J);
      const Matrix6X Jn = numericJacobian(m, q, l, p_link);
      EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-7) << link << " trial " << trial;
    }
  }
}

TEST(Jacobian, ChainJacobianIsTheChainColumnsOfTheFullJacobian) {
  const RobotModel& m = domo();
  RobotData d(m);
  Rng rng(5);
  Matrix6X J, Jc;
  for (const Chain& c : m.chains()) {
    const VecX q = randomPosture(rng, m);
    forwardKinematics(m, d, q);
    linkJacobian(m, d, c.tip_link, J);
    chainJacobian(m, d, c, Jc);
    ASSERT_EQ(Jc.cols(), static_cast<Eigen::Index>(c.actuated.size()));
    Matrix6X rest = J;
    for (std::size_t i = 0; i < c.actuated.size(); ++i) {
      EXPECT_LT((Jc.col(static_cast<Eigen::Index>(i)) - J.col(c.actuated[i])).norm(), 1e-14) << c.name;
      rest.col(c.actuated[i]).setZero();
    }
    EXPECT_EQ(rest.norm(), 0.0) << c.name << ": no other joint moves the chain tip";
  }
}

}  // namespace
}  // namespace domo::body
