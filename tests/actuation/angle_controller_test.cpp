// Eq. 4.4 (bounded joint-angle controller), the gravity compensation of §4.3.2 and speed limiting.
#include "domo/actuation/angle_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "domo/actuation/gravity_compensation.hpp"

namespace domo::actuation {
namespace {

AngleGains eq44Gains() {
  AngleGains g;
  g.kpp = 20.0;
  g.kbp = 0.5;
  g.kpi = 10.0;
  g.kbi = 0.2;
  g.kpd = 0.0;  // Eq. 4.4 exactly
  return g;
}

TEST(Bound, ClampsToPlusMinusK) {
  EXPECT_DOUBLE_EQ(bound(0.5, 0.2), 0.2);
  EXPECT_DOUBLE_EQ(bound(0.5, 0.7), 0.5);
  EXPECT_DOUBLE_EQ(bound(0.5, -3.0), -0.5);
  EXPECT_DOUBLE_EQ(bound(0.0, 1.0), 0.0);
}

TEST(GravityCompensation, AddsTheHoldingTorque) {
  // §4.3.2: a 1 kg link at 0.2 m held horizontal needs the holding torque G = 1 · 9.81 · 0.2 =
  // 1.962 N m (the thesis's G, the torque gravity exerts, is −1.962 N m and is subtracted); the
  // actuator adds it to the requested 0.5 N m.
  EXPECT_NEAR(gravityCompensatedTorque(0.5, 1.962), 2.462, 1e-12);
  // A model that gives the torque gravity exerts converts to the same holding torque.
  EXPECT_NEAR(gravityFromExertedTorque(-1.962), 1.962, 1e-12);
  EXPECT_NEAR(gravityCompensatedTorque(0.5, gravityFromExertedTorque(-1.962)), 2.462, 1e-12);
}

TEST(BoundedAngleTorque, Eq44HandComputed) {
  const AngleGains g = eq44Gains();
  // Kps = 0.5, Ep = 0.1, ∫Ep = 0.05, holding torque G = 3 (thesis G = −3), τ_bias = 0.4:
  //   0.5 (20·0.1 + 10·0.05) + 3 + 0.4 = 1.25 + 3.4 = 4.65
  EXPECT_NEAR(boundedAngleTorque(g, 0.5, 0.1, 0.05, 0.0, 3.0, 0.4), 4.65, 1e-12);
  // Ep = 2 is bounded to Kbp = 0.5: 0.5 (10 + 0.5) + 3.4 = 8.65
  EXPECT_NEAR(boundedAngleTorque(g, 0.5, 2.0, 0.05, 0.0, 3.0, 0.4), 8.65, 1e-12);
  // ∫Ep = 1 is bounded to Kbi = 0.2: 0.5 (2 + 2) + 3.4 = 5.4
  EXPECT_NEAR(boundedAngleTorque(g, 0.5, 0.1, 1.0, 0.0, 3.0, 0.4), 5.4, 1e-12);
  // Kps = 0 (zero-gravity mode): only G + τ_bias remains, whatever the error.
  EXPECT_NEAR(boundedAngleTorque(g, 0.0, 0.3, 0.1, 2.0, 3.0, 0.4), 3.4, 1e-12);
  // The optional damping term: −Kps Kpd θ̇.
  AngleGains gd = g;
  gd.kpd = 1.5;
  EXPECT_NEAR(boundedAngleTorque(gd, 0.5, 0.1, 0.05, 0.2, 3.0, 0.4), 4.65 - 0.5 * 1.5 * 0.2, 1e-12);
}

TEST(BoundedAngleTorque, MaximumTorqueIsBoundedByTheGains) {
  // |Kps (Kpp B + Kpi B)| ≤ Kpp Kbp + Kpi Kbi for any error (the safety purpose of B).
  const AngleGains g = eq44Gains();
  const double limit = g.kpp * g.kbp + g.kpi * g.kbi;
  for (double e : {-100.0, -1.0, 0.0, 1.0, 100.0}) {
    for (double i : {-100.0, 0.0, 100.0}) {
      EXPECT_LE(std::abs(boundedAngleTorque(g, 1.0, e, i, 0.0, 0.0, 0.0)), limit + 1e-12);
    }
  }
}

TEST(JointAngleController, TicksHandComputed) {
  JointAngleController c(eq44Gains(), 1.0, 1e-3);
  // Tick 1: the reference starts at θ = 0.2 and moves 0.001 rad (1 rad/s · 1 ms) toward 0.5; while it
  // moves at the speed limit the integral is frozen: ref = 0.201, Ep = 0.001, ∫ = 0;
  //   τ = 20·0.001 + G = 1.02 with the holding torque G = 1
  EXPECT_NEAR(c.step(0.5, 1.0, 0.0, 0.2, 0.0, 1.0), 1.02, 1e-12);
  EXPECT_NEAR(c.reference(), 0.201, 1e-12);
  EXPECT_TRUE(c.speedLimited());
  // Tick 2 with the joint still at 0.2: ref = 0.202, Ep = 0.002.
  EXPECT_NEAR(c.step(0.5, 1.0, 0.0, 0.2, 0.0, 1.0), 20 * 0.002 + 1.0, 1e-12);
  // Tick 3: a target within one step (0.2025): ref = 0.2025, no longer limited, Ep = 0.0025,
  //   ∫ = 0.0025 · 0.001 = 2.5e-6; τ = 20·0.0025 + 10·2.5e-6 + 1 = 1.050025
  EXPECT_NEAR(c.step(0.2025, 1.0, 0.0, 0.2, 0.0, 1.0), 1.050025, 1e-12);
  EXPECT_FALSE(c.speedLimited());
  EXPECT_NEAR(c.integral(), 2.5e-6, 1e-15);
}

TEST(JointAngleController, IntegralIsBoundedAndRecoversAtOnce) {
  const AngleGains g = eq44Gains();
  JointAngleController c(g, 100.0, 1e-3);
  c.step(0.1, 1.0, 0.0, 0.0, 0.0, 0.0);  // reference jumps to 0.1 (speed limit 100 rad/s)
  for (int i = 0; i < 5000; ++i) c.step(0.1, 1.0, 0.0, 0.0, 0.0, 0.0);  // 5 s of Ep = 0.1
  EXPECT_NEAR(c.integral(), g.kbi, 1e-12);                              // 0.5 rad s, clamped to 0.2
  EXPECT_NEAR(c.step(0.1, 1.0, 0.0, 0.0, 0.0, 0.0), 20 * 0.1 + 10 * 0.2, 1e-12);
  // The error changes sign: the integral starts falling on the next tick (no windup).
  c.step(0.1, 1.0, 0.0, 0.2, 0.0, 0.0);
  EXPECT_NEAR(c.integral(), g.kbi - 0.1 * 1e-3, 1e-12);
}

TEST(JointAngleController, TorqueIsProportionalToKps) {
  // The same error history with different Kps gives a restoring torque proportional to Kps.
  double reference_torque = 0.0;
  for (double kps : {1.0, 0.75, 0.5, 0.25, 0.1}) {
    JointAngleController c(eq44Gains(), 100.0, 1e-3);
    double tau = 0.0;
    for (int i = 0; i < 300; ++i) tau = c.step(0.0, kps, 0.0, 0.15, 0.0, 2.0);
    const double restoring = tau - 2.0;  // remove the gravity compensation G = 2
    if (kps == 1.0) reference_torque = restoring;
    EXPECT_NEAR(restoring, kps * reference_torque, 1e-12) << kps;
  }
  EXPECT_LT(reference_torque, 0.0);  // pushes back toward 0
}

TEST(JointAngleController, ZeroStiffnessFollowsTheArm) {
  JointAngleController c(eq44Gains(), 100.0, 1e-3);
  for (int i = 0; i < 100; ++i) c.step(0.05, 1.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_GT(c.integral(), 0.0);
  // Kps = 0: G + τ_bias only; the reference follows the measured angle, the integral is cleared.
  EXPECT_NEAR(c.step(1.0, 0.0, 0.3, 0.7, 0.5, 2.0), 2.3, 1e-12);
  EXPECT_DOUBLE_EQ(c.reference(), 0.7);
  EXPECT_DOUBLE_EQ(c.integral(), 0.0);
  // Raising Kps resumes from where the arm is, toward the target at the speed limit (0.1 rad/tick).
  c.step(1.0, 1.0, 0.0, 0.7, 0.0, 0.0);
  EXPECT_NEAR(c.reference(), 0.8, 1e-12);
}

TEST(JointAngleController, IntegralFrozenWhileTheReferenceMoves) {
  JointAngleController c(eq44Gains(), 0.5, 1e-3);
  for (int i = 0; i < 500; ++i) c.step(1.0, 1.0, 0.0, 0.0, 0.0, 0.0);  // ramping the whole time
  EXPECT_TRUE(c.speedLimited());
  EXPECT_DOUBLE_EQ(c.integral(), 0.0);
}

TEST(SpeedLimiter, LimitsTheReferenceRate) {
  SpeedLimiter s;
  double ref = 0.0;
  for (int i = 0; i < 100; ++i) ref = s.step(ref, 1.0, 2.0, 1e-3);
  EXPECT_NEAR(ref, 0.2, 1e-12);  // 100 ms at 2 rad/s
  EXPECT_TRUE(s.limited());
  for (int i = 0; i < 1000; ++i) ref = s.step(ref, 1.0, 2.0, 1e-3);
  EXPECT_DOUBLE_EQ(ref, 1.0);
  EXPECT_FALSE(s.limited());
  for (int i = 0; i < 50; ++i) ref = s.step(ref, -1.0, 2.0, 1e-3);
  EXPECT_NEAR(ref, 0.9, 1e-12);
}

}  // namespace
}  // namespace domo::actuation
