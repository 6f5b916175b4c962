// CameraReach (thesis §7.4): reaching along a camera ray with the swivel IK.
#include "domo/control/camera_reach.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/kinematics/head_controller.hpp"

namespace domo::control {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

struct Rig {
  body::ArmModel arm{domo(), body::Side::right};
  kinematics::SwivelIK ik{arm};
  kinematics::CanonicalPostures postures = kinematics::CanonicalPostures::loadDefault(ik, domo());
  // the right camera after the head fixated a point in front of the right shoulder
  Iso3 camera() const {
    kinematics::HeadController head(domo());
    kinematics::HeadVec q = kinematics::HeadVec::Zero();
    const Vec3 target(0.40, -0.22, 0.30);
    for (int t = 0; t < 800; ++t) {
      const kinematics::GazeCommand c = head.step(q, target, 0.01);
      for (Eigen::Index i = 0; i < 9; ++i) {
        if (c.commanded[static_cast<std::size_t>(i)]) q[i] = c.angle[i];
      }
    }
    return head.cameraPose(q, body::Side::right);
  }
};

double distanceToRay(const Vec3& p, const Vec3& o, const Vec3& d) { return (p - o).cross(d).norm(); }

TEST(CameraReach, ExtendsTheHandAlongTheOpticalAxis) {
  Rig rig;
  CameraReachParams p;
  p.z_start = 0.30;
  p.z_end = 0.55;
  p.speed = 0.1;
  CameraReach reach(rig.ik, rig.postures, p);
  const Iso3 T_W_C = rig.camera();
  const Vec3 o = T_W_C.translation(), d = T_W_C.linear().col(2);
  const ArmVec q0 = (ArmVec() << 0.3, 0.2, 0.0, 1.2, 0.0, 0.0).finished();
  ASSERT_EQ(reach.start(T_W_C, q0), Status::ok);
  double last = p.z_start;
  CameraReach::Result r;
  int on_ray = 0, steps = 0;
  for (int t = 0; t < 500 && reach.phase() == CameraReach::Phase::reaching; ++t) {
    r = reach.step(0.01);
    ASSERT_TRUE(r.ok());
    EXPECT_GE(r.depth, last);
    EXPECT_LE(r.depth - last, p.speed * 0.01 + 1e-12);
    last = r.depth;
    ArmVec q;
    for (std::size_t i = 0; i < 6; ++i) {
      q[static_cast<Eigen::Index>(i)] = r.command.joints[i].angle;
      EXPECT_EQ(r.command.joints[i].stiffness, p.stiffness);
    }
    EXPECT_EQ(q.tail<2>(), q0.tail<2>());  // the wrist is kept
    const Vec3 hand = rig.arm.handPose(q).translation();
    on_ray += r.ik.ok() && distanceToRay(hand, o, d) < 1e-9 && std::abs((hand - o).dot(d) - r.depth) < 1e-9;
    ++steps;
  }
  EXPECT_EQ(on_ray, steps);  // every commanded posture has the hand on the ray at the reach depth
  EXPECT_EQ(reach.phase(), CameraReach::Phase::reached);
  EXPECT_DOUBLE_EQ(reach.depth(), p.z_end);
  // premature contact: pull back and hold
  reach.retract();
  EXPECT_EQ(reach.phase(), CameraReach::Phase::retracted);
  EXPECT_NEAR(reach.depth(), p.z_end - p.retract_distance, 1e-15);
  for (int t = 0; t < 10; ++t) r = reach.step(0.01);
  EXPECT_NEAR(r.depth, p.z_end - p.retract_distance, 1e-15);
}

TEST(CameraReach, ReapproachesOnARaisedRayToAFixedDistancePastTheContact) {
  Rig rig;
  CameraReachParams p;
  p.z_start = 0.30;
  p.z_end = 0.60;
  p.speed = 0.1;
  CameraReach reach(rig.ik, rig.postures, p);
  const Iso3 T_W_C = rig.camera();
  const Vec3 o = T_W_C.translation(), d = T_W_C.linear().col(2);
  const ArmVec q0 = (ArmVec() << 0.3, 0.2, 0.0, 1.2, 0.0, 0.0).finished();
  ASSERT_EQ(reach.start(T_W_C, q0), Status::ok);
  EXPECT_EQ(reach.reapproach(0.06, 0.05), Status::invalid_input);  // not retracted
  EXPECT_EQ(reach.resume(), Status::invalid_input);
  while (reach.depth() < 0.45) ASSERT_TRUE(reach.step(0.01).ok());
  const double contact = reach.depth();
  reach.retract();
  EXPECT_EQ(reach.resume(), Status::invalid_input);  // not raised yet
  EXPECT_EQ(reach.reapproach(-0.01, 0.05), Status::invalid_input);
  EXPECT_EQ(reach.reapproach(0.06, std::nan("")), Status::invalid_input);
  ASSERT_EQ(reach.reapproach(0.06, 0.05), Status::ok);
  EXPECT_EQ(reach.reapproach(0.06, 0.05), Status::invalid_input);  // once per retraction
  const Vec3 o_raised = o + Vec3(0.0, 0.0, 0.06);
  // Held at the retracted depth on the raised ray until resume().
  CameraReach::Result r;
  for (int t = 0; t < 20; ++t) r = reach.step(0.01);
  EXPECT_EQ(r.phase, CameraReach::Phase::retracted);
  EXPECT_NEAR(r.depth, contact - p.retract_distance, 1e-12);
  EXPECT_LT((r.target - (o_raised + r.depth * d)).norm(), 1e-12);
  ASSERT_EQ(reach.resume(), Status::ok);
  for (int t = 0; t < 500 && reach.phase() == CameraReach::Phase::reaching; ++t) r = reach.step(0.01);
  EXPECT_EQ(reach.phase(), CameraReach::Phase::reached);
  EXPECT_NEAR(reach.depth(), contact + 0.05, 1e-12);  // past the contact, short of z_end
  ASSERT_TRUE(r.ik.ok());
  EXPECT_LT(distanceToRay(rig.arm.handPose(r.ik.q).translation(), o_raised, d), 1e-9);
}

TEST(CameraReach, StopsAtTheEdgeOfTheWorkspace) {
  Rig rig;
  CameraReachParams p;
  p.z_start = 0.30;
  p.z_end = 2.0;  // far beyond an arm's length
  p.speed = 0.5;
  CameraReach reach(rig.ik, rig.postures, p);
  const Iso3 T_W_C = rig.camera();
  ASSERT_EQ(reach.start(T_W_C, ArmVec::Zero()), Status::ok);
  CameraReach::Result r;
  for (int t = 0; t < 1000 && reach.phase() == CameraReach::Phase::reaching; ++t) r = reach.step(0.01);
  EXPECT_EQ(reach.phase(), CameraReach::Phase::out_of_reach);
  EXPECT_LT(reach.depth(), 1.2);
  EXPECT_TRUE(r.ik.ok());  // holds the deepest reachable target
  const Vec3 hand = rig.arm.handPose(r.ik.q).translation();
  EXPECT_LT(distanceToRay(hand, T_W_C.translation(), T_W_C.linear().col(2)), 1e-9);
}

TEST(CameraReach, RejectsBadParamsAndInput) {
  Rig rig;
  CameraReachParams p;
  p.z_end = p.z_start;
  EXPECT_THROW(CameraReach(rig.ik, rig.postures, p), std::invalid_argument);
  p = CameraReachParams{};
  p.stiffness = 1.5;
  EXPECT_THROW(CameraReach(rig.ik, rig.postures, p), std::invalid_argument);
  CameraReach reach(rig.ik, rig.postures);
  EXPECT_EQ(reach.step(0.01).status, Status::invalid_input);                                        // not started
  EXPECT_EQ(reach.start(Iso3::Identity(), ArmVec::Zero(), Vec3(0, 0, -1)), Status::invalid_input);  // behind the camera
  EXPECT_EQ(reach.start(Iso3::Identity(), ArmVec::Constant(NAN)), Status::invalid_input);
  const body::ArmModel left(domo(), body::Side::left);
  const kinematics::SwivelIK left_ik(left);
  EXPECT_THROW(CameraReach(left_ik, rig.postures), std::invalid_argument);  // postures of the other arm
}

TEST(CameraReach, StepDoesNotAllocate) {
  Rig rig;
  CameraReach reach(rig.ik, rig.postures);
  const Iso3 T = rig.camera();
  reach.start(T, ArmVec::Zero());
  test::AllocationCounter count;
  double sink = 0.0;
  for (int t = 0; t < 200; ++t) sink += reach.step(0.01).depth;
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace domo::control
