// The safety monitor: the command watchdog (§5.1) and the HIC-derived speed limit (§4.6.1).
#include "domo/safety/safety_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "allocation_counter.hpp"

namespace domo::safety {
namespace {

using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMode;
using body::index;
using body::Joint;

JointArray<JointCommand> stiffCommands() {
  JointArray<JointCommand> c{};
  for (auto& j : c) j = JointCommand{0.2, 1.0, 0.1, JointMode::angle};
  return c;
}

TEST(CommandWatchdog, ExpiresAfterTheTimeout) {
  CommandWatchdog w(0.125);     // binary-exact times, so "exactly the timeout" is exact
  EXPECT_TRUE(w.expired(0.0));  // no command yet
  w.feed(1.0);
  EXPECT_FALSE(w.expired(1.0));
  EXPECT_FALSE(w.expired(1.125));  // exactly the timeout: not yet
  EXPECT_TRUE(w.expired(1.126));
  EXPECT_TRUE(w.expired(std::numeric_limits<double>::quiet_NaN()));
  w.feed(std::numeric_limits<double>::quiet_NaN());  // ignored: cannot restore control
  EXPECT_TRUE(w.expired(1.2));
  w.feed(1.25);
  EXPECT_FALSE(w.expired(1.3));
}

TEST(SafetyMonitor, DefaultsAndValidation) {
  const SafetyMonitor m;
  EXPECT_DOUBLE_EQ(m.handSpeedLimit(), 0.84);  // §4.6.1
  EXPECT_DOUBLE_EQ(m.params().command_timeout, 0.1);
  SafetyMonitorParams p;
  p.command_timeout = 0.0;
  EXPECT_THROW(SafetyMonitor{p}, std::invalid_argument);
  p = SafetyMonitorParams{};
  p.hand_speed_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SafetyMonitor{p}, std::invalid_argument);
  EXPECT_THROW(SafetyMonitorParams::fromHicTarget(HicParams{}, -5.0), std::invalid_argument);
}

TEST(SafetyMonitor, SpeedLimitFromAnHicTarget) {
  // Domo's Fig. 4-13 parameters and HIC 100 give 0.7977 m/s by the §4.6.1 formula.
  const SafetyMonitorParams p = SafetyMonitorParams::fromHicTarget(HicParams{}, 100.0);
  EXPECT_NEAR(p.hand_speed_limit, 0.79766, 1e-5);
  EXPECT_NEAR(headInjuryCriterion(HicParams{}, p.hand_speed_limit), 100.0, 1e-9);
}

TEST(SafetyMonitor, WatchdogFiresOnTimeAndRestores) {
  SafetyMonitor m;  // 0.1 s timeout
  const JointArray<JointCommand> in = stiffCommands();
  JointArray<JointCommand> out{};
  // Before the first command the arms are limp.
  EXPECT_TRUE(m.filter(0.0, in, out));
  EXPECT_EQ(out[index(Joint::right_elbow_pitch)].mode, JointMode::zero_force);
  // Commands at 100 Hz from t = 0 to 0.5 s, the DSP ticking at 1 kHz.
  double fired_at = -1.0, restored_at = -1.0;
  for (int tick = 0; tick <= 1000; ++tick) {
    const double t = tick * 1e-3;
    if (tick % 10 == 0 && (t <= 0.5 + 1e-9 || t >= 0.8 - 1e-9)) m.commandReceived(t);  // gap 0.5 → 0.8
    const bool expired = m.filter(t, in, out);
    if (tick > 0 && expired && fired_at < 0.0) fired_at = t;
    if (fired_at > 0.0 && !expired && restored_at < 0.0) restored_at = t;
    if (tick >= 1 && t < 0.6) {
      ASSERT_FALSE(expired) << t;  // 10 ms between commands is well inside 0.1 s
    }
  }
  // The last command before the gap is at 0.5 s: the first tick more than 0.1 s later is 0.601 s.
  EXPECT_NEAR(fired_at, 0.601, 1e-9);
  EXPECT_NEAR(restored_at, 0.8, 1e-9);  // control returns on the tick of the first new command
  EXPECT_EQ(m.watchdog().timeouts(), 1u);
}

TEST(SafetyMonitor, TimeoutMakesTheArmsLimpAndKeepsTheRest) {
  SafetyMonitor m;
  const JointArray<JointCommand> in = stiffCommands();
  JointArray<JointCommand> out{};
  m.commandReceived(0.0);
  ASSERT_FALSE(m.filter(0.05, in, out));
  for (std::size_t i = 0; i < body::kJointCount; ++i) EXPECT_EQ(out[i].mode, JointMode::angle);
  ASSERT_TRUE(m.filter(0.2, in, out));
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    const Joint j = static_cast<Joint>(i);
    if (body::isArm(j)) {
      EXPECT_EQ(out[i].mode, JointMode::zero_force) << body::name(j);
      EXPECT_DOUBLE_EQ(out[i].stiffness, 0.0);
      EXPECT_DOUBLE_EQ(out[i].bias_torque, 0.0);
    } else {
      EXPECT_EQ(out[i].mode, JointMode::angle) << body::name(j);  // hands and head hold
      EXPECT_DOUBLE_EQ(out[i].stiffness, 1.0);
    }
  }
}

