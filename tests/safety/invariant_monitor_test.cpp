// InvariantMonitor: each safety invariant breaks on the input that violates it, names the tick, the
// joint and the value, and stays quiet on valid ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "allocation_counter.hpp"
#include "domo/safety/invariant_monitor.hpp"
#include "domo/safety/safety_monitor.hpp"

using namespace domo;
using namespace domo::safety;
using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMode;
using actuation::JointOutput;

namespace {

struct Rig {
  actuation::JointControllerParams controller = actuation::domoJointControllerParams();
  InvariantMonitorParams params = [] {
    InvariantMonitorParams p;
    p.zero_force_on_timeout = armJointMask();
    return p;
  }();
  InvariantMonitor monitor{controller, params};
  JointArray<JointCommand> commands{};
  JointArray<JointOutput> out{};
  Rig() {
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      const double mid = 0.5 * (controller.joints[j].min_angle + controller.joints[j].max_angle);
      commands[j] = JointCommand{mid, 0.5, 0.0, JointMode::angle};
      out[j].reference = mid;
      out[j].desired_torque = 0.5 * controller.joints[j].max_torque;  // within every bound B
      out[j].motor_command = out[j].desired_torque;
    }
  }
  /// A tick at time t with the last command at t − 0.01 s.
  void tick(std::int64_t k) { monitor.checkTick(k, 0.001 * double(k), true, 0.001 * double(k) - 0.01, commands, out); }
};

}  // namespace

TEST(InvariantMonitor, ValidTicksBreakNothing) {
  Rig r;
  for (int k = 0; k < 100; ++k) r.tick(k);
  r.commands[3].mode = JointMode::zero_force;
  r.tick(100);
  EXPECT_TRUE(r.monitor.ok());
  char buf[64];
  EXPECT_STREQ(r.monitor.describe(buf, sizeof buf), "no violation");
}

TEST(InvariantMonitor, ANonFiniteCommandOrOutputIsCaughtWithItsJoint) {
  Rig r;
  r.commands[4].angle = std::numeric_limits<double>::quiet_NaN();
  r.tick(7);
  ASSERT_EQ(r.monitor.count(Invariant::finite_command), 1u);
  EXPECT_EQ(r.monitor.first().joint, 4);
  EXPECT_EQ(r.monitor.first().tick, 7);
  Rig o;
  o.out[10].motor_command = std::numeric_limits<double>::infinity();
  o.tick(1);
  EXPECT_EQ(o.monitor.count(Invariant::finite_command), 1u);
  EXPECT_EQ(o.monitor.first().joint, 10);
  Rig m;
  m.commands[2].mode = static_cast<JointMode>(7);  // not a mode
  m.tick(1);
  EXPECT_EQ(m.monitor.count(Invariant::finite_command), 1u);
}

TEST(InvariantMonitor, StiffnessAndReferenceOutsideTheirLimits) {
  Rig r;
  r.commands[1].stiffness = 1.5;
  r.tick(1);
  EXPECT_EQ(r.monitor.count(Invariant::command_limits), 1u);
  EXPECT_DOUBLE_EQ(r.monitor.first().value, 1.5);
  Rig q;
  const double max = q.controller.joints[0].max_angle;
  q.out[0].reference = max + 0.06;  // angle mode begins with the joint pushed past its (soft) limit
  q.tick(1);
  q.out[0].reference = max + 0.059;  // and the reference comes back toward the range
  q.tick(2);
  EXPECT_TRUE(q.monitor.ok());
  q.out[0].reference = max + 0.061;  // driven further out
  q.tick(3);
  EXPECT_EQ(q.monitor.count(Invariant::command_limits), 1u);
  EXPECT_DOUBLE_EQ(q.monitor.first().limit, max);
  EXPECT_EQ(q.monitor.first().tick, 3);
}

TEST(InvariantMonitor, ATorqueBeyondTheBoundOfEq44) {
  Rig r;
  const double B = r.controller.joints[2].max_torque;
  r.out[2].desired_torque = B;  // at the bound: allowed (the controller clamps to it)
  r.tick(1);
  EXPECT_TRUE(r.monitor.ok());
  r.out[2].desired_torque = -(B + 0.01);
  r.tick(2);
  ASSERT_EQ(r.monitor.count(Invariant::torque_bound), 1u);
  EXPECT_DOUBLE_EQ(r.monitor.first().value, -(B + 0.01));
  EXPECT_DOUBLE_EQ(r.monitor.first().limit, B);
}

