// The 29-joint DSP-layer controller: parameters, Eq. 4.4 and Eq. 4.2 per joint, safe states for bad
// input, and no allocation in step().
#include "domo/actuation/joint_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"

namespace domo::actuation {
namespace {

using body::index;
using body::Joint;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Io {
  JointArray<JointCommand> cmd{};
  JointArray<JointMeasurement> state{};
  JointArray<double> gravity{};
  JointArray<JointOutput> out{};
};

JointCommand angleCommand(double angle, double kps, double bias = 0.0) {
  return JointCommand{angle, kps, bias, JointMode::angle};
}

TEST(JointControllerParams, DomoDefaults) {
  const JointControllerParams p = domoJointControllerParams();
  EXPECT_DOUBLE_EQ(p.rate_hz, 1000.0);  // §5.1
  EXPECT_NO_THROW(validate(p));
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    const Joint j = static_cast<Joint>(i);
    EXPECT_EQ(p.joints[i].is_sea, body::isSea(j)) << body::name(j);
    if (body::isArm(j)) {
      EXPECT_DOUBLE_EQ(p.joints[i].sea.spring_stiffness, 91.0e3);  // §4.2.1
    }
    if (body::isHand(j)) {
      EXPECT_DOUBLE_EQ(p.joints[i].sea.spring_stiffness, 21.0e3);  // §4.2.1
    }
    if (p.joints[i].is_sea) {
      // τ_desired can never ask for more than the actuator's stall force.
      EXPECT_LE(p.joints[i].max_torque, SeaModel(p.joints[i].sea).maxJointTorque() + 1e-9) << body::name(j);
    }
  }
  // The arm SEAs have N² I = 12 kg (Fig. 4-13's Mrotor).
  EXPECT_NEAR(SeaModel(p.joints[index(Joint::left_elbow_pitch)].sea).reflectedMass(), 12.0, 1e-9);
}

TEST(JointControllerParams, InvalidParamsNameTheJointAndField) {
  JointControllerParams p = domoJointControllerParams();
  p.joints[index(Joint::right_elbow_pitch)].sea.spring_stiffness = -1.0;
  try {
    JointController c(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("right_elbow_pitch"), std::string::npos) << msg;
    EXPECT_NE(msg.find("sea.spring_stiffness"), std::string::npos) << msg;
  }
  p = domoJointControllerParams();
  p.joints[index(Joint::eyelids)].min_angle = 2.0;  // above max_angle
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = domoJointControllerParams();
  p.joints[index(Joint::left_finger1)].angle.kpp = kNaN;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = domoJointControllerParams();
  p.rate_hz = 0.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(JointControllerParams, ModelLimitsAreApplied) {
  JointControllerParams p = domoJointControllerParams();
  JointArray<double> lower{}, upper{}, velocity{}, effort{};
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    lower[i] = -0.5 - 0.01 * static_cast<double>(i);
    upper[i] = 0.5 + 0.01 * static_cast<double>(i);
    velocity[i] = 2.0;
    effort[i] = 1000.0;  // larger than ours: ours stays
  }
  const std::size_t e = index(Joint::left_elbow_pitch);
  effort[e] = 20.0;  // smaller than ours (24 N m): taken
  const std::size_t pan = index(Joint::neck_pan);
  lower[pan] = -kInf;  // a continuous joint
  upper[pan] = kInf;
  const double shoulder_torque = p.joints[0].max_torque;
  applyModelLimits(p, lower, upper, velocity, effort);
  EXPECT_NO_THROW(validate(p));
  EXPECT_DOUBLE_EQ(p.joints[e].max_torque, 20.0);
  EXPECT_DOUBLE_EQ(p.joints[0].max_torque, shoulder_torque);
  EXPECT_DOUBLE_EQ(p.joints[e].min_angle, lower[e]);
  EXPECT_DOUBLE_EQ(p.joints[e].max_speed, 2.0);
  // A continuous joint is never clamped.
  JointController c(p);
  JointArray<JointCommand> cmd{};
  JointArray<JointMeasurement> state{};
  JointArray<double> g{};
  JointArray<JointOutput> out{};
  cmd[pan] = angleCommand(10.0, 1.0);
  c.step(cmd, state, g, out);
  EXPECT_FALSE(out[pan].status.has(JointStatus::angle_clamped));
  // NaN limits are rejected.
  lower[3] = kNaN;
  applyModelLimits(p, lower, upper, velocity, effort);
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(JointController, StepIsNoexcept) {
  JointController c;
  Io io;
  static_assert(noexcept(c.step(io.cmd, io.state, io.gravity, io.out)));
  SUCCEED();
}

TEST(JointController, StartsInZeroForceModeWithGravityCompensation) {
  JointController c;
  Io io;  // default commands are zero_force
  for (std::size_t i = 0; i < body::kJointCount; ++i) io.gravity[i] = 0.001 * static_cast<double>(i);
  c.step(io.cmd, io.state, io.gravity, io.out);
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    EXPECT_NEAR(io.out[i].desired_torque, 0.001 * static_cast<double>(i), 1e-12) << i;  // G
    EXPECT_FALSE(io.out[i].status.faulted()) << i;
  }
}

TEST(JointController, SeaJointRunsEq44ThenEq42) {
  const JointControllerParams p = domoJointControllerParams();
  JointController c(p);
  Io io;
  const std::size_t e = index(Joint::right_elbow_pitch);
  const JointParams& jp = p.joints[e];
  io.cmd[e] = angleCommand(0.3005, 0.5, 0.2);  // within one tick of the speed limit from 0.3
  io.state[e] = JointMeasurement{0.3, 0.1, 1.0};
  io.gravity[e] = 2.0;  // holding torque
  c.step(io.cmd, io.state, io.gravity, io.out);
  // Eq. 4.4: Ep = 0.0005, ∫ = 5e-7; τ = 0.5 (Kpp Ep + Kpi ∫ − Kpd θ̇) + G + τ_bias.
  const double tau = 0.5 * (jp.angle.kpp * 0.0005 + jp.angle.kpi * 5e-7 - jp.angle.kpd * 0.1) + 2.2;
  EXPECT_NEAR(io.out[e].desired_torque, tau, 1e-12);
  EXPECT_NEAR(io.out[e].reference, 0.3005, 1e-12);
  // Eq. 4.2 in the SEA's force units (first tick: Ė_f = 0): F = Kff F_d + Kfp (F_d − F_s).
  const double r = jp.sea.lever_arm;
  const double fd = tau / r, fs = 1.0 / r;
  const double f = jp.force.kff * fd + jp.force.kfp * (fd - fs);
  EXPECT_NEAR(io.out[e].motor_force, f, 1e-9);
  EXPECT_NEAR(io.out[e].motor_command, f * r, 1e-9);
  EXPECT_EQ(io.out[e].status.bits, JointStatus::ok);
}

TEST(JointController, StiffJointAppliesTheDesiredTorque) {
  JointController c;
  Io io;
  const std::size_t n = index(Joint::neck_pan);
  io.cmd[n] = angleCommand(0.0, 1.0);
  io.state[n] = JointMeasurement{0.0, 0.0, kNaN};  // no spring sensor on a stiff joint: ignored
  io.gravity[n] = -0.05;
  c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_NEAR(io.out[n].desired_torque, -0.05, 1e-12);
  EXPECT_NEAR(io.out[n].motor_command, -0.05, 1e-12);
  EXPECT_DOUBLE_EQ(io.out[n].motor_force, 0.0);
  EXPECT_FALSE(io.out[n].status.faulted());
}

// Each bad input puts that joint in its safe state and reports it; the other joints are unaffected.
struct BadInputCase {
  const char* what;
  JointCommand cmd;
  JointMeasurement state;
  double gravity;
  std::uint16_t expected_bit;
};

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, NeverBecomesAMotorCommand) {
  const BadInputCase& bc = GetParam();
  JointController c;
  Io io;
  const std::size_t s = index(Joint::left_shoulder_pitch);
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    io.cmd[i] = angleCommand(0.1, 1.0);
    io.gravity[i] = 1.0;
  }
  // A few good ticks first (so "last good G" and the reference exist).
  for (int k = 0; k < 10; ++k) c.step(io.cmd, io.state, io.gravity, io.out);
  io.cmd[s] = bc.cmd;
  io.state[s] = bc.state;
  io.gravity[s] = bc.gravity;
  c.step(io.cmd, io.state, io.gravity, io.out);
  const JointOutput& o = io.out[s];
  EXPECT_TRUE(o.status.has(static_cast<JointStatus::Bits>(bc.expected_bit))) << bc.what;
  EXPECT_TRUE(o.status.faulted()) << bc.what;
  EXPECT_TRUE(std::isfinite(o.desired_torque) && std::isfinite(o.motor_command) && std::isfinite(o.motor_force))
      << bc.what;
  if (bc.expected_bit == JointStatus::invalid_command ||
      (bc.expected_bit == JointStatus::invalid_state && std::isnan(bc.state.angle))) {
    // Safe state: zero force, i.e. gravity compensation only: τ = G = 1.
    EXPECT_NEAR(o.desired_torque, 1.0, 1e-12) << bc.what;
  }
  if (bc.expected_bit == JointStatus::invalid_state && std::isnan(bc.state.spring_torque)) {
    EXPECT_DOUBLE_EQ(o.motor_command, 0.0) << bc.what;  // motor off, the spring is passive
  }
  if (bc.expected_bit == JointStatus::invalid_gravity) {
    // The last finite G (1) is used: the same torque as the good joint next to it.
    EXPECT_NEAR(o.desired_torque, io.out[index(Joint::left_shoulder_roll)].desired_torque, 1e-12);
  }
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    if (i != s) {
      EXPECT_FALSE(io.out[i].status.faulted()) << bc.what << " leaked into joint " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    JointController, BadInput,
    ::testing::Values(
        BadInputCase{"NaN angle", {kNaN, 1.0, 0.0, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"Inf angle", {kInf, 1.0, 0.0, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"Kps 1.5", {0.1, 1.5, 0.0, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"Kps -0.1", {0.1, -0.1, 0.0, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"NaN Kps", {0.1, kNaN, 0.0, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"NaN bias", {0.1, 1.0, kNaN, JointMode::angle}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{"unknown mode", {0.1, 1.0, 0.0, static_cast<JointMode>(7)}, {}, 1.0, JointStatus::invalid_command},
        BadInputCase{
            "NaN measured angle", {0.1, 1.0, 0.0, JointMode::angle}, {kNaN, 0.0, 0.0}, 1.0, JointStatus::invalid_state},
        BadInputCase{
            "Inf velocity", {0.1, 1.0, 0.0, JointMode::angle}, {0.0, -kInf, 0.0}, 1.0, JointStatus::invalid_state},
        BadInputCase{
            "NaN spring torque", {0.1, 1.0, 0.0, JointMode::angle}, {0.0, 0.0, kNaN}, 1.0, JointStatus::invalid_state},
        BadInputCase{"NaN gravity", {0.1, 1.0, 0.0, JointMode::angle}, {}, kNaN, JointStatus::invalid_gravity}));

TEST(JointController, RecoversWhenInputsBecomeValidAgain) {
  JointController c;
  Io io;
  const std::size_t w = index(Joint::right_wrist_pitch);
  io.cmd[w] = angleCommand(kNaN, 1.0);
  c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_TRUE(io.out[w].status.has(JointStatus::invalid_command));
  io.cmd[w] = angleCommand(0.0, 1.0);
  c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_EQ(io.out[w].status.bits, JointStatus::ok);
}

TEST(JointController, RandomGarbageNeverProducesNonFiniteOrUnboundedCommands) {
  const JointControllerParams p = domoJointControllerParams();
  JointController c(p);
  Rng rng(20070101);
  Io io;
  auto garbage = [&rng]() {
    switch (rng.uniformInt(0, 6)) {
      case 0: return kNaN;
      case 1: return kInf;
      case 2: return -kInf;
      case 3: return rng.uniform(-1e12, 1e12);
      default: return rng.uniform(-2.0, 2.0);
    }
  };
  int faults = 0;
  for (int tick = 0; tick < 20000; ++tick) {
    for (std::size_t i = 0; i < body::kJointCount; ++i) {
      io.cmd[i] = JointCommand{garbage(), rng.bernoulli(0.5) ? rng.uniform(0, 1) : garbage(), garbage(),
                               static_cast<JointMode>(rng.uniformInt(0, 2))};
      io.state[i] = JointMeasurement{garbage(), garbage(), garbage()};
      io.gravity[i] = garbage();
    }
    c.step(io.cmd, io.state, io.gravity, io.out);
    for (std::size_t i = 0; i < body::kJointCount; ++i) {
      const JointOutput& o = io.out[i];
      ASSERT_TRUE(std::isfinite(o.desired_torque) && std::isfinite(o.motor_command)) << tick << " " << i;
      ASSERT_LE(std::abs(o.desired_torque), p.joints[i].max_torque);
      if (p.joints[i].is_sea) {
        ASSERT_LE(std::abs(o.motor_force), p.joints[i].sea.max_force);
      } else {
        ASSERT_LE(std::abs(o.motor_command), p.joints[i].max_torque);
      }
      faults += o.status.faulted() ? 1 : 0;
    }
  }
  EXPECT_GT(faults, 0);
}

TEST(JointController, DesiredAngleIsClampedToTheJointLimits) {
  const JointControllerParams p = domoJointControllerParams();
  JointController c(p);
  Io io;
  const std::size_t e = index(Joint::left_eye_pan);
  io.cmd[e] = angleCommand(5.0, 1.0);
  for (int k = 0; k < 2000; ++k) c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_TRUE(io.out[e].status.has(JointStatus::angle_clamped));
  EXPECT_NEAR(io.out[e].reference, p.joints[e].max_angle, 1e-12);
  EXPECT_FALSE(io.out[e].status.faulted());  // clamping is a report, not a fault
}

TEST(JointController, SpeedLimitSetsTheReferenceRate) {
  JointController c;
  Io io;
  const std::size_t e = index(Joint::right_elbow_pitch);
  EXPECT_FALSE(c.setSpeedLimit(e, kNaN));
  EXPECT_FALSE(c.setSpeedLimit(e, -1.0));
  EXPECT_FALSE(c.setSpeedLimit(body::kJointCount, 1.0));
  ASSERT_TRUE(c.setSpeedLimit(e, 0.5));
  EXPECT_DOUBLE_EQ(c.speedLimit(e), 0.5);
  io.cmd[e] = angleCommand(1.0, 1.0);
  for (int k = 0; k < 200; ++k) c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_NEAR(io.out[e].reference, 0.1, 1e-9);  // 200 ms at 0.5 rad/s
  EXPECT_TRUE(io.out[e].status.has(JointStatus::speed_limited));
}

TEST(JointController, TorqueIsSaturated) {
  const JointControllerParams p = domoJointControllerParams();
  JointController c(p);
  Io io;
  const std::size_t f = index(Joint::right_finger0);
  io.cmd[f] = angleCommand(0.0, 1.0, 100.0);  // an absurd bias torque for a finger
  c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_TRUE(io.out[f].status.has(JointStatus::torque_saturated));
  EXPECT_DOUBLE_EQ(io.out[f].desired_torque, p.joints[f].max_torque);
}

TEST(JointController, ZeroForceModeIgnoresBiasAndFollowsTheArm) {
  JointController c;
  Io io;
  const std::size_t s = index(Joint::right_shoulder_yaw);
  io.cmd[s] = JointCommand{1.0, 1.0, 5.0, JointMode::zero_force};
  io.state[s] = JointMeasurement{0.4, 0.0, 0.0};
  io.gravity[s] = 0.7;
  c.step(io.cmd, io.state, io.gravity, io.out);
  EXPECT_NEAR(io.out[s].desired_torque, 0.7, 1e-12);
  EXPECT_NEAR(io.out[s].reference, 0.4, 1e-12);
}

TEST(JointController, StepDoesNotAllocate) {
  JointController c;
  Io io;
  Rng rng(7);
  for (std::size_t i = 0; i < body::kJointCount; ++i) {
    io.cmd[i] = angleCommand(rng.uniform(-1, 1), rng.uniform(0, 1), rng.uniform(-0.1, 0.1));
    io.state[i] = JointMeasurement{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    io.gravity[i] = rng.uniform(-1, 1);
  }
  io.cmd[3].angle = kNaN;  // the fault path too
  io.state[5].spring_torque = kNaN;
  domo::test::AllocationCounter count;
  for (int k = 0; k < 1000; ++k) c.step(io.cmd, io.state, io.gravity, io.out);
  c.setSpeedLimit(0, 0.3);
  c.reset();
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace domo::actuation