TEST(SafetyMonitor, ZeroForceThroughTheControllerIsGravityCompensation) {
  // Watchdog and controller together: after the timeout the arm joints command G(Θ) only.
  SafetyMonitor m;
  actuation::JointController c;
  const JointArray<JointCommand> in = stiffCommands();
  JointArray<JointCommand> cmd{};
  JointArray<actuation::JointMeasurement> state{};
  JointArray<double> gravity{};
  JointArray<actuation::JointOutput> out{};
  for (std::size_t i = 0; i < 12; ++i) gravity[i] = 0.5 + 0.1 * static_cast<double>(i);
  m.commandReceived(0.0);
  m.filter(0.5, in, cmd);  // expired
  c.step(cmd, state, gravity, out);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_NEAR(out[i].desired_torque, gravity[i], 1e-12) << i;
}

TEST(SafetyMonitor, ArmSpeedLimitsReachTheController) {
  SafetyMonitor m;
  actuation::JointController c;
  const ArmVector nominal = SafetyMonitor::nominalArmSpeeds(body::Side::left, c.params());
  EXPECT_DOUBLE_EQ(nominal[3], c.params().joints[index(Joint::left_elbow_pitch)].max_speed);
  const ArmVector bounds = leverArmBounds(0.28, 0.27, 0.15);
  const ArmVector limits = m.armSpeedLimits(bounds, nominal);
  EXPECT_NEAR(worstCaseHandSpeed(bounds, limits), 0.84, 1e-12);
  ASSERT_TRUE(SafetyMonitor::applyArmSpeedLimits(body::Side::left, limits, c));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(c.speedLimit(body::armBegin(body::Side::left) + i), limits[i]);
    EXPECT_DOUBLE_EQ(c.speedLimit(body::armBegin(body::Side::right) + i), nominal[i]);  // untouched
  }
  ArmVector bad = limits;
  bad[2] = -1.0;
  EXPECT_FALSE(SafetyMonitor::applyArmSpeedLimits(body::Side::right, bad, c));
  // The measured hand speed check.
  ArmJacobian j = ArmJacobian::Zero();
  j(2, 0) = 0.6;
  Eigen::Matrix<double, 6, 1> qd = Eigen::Matrix<double, 6, 1>::Zero();
  qd[0] = 1.0;  // 0.6 m/s
  EXPECT_FALSE(m.handSpeedExceeded(j, qd));
  qd[0] = 1.5;  // 0.9 m/s
  EXPECT_TRUE(m.handSpeedExceeded(j, qd));
}

TEST(SafetyMonitor, PerTickPathDoesNotAllocate) {
  SafetyMonitor m;
  actuation::JointController c;
  const JointArray<JointCommand> in = stiffCommands();
  JointArray<JointCommand> cmd{};
  JointArray<actuation::JointMeasurement> state{};
  JointArray<double> gravity{};
  JointArray<actuation::JointOutput> out{};
  ArmJacobian j = ArmJacobian::Constant(0.1);
  const ArmVector nominal = SafetyMonitor::nominalArmSpeeds(body::Side::right, c.params());
  domo::test::AllocationCounter count;
  for (int tick = 0; tick < 2000; ++tick) {
    const double t = tick * 1e-3;
    if (tick < 500 && tick % 10 == 0) m.commandReceived(t);
    m.filter(t, in, cmd);
    c.step(cmd, state, gravity, out);
    if (tick % 10 == 0) SafetyMonitor::applyArmSpeedLimits(body::Side::right, m.armSpeedLimits(j, nominal), c);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(m.watchdog().timeouts(), 1u);
}

}  // namespace
}  // namespace domo::safety