TEST(InvariantMonitor, ArmsNotLimpAfterTheWatchdogPeriod) {
  Rig r;
  // 0.1 s timeout + 1.5 ms grace: at 0.1010 s since the last command nothing yet, at 0.1020 s every arm joint
  // still in angle mode breaks it; the hands and head are not watched.
  r.monitor.checkTick(1, 1.1010, true, 1.0, r.commands, r.out);
  EXPECT_TRUE(r.monitor.ok());
  r.monitor.checkTick(2, 1.1020, true, 1.0, r.commands, r.out);
  EXPECT_EQ(r.monitor.count(Invariant::watchdog_zero_force), 12u);
  Rig z;
  for (std::size_t j = 0; j < body::kJointCount; ++j)
    if (z.params.zero_force_on_timeout[j]) z.commands[j].mode = JointMode::zero_force;
  z.monitor.checkTick(1, 2.0, true, 1.0, z.commands, z.out);
  z.monitor.checkTick(2, 2.0, false, 0.0, z.commands, z.out);  // never commanded: limp too
  EXPECT_TRUE(z.monitor.ok());
}

TEST(InvariantMonitor, TheCommandedHandSpeedAgainstTheHicLimit) {
  Rig r;
  ArmJacobian J = ArmJacobian::Zero();
  J(0, 0) = 0.5;  // the shoulder joint moves the hand 0.5 m per rad along x
  // The reference of joint 0 moving at 1.6 rad/s: 0.8 m/s, within 0.84 m/s.
  for (int k = 0; k < 3; ++k) {
    r.out[0].reference = 0.0016 * k;
    r.tick(k);
  }
  EXPECT_NEAR(r.monitor.referenceSpeed()[0], 1.6, 1e-9);
  r.monitor.checkHandSpeed(2, 0.002, body::Side::right, J);
  EXPECT_TRUE(r.monitor.ok());
  // 2.0 rad/s: 1.0 m/s, beyond 0.84 × 1.1.
  r.out[0].reference += 0.002;
  r.tick(3);
  r.monitor.checkHandSpeed(3, 0.003, body::Side::right, J);
  ASSERT_EQ(r.monitor.count(Invariant::hand_speed), 1u);
  EXPECT_NEAR(r.monitor.first().value, 1.0, 1e-9);
  EXPECT_EQ(r.monitor.first().joint, 0);
  char buf[160];
  EXPECT_NE(std::strstr(r.monitor.describe(buf, sizeof buf), "hand_speed at tick 3"), nullptr) << buf;
}

TEST(InvariantMonitor, AReferenceRestartedByAModeChangeIsNotASpeed) {
  Rig r;
  ArmJacobian J = ArmJacobian::Zero();
  J(0, 0) = 0.5;
  r.commands[0].mode = JointMode::zero_force;
  r.out[0].reference = 0.0;
  r.tick(1);
  r.commands[0].mode = JointMode::angle;  // angle mode begins: the reference jumps to the measured angle
  r.out[0].reference = 1.0;
  r.tick(2);
  r.monitor.checkHandSpeed(2, 0.002, body::Side::right, J);
  EXPECT_TRUE(r.monitor.ok());
  EXPECT_DOUBLE_EQ(r.monitor.referenceSpeed()[0], 0.0);
}

TEST(InvariantMonitor, AReferenceThatFollowsTheJointAtKpsZeroIsNotASpeed) {
  // At Kps = 0 the controller's reference follows the measured angle: when Kps drops to 0 the reference
  // jumps from where it led the joint onto the joint (4 mm at the hand in one tick here), commanding nothing.
  Rig r;
  ArmJacobian J = ArmJacobian::Zero();
  J(0, 0) = 0.5;
  r.out[0].reference = 0.0;
  r.tick(1);
  r.out[0].reference = 0.0008;  // driven: 0.8 rad/s, 0.4 m/s at the hand
  r.tick(2);
  r.monitor.checkHandSpeed(2, 0.002, body::Side::right, J);
  EXPECT_NEAR(r.monitor.referenceSpeed()[0], 0.8, 1e-9);
  r.commands[0].stiffness = 0.0;
  r.out[0].reference = 0.0088;  // onto the measured angle
  r.tick(3);
  r.monitor.checkHandSpeed(3, 0.003, body::Side::right, J);
  r.commands[0].stiffness = 0.5;
  r.out[0].reference = 0.0089;  // driven again from there
  r.tick(4);
  r.monitor.checkHandSpeed(4, 0.004, body::Side::right, J);
  EXPECT_TRUE(r.monitor.ok());
  EXPECT_DOUBLE_EQ(r.monitor.referenceSpeed()[0], 0.0);  // not driven on the tick before
}

TEST(InvariantMonitor, ChecksAllocateNothing) {
  Rig r;
  const ArmJacobian J = ArmJacobian::Constant(0.1);
  r.commands[5].angle = std::numeric_limits<double>::quiet_NaN();  // violations too
  domo::test::AllocationCounter count;
  for (int k = 0; k < 1000; ++k) {
    r.tick(k);
    r.monitor.checkHandSpeed(k, 0.001 * k, body::Side::left, J);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(r.monitor.count(Invariant::finite_command), 1000u);
}
