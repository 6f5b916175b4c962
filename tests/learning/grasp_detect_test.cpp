// GraspAperture and GraspDetect (§7.3) on a synthetic aperture model with a known answer: each of
// the three conditions, the hold time, bad input, no allocation.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"
#include "domo/learning/grasp_detect.hpp"

using namespace domo;
using namespace domo::learning;

namespace {

/// A made-up hand: the aperture closes linearly with the mean knuckle angle,
/// g(Θ) = 0.08 − 0.05 · mean(θ0, θ1, θ2) m (80 mm open, 20 mm at a mean of 1.2 rad).
double syntheticAperture(const HandVec& q) { return 0.08 - 0.05 * (q[0] + q[1] + q[2]) / 3.0; }

GraspAperture syntheticModel() {
  Rng rng(3);
  MatX X(300, 4);
  VecX y(300);
  for (int i = 0; i < 300; ++i) {
    HandVec q(rng.uniform(0.0, 1.4), rng.uniform(0.0, 1.4), rng.uniform(0.0, 1.4), rng.uniform(0.0, 0.2));
    X.row(i) = q.transpose();
    y[i] = syntheticAperture(q);
  }
  SvrParams p;
  p.C = 10.0;
  p.epsilon = 0.0005;
  p.gamma = 0.05;
  return GraspAperture(SupportVectorRegressor::train(X, y, p));
}

HandVec closedOn(double mean) { return HandVec(mean, mean, mean, 0.0); }
HandVec closingTorque(double each) { return HandVec(each, each, each, 0.0); }

}  // namespace

TEST(GraspAperture, EstimatesTheLearnedDiameter) {
  const GraspAperture a = syntheticModel();
  Rng rng(4);
  for (int k = 0; k < 30; ++k) {
    const HandVec q(rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.2), 0.1);
    double d = 0.0;
    ASSERT_EQ(a.estimate(q, d), Status::ok);
    EXPECT_NEAR(d, syntheticAperture(q), 0.002);
  }
  double d = 0.0;
  EXPECT_EQ(a.estimate(HandVec(NAN, 0, 0, 0), d), Status::invalid_input);
  EXPECT_THROW(GraspAperture(SupportVectorRegressor{}), std::invalid_argument);
}

TEST(GraspDetect, SignalsOnlyWhenClosingStillAndWrappedForTheHoldTime) {
  GraspDetectParams p;
  p.min_net_torque = 0.12;
  p.max_net_speed = 0.3;
  p.min_aperture = 0.020;
  p.hold_time = 0.1;
  GraspDetect g(syntheticModel(), p);
  const HandVec still = HandVec::Zero();
  // Fingers on a 40 mm object (mean 0.8 rad), closing with 0.1 N m each (net 0.3 N m).
  double t = 0.0;
  Stamped<GraspState> s;
  for (; t < 0.095; t += 0.01) {
    s = g.update(closedOn(0.8), still, closingTorque(0.1), t);
    EXPECT_FALSE(s.value.grasped) << t;  // the hold time has not passed
  }
  s = g.update(closedOn(0.8), still, closingTorque(0.1), 0.1);
  EXPECT_TRUE(s.value.grasped);
  EXPECT_TRUE(s.value.closing && s.value.still && s.value.wrapped);
  EXPECT_NEAR(s.value.net_torque, 0.3, 1e-12);
  EXPECT_NEAR(s.value.aperture, 0.04, 0.003);
  EXPECT_DOUBLE_EQ(s.value.since, 0.0);
  // 1: the torque opens (or is too small): no grasp at once.
  s = g.update(closedOn(0.8), still, closingTorque(0.03), 0.11);
  EXPECT_FALSE(s.value.grasped);
  EXPECT_FALSE(s.value.closing);
  s = g.update(closedOn(0.8), still, closingTorque(-0.1), 0.12);
  EXPECT_FALSE(s.value.closing);
  // 2: the fingers still move together (net 0.6 rad/s).
  for (double u = 0.13; u < 0.5; u += 0.01)
    s = g.update(closedOn(0.8), HandVec(0.2, 0.2, 0.2, 0), closingTorque(0.1), u);
  EXPECT_FALSE(s.value.grasped);
  EXPECT_FALSE(s.value.still);
  // Fingers moving in opposite directions have a net velocity near zero: still.
  s = g.update(closedOn(0.8), HandVec(0.3, -0.3, 0.0, 0), closingTorque(0.1), 0.51);
  EXPECT_TRUE(s.value.still);
  // 3: closed on nothing (mean 1.3 rad: aperture 15 mm, not above 20 mm).
  for (double u = 0.52; u < 1.0; u += 0.01) s = g.update(closedOn(1.3), still, closingTorque(0.1), u);
  EXPECT_FALSE(s.value.wrapped);
  EXPECT_FALSE(s.value.grasped);
  EXPECT_NEAR(s.value.aperture, 0.015, 0.003);
}

TEST(GraspDetect, BadInputDropsTheGraspAndNothingAllocates) {
  GraspDetect g(syntheticModel());
  for (double t = 0.0; t < 0.5; t += 0.01) g.update(closedOn(0.8), HandVec::Zero(), closingTorque(0.1), t);
  ASSERT_TRUE(g.last().value.grasped);
  domo::test::AllocationCounter count;
  Stamped<GraspState> s = g.update(HandVec(NAN, 0, 0, 0), HandVec::Zero(), closingTorque(0.1), 0.5);
  EXPECT_EQ(s.status, Status::invalid_input);
  EXPECT_FALSE(s.value.grasped);
  s = g.update(closedOn(0.8), HandVec::Zero(), closingTorque(0.1), 0.51);
  EXPECT_FALSE(s.value.grasped);  // the hold time starts again
  for (double t = 0.52; t < 1.0; t += 0.01) s = g.update(closedOn(0.8), HandVec::Zero(), closingTorque(0.1), t);
  EXPECT_TRUE(s.value.grasped);
  EXPECT_EQ(count.allocations(), 0u);
  GraspDetectParams bad;
  bad.max_net_speed = 0.0;
  EXPECT_THROW(GraspDetect(syntheticModel(), bad), std::invalid_argument);
}
