// HeadController (thesis §4.5.2) on a kinematic head: the joints go where they are commanded.
#include "domo/kinematics/head_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"

namespace domo::kinematics {
namespace {

const body::RobotModel& domo() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

constexpr Eigen::Index kNeckPan = 0, kNeckRoll = 2, kHeadRoll = 3, kEyeTilt = 5, kRightPan = 6, kLeftPan = 7,
                       kEyelids = 8;

// A kinematic head: every commanded joint reaches its command in one step.
void apply(HeadVec& q, const GazeCommand& c) {
  for (Eigen::Index i = 0; i < 9; ++i) {
    if (c.commanded[static_cast<std::size_t>(i)]) q[i] = c.angle[i];
  }
}

TEST(HeadController, ThePanLoopIsThetaDotEqualsMinusKpU) {
  HeadController head(domo());
  const HeadControllerParams& p = head.params();
  const HeadVec q = HeadVec::Zero();
  const GazeCommand c = head.stepPixels(q, Vec2(10.0, -20.0), Vec2(-4.0, 6.0), 0.01);
  ASSERT_TRUE(c.ok());
  // a target right of the image centre (u > 0) turns the eye right, i.e. toward −pan (+pan looks
  // left in data/domo.urdf): θ̇ = −Kp u exactly as in the thesis
  EXPECT_DOUBLE_EQ(head.panSign(), 1.0);
  EXPECT_DOUBLE_EQ(c.velocity[kRightPan], -p.eye_gain * 10.0);
  EXPECT_DOUBLE_EQ(c.velocity[kLeftPan], -p.eye_gain * -4.0);
  // a target below the centre (v > 0) tilts the eyes down (+tilt): the tilt loop's sign is the model's
  EXPECT_DOUBLE_EQ(head.tiltSign(), -1.0);
  EXPECT_NEAR(c.velocity[kEyeTilt], p.eye_gain * 0.5 * (-20.0 + 6.0), 1e-15);
  EXPECT_NEAR(c.angle[kRightPan], -p.eye_gain * 10.0 * 0.01, 1e-15);
  // the error is limited to 50 px at 320×240
  const GazeCommand s = head.stepPixels(q, Vec2(400.0, 0.0), Vec2(-90.0, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(s.velocity[kRightPan], -p.eye_gain * 50.0);
  EXPECT_DOUBLE_EQ(s.velocity[kLeftPan], p.eye_gain * 50.0);
  EXPECT_EQ(s.error_right.x(), 400.0);  // reported before limiting
  // at 640×480 the limit scales to 100 px
  HeadControllerParams big = p;
  big.image_width = 640.0;
  big.focal_length = 2 * p.focal_length;
  HeadController head2(domo(), big);
  EXPECT_DOUBLE_EQ(head2.stepPixels(q, Vec2(400.0, 0.0), Vec2::Zero(), 0.01).velocity[kRightPan], -p.eye_gain * 100.0);
}

TEST(HeadController, NeckPanHelpsTheEyePan) {
  HeadController head(domo());
  HeadVec q = HeadVec::Zero();
  q[kRightPan] = q[kLeftPan] = 0.3;  // both eyes looking left, target centred
  const double dt = 0.01;
  const GazeCommand c = head.stepPixels(q, Vec2::Zero(), Vec2::Zero(), dt);
  // θ_d = θ_n + Kc θ_e, Kc = gain·dt
  EXPECT_NEAR(c.angle[kNeckPan], 0.0 + head.params().neck_pan_gain * dt * 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(c.velocity[kRightPan], 0.0);
  // the tilt helpers
  q.setZero();
  q[kEyeTilt] = -0.2;
  const GazeCommand t = head.stepPixels(q, Vec2::Zero(), Vec2::Zero(), dt);
  EXPECT_NEAR(t.angle[1], head.params().neck_pitch_gain * dt * -0.2, 1e-15);
  EXPECT_NEAR(t.angle[4], head.params().head_pitch_gain * dt * -0.2, 1e-15);
}

TEST(HeadController, CentresAStationaryTargetAndCentresTheEyesInTheirRange) {
  HeadController head(domo());
  HeadVec q = HeadVec::Zero();
  q[kNeckRoll] = 0.1;
  q[kHeadRoll] = -0.15;
  q[kEyelids] = 0.3;
  const Vec3 target(1.0, 0.35, 0.85);
  for (int t = 0; t < 800; ++t) apply(q, head.step(q, target, 0.01));
  Vec2 r, l;
  ASSERT_TRUE(head.project(q, target, r, l));
  EXPECT_LT(r.norm(), 0.5);
  EXPECT_LT(l.norm(), 0.5);
  // the neck has taken over the gaze: the eyes are near the middle of their range
  EXPECT_LT(std::abs(0.5 * (q[kRightPan] + q[kLeftPan])), 0.03);
  EXPECT_LT(std::abs(q[kEyeTilt]), 0.03);
  EXPECT_GT(q[kNeckPan], 0.2);  // the target is to the left
  // roll joints and eyelids were left alone
  EXPECT_EQ(q[kNeckRoll], 0.1);
  EXPECT_EQ(q[kHeadRoll], -0.15);
  EXPECT_EQ(q[kEyelids], 0.3);
}

TEST(HeadController, TracksAMovingTarget) {
  HeadController head(domo());
  const HeadControllerParams& p = head.params();
  HeadVec q = HeadVec::Zero();
  const double dt = 0.01;
  double worst = 0.0, max_eye_speed = 0.0;
  for (int t = 0; t < 1200; ++t) {
    // a target circling 0.25 m in radius, 1.2 m in front, once every 8 s (~0.2 m/s)
    const double a = 2 * M_PI * t * dt / 8.0;
    const Vec3 x(1.2, 0.25 * std::cos(a), 0.7 + 0.25 * std::sin(a));
    const GazeCommand c = head.step(q, x, dt);
    ASSERT_TRUE(c.ok());
    max_eye_speed = std::max({max_eye_speed, std::abs(c.velocity[kRightPan]), std::abs(c.velocity[kLeftPan])});
    apply(q, c);
    if (t * dt > 3.0) {
      Vec2 r, l;
      ASSERT_TRUE(head.project(q, x, r, l));
      worst = std::max({worst, r.norm(), l.norm()});
    }
  }
  EXPECT_LT(worst, 10.0);  // px, of a 320×240 image
  EXPECT_LE(max_eye_speed, p.eye_gain * p.max_pixel_error + 1e-12);
}

TEST(HeadController, VergesOnTheTargetDepthButNoNearerThan200mm) {
  HeadController head(domo());
  auto settle = [&](const Vec3& target, GazeCommand& last) {
    HeadVec q = HeadVec::Zero();
    for (int t = 0; t < 1500; ++t) {
      last = head.step(q, target, 0.01);
      apply(q, last);
    }
    return q;
  };
  const Iso3 Tr = head.cameraPose(HeadVec::Zero(), body::Side::right);
  const Iso3 Tl = head.cameraPose(HeadVec::Zero(), body::Side::left);
  const Vec3 mid = 0.5 * (Tr.translation() + Tl.translation());
  GazeCommand c;
  const HeadVec far = settle(mid + Vec3(0.6, 0.0, 0.0), c);
  const double verge_far = far[kRightPan] - far[kLeftPan];
  const HeadVec near = settle(mid + Vec3(0.25, 0.0, 0.0), c);
  const double verge_near = near[kRightPan] - near[kLeftPan];
  EXPECT_GT(verge_far, 0.0);  // the eyes turn inward
  EXPECT_GT(verge_near, verge_far);
  // a target 10 cm from the eyes is verged on at 20 cm from them (the eyes' midpoint moves a little
  // as they verge: the focal points sit in front of the pan axes)
  const Vec3 close = mid + Vec3(0.1, 0.0, 0.0);
  const HeadVec q = settle(close, c);
  const Iso3 Tr1 = head.cameraPose(q, body::Side::right);
  const Iso3 Tl1 = head.cameraPose(q, body::Side::left);
  const Vec3 mid1 = 0.5 * (Tr1.translation() + Tl1.translation());
  EXPECT_NEAR((c.fixation - mid1).norm(), 0.2, 1e-4);
  EXPECT_LT(((c.fixation - mid1).normalized() - (close - mid1).normalized()).norm(), 1e-3);
  Vec2 r, l;
  head.project(q, c.fixation, r, l);
  EXPECT_LT(r.norm(), 0.5);
  EXPECT_LT(l.norm(), 0.5);
  // the same vergence as for a target placed at that point
  const Vec3 fixation = c.fixation;
  const HeadVec q20 = settle(fixation, c);
  EXPECT_NEAR(q[kRightPan] - q[kLeftPan], q20[kRightPan] - q20[kLeftPan], 1e-3);
  EXPECT_GT(q20[kRightPan] - q20[kLeftPan], verge_near);
}

TEST(HeadController, RejectsInvalidInputAndHoldsThePosture) {
  HeadController head(domo());
  HeadVec q = HeadVec::Constant(0.1);
  const GazeCommand c = head.step(q, Vec3(NAN, 0, 0), 0.01);
  EXPECT_EQ(c.status, Status::invalid_input);
  EXPECT_EQ(c.angle, q);
  EXPECT_EQ(head.step(q, Vec3(1, 0, 0.6), 0.0).status, Status::invalid_input);
  q[3] = INFINITY;
  EXPECT_EQ(head.step(q, Vec3(1, 0, 0.6), 0.01).status, Status::invalid_input);
  HeadControllerParams bad;
  bad.min_depth = 0.0;
  EXPECT_THROW(HeadController(domo(), bad), std::invalid_argument);
}

TEST(HeadController, TargetBehindTheHeadTurnsTowardIt) {
  HeadController head(domo());
  HeadVec q = HeadVec::Zero();
  const GazeCommand c = head.step(q, Vec3(-1.0, 0.5, 0.7), 0.01);
  ASSERT_TRUE(c.ok());
  EXPECT_GT(c.velocity[kRightPan], 0.0);  // behind and to the left: turn left
}

TEST(HeadController, StepDoesNotAllocate) {
  HeadController head(domo());
  HeadVec q = HeadVec::Zero();
  const Vec3 x(1.0, 0.0, 0.7);
  static_assert(noexcept(head.step(q, x, 0.01)));
  test::AllocationCounter count;
  for (int t = 0; t < 100; ++t) apply(q, head.step(q, x, 0.01));
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::kinematics
