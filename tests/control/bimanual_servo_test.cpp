// BimanualServo (thesis §10.2.1, Fig. 10-6): box on the arc, palm targets, squeeze forces and their
// Williams–Khatib decomposition, and the servo on the model's two arms.
#include "domo/control/bimanual_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/control/virtual_spring.hpp"
#include "domo/core/random.hpp"

namespace domo::control {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

TEST(BimanualTargets, BoxOnTheArcAndPalmsAcrossItsTangent) {
  // straight ahead: box at (r, 0, z), right palm at −y, left palm at +y
  const BimanualTargets a = bimanualTargets(0.0, 0.4, 0.2, 0.3);
  EXPECT_LT((a.box - Vec3(0.4, 0.0, 0.2)).norm(), 1e-15);
  EXPECT_LT((a.right_palm - Vec3(0.4, -0.15, 0.2)).norm(), 1e-15);
  EXPECT_LT((a.left_palm - Vec3(0.4, 0.15, 0.2)).norm(), 1e-15);
  // a person 90° to the left: the box at (0, r, z) and the right palm toward the front
  const BimanualTargets b = bimanualTargets(M_PI / 2, 0.4, 0.2, 0.3);
  EXPECT_LT((b.box - Vec3(0.0, 0.4, 0.2)).norm(), 1e-15);
  EXPECT_LT((b.right_palm - Vec3(0.15, 0.4, 0.2)).norm(), 1e-15);
  // any heading: the palms are d apart, centred on x_d, and the box faces the person (tangent ⊥ radius)
  for (double th : {-0.5, 0.1, 0.7}) {
    const BimanualTargets t = bimanualTargets(th, 0.45, 0.1, 0.25);
    EXPECT_NEAR((t.left_palm - t.right_palm).norm(), 0.25, 1e-15);
    EXPECT_LT((0.5 * (t.left_palm + t.right_palm) - t.box).norm(), 1e-15);
    EXPECT_NEAR((t.left_palm - t.right_palm).dot(Vec3(t.box.x(), t.box.y(), 0.0)), 0.0, 1e-15);
    EXPECT_NEAR(std::atan2(t.box.y(), t.box.x()), th, 1e-15);
  }
}

TEST(SqueezeForces, PointAlongThePalmLineWithTheSpringMagnitude) {
  const double k = 120.0;
  const Vec3 x_r(0.4, -0.11, 0.2), x_l(0.42, 0.12, 0.21);
  const Vec3 x_b = 0.5 * (x_r + x_l);
  const PalmForces f = squeezeForces(x_r, x_l, x_b, k);
  const Vec3 across = (x_l - x_r).normalized();
  const double d = (x_l - x_r).norm();
  // each palm is pushed toward the other with k_f d/2
  EXPECT_NEAR(f.right.dot(across), k * d / 2, 1e-12);
  EXPECT_NEAR(f.left.dot(-across), k * d / 2, 1e-12);
  EXPECT_LT(f.right.cross(across).norm(), 1e-12);
  EXPECT_LT(f.left.cross(across).norm(), 1e-12);
  // the interaction t_b = f_l − f_r = k_f (x_r − x_l): a squeeze along x_r − x_l of magnitude k_f d
  const BoxWrench w = boxWrench(x_r, x_l, f.right, f.left);
  EXPECT_LT((w.interaction - k * (x_r - x_l)).norm(), 1e-12);
  EXPECT_NEAR(w.interaction.norm(), k * d, 1e-12);
  EXPECT_LT(w.resultant.norm(), 1e-12);  // a pure squeeze when the box is where it should be
  EXPECT_LT(w.moment.norm(), 1e-12);
  // with the box away from x_d the resultant pulls it back: f_b = −2 k_f (x_b − x_d)
  const Vec3 x_d = x_b + Vec3(0.03, -0.02, 0.01);
  const PalmForces g = squeezeForces(x_r, x_l, x_d, k);
  const BoxWrench v = boxWrench(x_r, x_l, g.right, g.left);
  EXPECT_LT((v.resultant - (-2.0 * k * (x_b - x_d))).norm(), 1e-12);
  EXPECT_LT((v.interaction - k * (x_r - x_l)).norm(), 1e-12);  // the squeeze does not change
}

TEST(BoxWrench, MomentEqualsTheThesisMatrixInTheBoxFrame) {
  Rng rng(10201);
  for (int t = 0; t < 100; ++t) {
    const double d = rng.uniform(0.1, 0.5);
    // a box frame with x from the right palm to the left palm
    const Mat3 R = rotationAbout(rng.unitVector(), rng.uniform(-M_PI, M_PI));
    const Vec3 c = rng.uniformInBox(Vec3(0.2, -0.2, 0.0), Vec3(0.5, 0.2, 0.4));
    const Vec3 x_l = c + R * Vec3(d / 2, 0, 0), x_r = c - R * Vec3(d / 2, 0, 0);
    const Vec3 f_l = rng.normal3(5.0), f_r = rng.normal3(5.0);
    const BoxWrench w = boxWrench(x_r, x_l, f_r, f_l);
    Eigen::Matrix<double, 6, 1> f_box;
    f_box << R.transpose() * f_l, R.transpose() * f_r;
    EXPECT_LT((R.transpose() * w.moment - boxMomentMatrix(d) * f_box).norm(), 1e-12);
    EXPECT_LT((w.resultant - (f_l + f_r)).norm(), 1e-15);
    EXPECT_LT((w.interaction - (f_l - f_r)).norm(), 1e-15);
  }
}

TEST(PalmContactPoint, IsThePalmFaceOfTheModel) {
  // data/domo.urdf: palm box 0.08 × 0.03 × 0.08 centred 5 cm toward the fingers; the palm normal
  // x_H crosses its 3 cm thickness
  for (body::Side s : {body::Side::right, body::Side::left}) {
    const Vec3 p = palmContactPoint(domo(), s);
    EXPECT_LT((p - Vec3(0.015, 0.0, 0.05)).norm(), 1e-6) << p.transpose();
  }
}

struct Arms {
  body::ArmModel right{domo(), body::Side::right};
  body::ArmModel left{domo(), body::Side::left};
  kinematics::SwivelIK ik_r{right};
  kinematics::SwivelIK ik_l{left};
  kinematics::CanonicalPostures pr = kinematics::CanonicalPostures::loadDefault(ik_r, domo());
  kinematics::CanonicalPostures pl = kinematics::CanonicalPostures::loadDefault(ik_l, domo());
};

ArmVec commanded(const ArmCommand& c) {
  ArmVec q;
  for (std::size_t i = 0; i < 6; ++i) q[static_cast<Eigen::Index>(i)] = c.joints[i].angle;
  return q;
}

TEST(BimanualServo, ServoesTheBoxAlongTheArcWithPalmsFacingEachOther) {
  Arms a;
  BimanualServoParams p;
  p.sigma = 0.0;  // pose only here: the arms go exactly where IK(x̂) sends them (a rigid box)
  BimanualServo servo(domo(), a.ik_r, a.ik_l, a.pr, a.pl, p);
  // start holding a 24 cm box straight ahead
  ArmVec q_r = (ArmVec() << 0.6, 0.3, 0.0, 1.2, 0.0, 0.0).finished();
  ArmVec q_l = q_r;
  const BimanualTargets start = bimanualTargets(0.0, p.radius, p.height, 0.24);
  // place the palms on the box by running the servo with the width held (palms at their targets)
  for (int t = 0; t < 200; ++t) {
    const BimanualServo::Result r = servo.step(q_r, q_l, 0.0, 0.01);
    ASSERT_TRUE(r.ok());
    q_r = commanded(r.right.command);
    q_l = commanded(r.left.command);
  }
  (void)start;
  // the person moves to the left: follow
  BimanualServo::Result r;
  for (int t = 0; t < 300; ++t) {
    r = servo.step(q_r, q_l, 0.35, 0.01);
    ASSERT_TRUE(r.ok());
    q_r = commanded(r.right.command);
    q_l = commanded(r.left.command);
  }
  EXPECT_TRUE(r.right.reached);
  EXPECT_TRUE(r.left.reached);
  const Vec3 x_r = a.right.handPose(q_r) * servo.palmPoint(body::Side::right);
  const Vec3 x_l = a.left.handPose(q_l) * servo.palmPoint(body::Side::left);
  const BimanualTargets want = bimanualTargets(0.35, p.radius, p.height, (x_r - x_l).norm());
  EXPECT_LT((x_r - want.right_palm).norm(), 0.01);
  EXPECT_LT((x_l - want.left_palm).norm(), 0.01);
  EXPECT_LT((0.5 * (x_r + x_l) - want.box).norm(), 0.01);
  // palm normals on the line between the palms, as far as the 2-DOF wrists allow
  const Vec3 across = (x_l - x_r).normalized();
  const Vec3 n_r = a.right.handPose(q_r).linear() * kinematics::kPalmNormal_H;
  const Vec3 n_l = a.left.handPose(q_l).linear() * kinematics::kPalmNormal_H;
  EXPECT_GT(n_r.dot(across), std::cos(r.right.wrist.clamped_error) - 0.05);
  EXPECT_GT(n_l.dot(-across), std::cos(r.left.wrist.clamped_error) - 0.05);
  EXPECT_GT(n_r.dot(across), 0.8);
  EXPECT_GT(n_l.dot(-across), 0.8);
}

TEST(BimanualServo, SqueezeEntersAsAJointBiasThatPushesThePalmsTogether) {
  Arms a;
  BimanualServoParams p;
  BimanualServo servo(domo(), a.ik_r, a.ik_l, a.pr, a.pl, p);
  const ArmVec q_r = (ArmVec() << 0.7, 0.35, 0.1, 1.3, 0.0, 0.0).finished();
  const ArmVec q_l = q_r;
  const BimanualServo::Result r = servo.step(q_r, q_l, 0.0, 0.01);
  ASSERT_TRUE(r.ok());
  // Δθ = σ Jᵀ f exactly
  EXPECT_LT(
      (r.right.bias - forceBias(a.right, q_r, servo.palmPoint(body::Side::right), r.forces.right, p.sigma)).norm(),
      1e-15);
  // the bias moves each palm along its squeeze force (J Δθ = σ J Jᵀ f has a positive projection on f)
  body::ArmModel::Kinematics k;
  a.right.forwardKinematics(q_r, k);
  Mat6 J;
  body::ArmModel::jacobianAt(k, k.T_W_H * servo.palmPoint(body::Side::right), J);
  EXPECT_GT((J * r.right.bias).head<3>().dot(r.forces.right), 0.0);
  // the right palm's force points toward the left palm (the box centre is between them)
  EXPECT_GT(r.forces.right.dot(r.left.palm - r.right.palm), 0.0);
  EXPECT_GT(r.forces.left.dot(r.right.palm - r.left.palm), 0.0);
  // and the command is IK(x̂) + Δθ (within the joint limits)
  ArmVec ik_plus = r.right.ik.q;
  ik_plus.tail<2>() = r.right.wrist.clamped;
  ik_plus += r.right.bias;
  for (Eigen::Index i = 0; i < 6; ++i) {
    ik_plus[i] = std::clamp(ik_plus[i], a.right.lowerLimits()[i], a.right.upperLimits()[i]);
  }
  EXPECT_LT((commanded(r.right.command) - ik_plus).norm(), 1e-15);
  for (const auto& c : r.right.command.joints) EXPECT_EQ(c.stiffness, p.stiffness);
}

TEST(BimanualServo, RejectsBadInputAndMixedUpArmsAndDoesNotAllocate) {
  Arms a;
  EXPECT_THROW(BimanualServo(domo(), a.ik_l, a.ik_r, a.pl, a.pr), std::invalid_argument);
  BimanualServoParams bad;
  bad.stiffness = 2.0;
  EXPECT_THROW(BimanualServo(domo(), a.ik_r, a.ik_l, a.pr, a.pl, bad), std::invalid_argument);
  BimanualServo servo(domo(), a.ik_r, a.ik_l, a.pr, a.pl);
  const ArmVec q = (ArmVec() << 0.7, 0.35, 0.1, 1.3, 0.0, 0.0).finished();
  EXPECT_EQ(servo.step(q, q, NAN, 0.01).status, Status::invalid_input);
  EXPECT_EQ(servo.step(ArmVec::Constant(NAN), q, 0.0, 0.01).status, Status::invalid_input);
  static_assert(noexcept(servo.step(q, q, 0.0, 0.01)));
  test::AllocationCounter count;
  double sink = 0.0;
  for (int t = 0; t < 100; ++t) sink += servo.step(q, q, 0.01 * t, 0.01).targets.width;
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace domo::control
