// SwivelIK (thesis §4.3.3, Fig. 4-7) on the arms of data/domo.urdf.
#include "domo/kinematics/swivel_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/random.hpp"

namespace domo::kinematics {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

ArmVec randomPosture(const body::ArmModel& arm, Rng& rng) {
  ArmVec q;
  for (Eigen::Index i = 0; i < 6; ++i) q[i] = rng.uniform(arm.lowerLimits()[i], arm.upperLimits()[i]);
  return q;
}

class SwivelIkArm : public ::testing::TestWithParam<body::Side> {};

TEST_P(SwivelIkArm, ForwardKinematicsOfTheSolutionReachesTheTarget) {
  const body::ArmModel arm(domo(), GetParam());
  const SwivelIK ik(arm);
  Rng rng(4301);
  int within = 0;
  const int n = 5000;
  for (int t = 0; t < n; ++t) {
    // a reachable target: the hand of a random posture inside the limits; any swivel angle
    const Vec3 x = arm.handPose(randomPosture(arm, rng)).translation();
    const double phi = rng.uniform(-M_PI, M_PI);
    const Vec2 wrist(rng.uniform(-1.0, 1.0), rng.uniform(-0.8, 0.8));
    const IkSolution s = ik.solve(x, phi, wrist);
    ASSERT_TRUE(s.reachable()) << toString(s.status) << " at x = " << x.transpose();
    body::ArmModel::Kinematics k;
    arm.forwardKinematics(s.q, k);
    ASSERT_LT((k.T_W_H.translation() - x).norm(), 1e-9) << "phi " << phi << " x " << x.transpose();
    // the elbow of the solution is e(φ) and lies on the swivel circle
    const Vec3 e = body::ArmModel::elbow(k);
    ASSERT_LT((e - s.elbow).norm(), 1e-9);
    const SwivelCircle c = ik.circle(x);
    EXPECT_NEAR((e - c.centre).norm(), c.radius, 1e-9);
    EXPECT_NEAR((e - c.centre).dot(c.normal), 0.0, 1e-9);
    EXPECT_NEAR((e - ik.shoulder()).norm(), ik.upperArmLength(), 1e-9);
    EXPECT_NEAR((x - e).norm(), ik.forearmLength(), 1e-9);
    EXPECT_NEAR(wrapAngle(c.angleOf(e) - phi), 0.0, c.radius > 1e-6 ? 1e-6 : 10.0);
    EXPECT_EQ(s.q[4], wrist[0]);
    EXPECT_EQ(s.q[5], wrist[1]);
    within += s.ok();
  }
  // a random swivel angle is often outside the shoulder's range; many still fit (not a hard number)
  EXPECT_GT(within, n / 10);
}

TEST_P(SwivelIkArm, IsExactAtTheEdgesOfTheReachableShell) {
  const body::ArmModel arm(domo(), GetParam());
  const SwivelIK ik(arm);
  Rng rng(4305);
  for (int t = 0; t < 2000; ++t) {
    const Vec3 dir = rng.unitVector();
    const double delta = std::pow(10.0, rng.uniform(-14.0, -3.0));
    const double D = t % 2 == 0 ? ik.maxReach() - delta : ik.minReach() + delta;
    const Vec3 x = ik.shoulder() + D * dir;
    const IkSolution s = ik.solve(x, rng.uniform(-M_PI, M_PI));
    ASSERT_TRUE(s.reachable());
    ASSERT_LT((arm.handPose(s.q).translation() - x).norm(), 1e-9) << "D " << D << " delta " << delta;
  }
}

TEST_P(SwivelIkArm, RecoversThePostureFromItsWristAndSwivelAngle) {
  const body::ArmModel arm(domo(), GetParam());
  const SwivelIK ik(arm);
  Rng rng(4302);
  int checked = 0;
  for (int t = 0; t < 3000; ++t) {
    const ArmVec q = randomPosture(arm, rng);
    if (q[3] < 0.05) continue;  // nearly straight arm: the yaw is undetermined by the elbow
    Vec3 e, x;
    ik.elbowAndWrist(q, e, x);
    const double phi = ik.swivelAngle(e, x);
    const IkSolution s = ik.solve(x, phi, q.tail<2>(), q);
    ASSERT_EQ(s.status, IkStatus::ok);
    // away from the shoulder's gimbal lock (yaw axis ∥ pitch axis) the angles are unique
    body::ArmModel::Kinematics k;
    arm.forwardKinematics(q, k);
    if (std::abs(k.axes[2].dot(k.axes[0])) > 0.99) continue;
    EXPECT_LT((s.q - q).cwiseAbs().maxCoeff(), 1e-7) << "q " << q.transpose() << "\nIK " << s.q.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 2000);
}

TEST_P(SwivelIkArm, IncreasingPhiSwingsTheElbowAwayFromTheBody) {
  const body::ArmModel arm(domo(), GetParam());
  const SwivelIK ik(arm);
  const double out = GetParam() == body::Side::right ? -1.0 : 1.0;  // {W} y is left
  const Vec3 x = ik.shoulder() + Vec3(0.4, 0.0, -0.1);              // in front of the shoulder
  const SwivelCircle c = ik.circle(x);
  EXPECT_LT(c.u.z(), -0.9);  // φ = 0: the elbow hangs down
  EXPECT_GT((c.elbow(M_PI / 2) - c.elbow(0.0)).y() * out, 0.0);
}

INSTANTIATE_TEST_SUITE_P(BothArms, SwivelIkArm, ::testing::Values(body::Side::right, body::Side::left),
                         [](const auto& info) { return std::string(body::sideName(info.param)); });

TEST(SwivelCircle, MatchesTheLawOfCosinesByHand) {
  // shoulder at the origin, l1 = 0.3, l2 = 0.4, target 0.5 m straight ahead: a 3-4-5 triangle with
  // the right angle at the elbow, so cos α = 0.3/0.5 = 0.6, c = s + 0.18 n and r = 0.3 · 0.8 = 0.24.
  const SwivelCircle c = swivelCircle(Vec3::Zero(), 0.3, 0.4, Vec3(0.5, 0, 0), Vec3::UnitY(), -Vec3::UnitZ(), 1.0);
  EXPECT_NEAR((c.centre - Vec3(0.18, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(c.radius, 0.24, 1e-15);
  EXPECT_NEAR((c.u - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);  // reach forward: u is "down"
  EXPECT_NEAR((c.v - Vec3(1, 0, 0).cross(Vec3(0, 0, -1))).norm(), 0.0, 1e-15);
  const Vec3 e = c.elbow(0.0);
  EXPECT_NEAR((e - Vec3(0.18, 0, -0.24)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(e.norm(), 0.3, 1e-15);
  EXPECT_NEAR((Vec3(0.5, 0, 0) - e).norm(), 0.4, 1e-15);
  EXPECT_NEAR(c.angleOf(c.elbow(1.2)), 1.2, 1e-15);
}

TEST(SwivelCircle, ReferenceDirectionIsSingularOnlyAcrossTheBody) {
  Rng rng(4303);
  const Vec3 p = Vec3::UnitY(), down = -Vec3::UnitZ();
  for (int t = 0; t < 2000; ++t) {
    const Vec3 n = rng.unitVector();
    if (n.dot(p) > 0.999) continue;
    const Vec3 u = swivelReference(n, p, down);
    EXPECT_NEAR(u.norm(), 1.0, 1e-12);
    EXPECT_NEAR(u.dot(n), 0.0, 1e-12);
    // continuity: a small change of n changes u a little
    const Vec3 n2 = (n + 1e-6 * rng.unitVector()).normalized();
    EXPECT_LT((swivelReference(n2, p, down) - u).norm(), 1e-3);
  }
  // hanging straight down the reference is the inward direction, straight out sideways it is down
  EXPECT_NEAR((swivelReference(-Vec3::UnitZ(), p, down) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR((swivelReference(-Vec3::UnitY(), p, down) - down).norm(), 0.0, 1e-12);
}

TEST(SwivelIK, ReportsTooFarWithTheNearestReachablePoint) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  EXPECT_NEAR(ik.maxReach(), ik.upperArmLength() + ik.forearmLength(), 1e-12);  // the elbow can straighten
  const Vec3 dir = Vec3(1.0, -0.3, -0.2).normalized();
  const Vec3 x = ik.shoulder() + 0.9 * dir;
  const IkSolution s = ik.solve(x, 0.3);
  EXPECT_EQ(s.status, IkStatus::too_far);
  EXPECT_FALSE(s.reachable());
  EXPECT_LT((s.reached - (ik.shoulder() + ik.maxReach() * dir)).norm(), 1e-12);
  EXPECT_LT((arm.handPose(s.q).translation() - s.reached).norm(), 1e-9);
  EXPECT_EQ(s.target, x);
}

TEST(SwivelIK, ReportsTooCloseWithTheNearestReachablePoint) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  // the elbow flexes at most to its upper limit: ‖x − s‖² ≥ l1² + l2² + 2 l1 l2 cos(q4max)
  const double l1 = ik.upperArmLength(), l2 = ik.forearmLength(), q4 = arm.upperLimits()[3];
  EXPECT_NEAR(ik.minReach(), std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(q4)), 1e-12);
  const Vec3 dir = Vec3(0.6, 0.0, -0.8);
  const IkSolution s = ik.solve(ik.shoulder() + 0.05 * dir, 0.0);
  EXPECT_EQ(s.status, IkStatus::too_close);
  EXPECT_LT((s.reached - (ik.shoulder() + ik.minReach() * dir)).norm(), 1e-12);
  EXPECT_LT((arm.handPose(s.q).translation() - s.reached).norm(), 1e-9);
  EXPECT_NEAR(s.q[3], q4, 1e-9);
}

TEST(SwivelIK, ReportsJointLimitViolationsPerJointWithoutClamping) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const Vec3 x = ik.shoulder() + Vec3(0.35, 0.0, -0.2);
  // swinging the right elbow inward (φ = −π/2) needs the shoulder roll below its −0.35 rad limit
  const IkSolution s = ik.solve(x, -M_PI / 2);
  ASSERT_EQ(s.status, IkStatus::joint_limits);
  EXPECT_TRUE(s.violates(1));
  EXPECT_LT(s.q[1], arm.lowerLimits()[1]);
  EXPECT_NEAR(s.limit_excess[1], s.q[1] - arm.lowerLimits()[1], 1e-15);
  EXPECT_LT((arm.handPose(s.q).translation() - x).norm(), 1e-9);  // not clamped: still reaches x
  for (std::size_t i = 0; i < 6; ++i) {
    if (!s.violates(i)) {
      EXPECT_EQ(s.limit_excess[static_cast<Eigen::Index>(i)], 0.0);
    }
  }
  // the wrist angles are reported too
  const IkSolution w = ik.solve(x, 0.0, Vec2(2.0, 0.0));
  EXPECT_TRUE(w.violates(4));
  EXPECT_NEAR(w.limit_excess[4], 2.0 - arm.upperLimits()[4], 1e-15);
  // searching φ finds a solution inside the limits for the same target
  const IkSolution f = ik.solveWithinLimits(x, -M_PI / 2, Vec2::Zero(), ArmVec::Constant(NAN));
  EXPECT_EQ(f.status, IkStatus::ok);
  EXPECT_LT((arm.handPose(f.q).translation() - x).norm(), 1e-9);
}

TEST(SwivelIK, AtTheShouldersGimbalLockKeepsTheReferencePitch) {
  // arm straight out to the side (roll = π/2): the yaw axis is parallel to the pitch axis, so pitch
  // and yaw are coupled; the solver keeps the reference's pitch and still reaches the target
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  for (double pitch : {-0.4, 0.0, 0.7}) {
    const ArmVec q = (ArmVec() << pitch, M_PI / 2, 0.3, 1.0, 0.0, 0.0).finished();
    Vec3 e, x;
    ik.elbowAndWrist(q, e, x);
    const IkSolution s = ik.solve(x, ik.swivelAngle(e, x), Vec2::Zero(), q);
    ASSERT_TRUE(s.reachable());
    EXPECT_LT((arm.handPose(s.q).translation() - x).norm(), 1e-9);
    EXPECT_LT((s.elbow - e).norm(), 1e-9);
    EXPECT_NEAR(s.q[0], pitch, 1e-6);
    EXPECT_NEAR(s.q[1], M_PI / 2, 1e-6);
  }
}

TEST(SwivelIK, RejectsNonFiniteInput) {
  const body::ArmModel arm(domo(), body::Side::left);
  const SwivelIK ik(arm);
  EXPECT_EQ(ik.solve(Vec3(NAN, 0, 0), 0.0).status, IkStatus::invalid_input);
  EXPECT_EQ(ik.solve(Vec3(0.3, 0.2, 0.2), INFINITY).status, IkStatus::invalid_input);
  EXPECT_EQ(ik.solve(Vec3(0.3, 0.2, 0.2), 0.0, Vec2(NAN, 0)).status, IkStatus::invalid_input);
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// data/domo.urdf with one joint origin replaced.
body::RobotModel modifiedDomo(const std::string& joint, const std::string& new_origin) {
  std::string urdf = readFile(dataPath("domo.urdf"));
  const std::size_t j = urdf.find("<joint name=\"" + joint + "\"");
  const std::size_t o = urdf.find("<origin", j);
  const std::size_t e = urdf.find("/>", o);
  urdf.replace(o, e + 2 - o, new_origin);
  return body::RobotModel::fromString(urdf, "modified domo.urdf");
}

TEST(SwivelIK, RejectsAnArmWithoutASphericalShoulder) {
  // the shoulder roll moved 5 cm below the pitch axis
  const body::RobotModel m = modifiedDomo("right_shoulder_roll", R"(<origin xyz="0 0 -0.05" rpy="0 0 0"/>)");
  const body::ArmModel arm(m, body::Side::right);
  EXPECT_THROW(SwivelIK{arm}, std::invalid_argument);
  const body::ArmModel left(m, body::Side::left);
  EXPECT_NO_THROW(SwivelIK{left});
}

TEST(SwivelIK, RejectsAHandFrameAwayFromTheWristCentre) {
  const body::RobotModel m = modifiedDomo("left_hand_frame", R"(<origin xyz="0 0 -0.08" rpy="3.141593 0 -1.570796"/>)");
  const body::ArmModel arm(m, body::Side::left);
  EXPECT_THROW(SwivelIK{arm}, std::invalid_argument);
}

TEST(SwivelIK, SolveIsNoexceptAndDoesNotAllocate) {
  const body::ArmModel arm(domo(), body::Side::right);
  const SwivelIK ik(arm);
  const Vec3 x0 = Vec3::Zero();
  const Vec2 w0 = Vec2::Zero();
  const ArmVec r0 = ArmVec::Zero();
  static_assert(noexcept(ik.solve(x0, 0.0)));
  static_assert(noexcept(ik.solve(x0, 0.0, w0, r0)));
  static_assert(noexcept(ik.solveWithinLimits(x0, 0.0, w0, r0)));
  Rng rng(4304);
  double sink = 0.0;
  test::AllocationCounter count;
  for (int t = 0; t < 200; ++t) {
    const Vec3 x = ik.shoulder() + rng.uniformInBox(Vec3(-0.3, -0.3, -0.5), Vec3(0.5, 0.3, 0.3));
    sink += ik.solve(x, rng.uniform(-3, 3)).q.sum();
    sink += ik.solveWithinLimits(x, 0.0, Vec2::Zero(), ArmVec::Zero()).q.sum();
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace domo::kinematics
