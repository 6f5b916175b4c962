// FaultInjector (fault_injection.hpp) on the KinematicRobot: each fault does what it says to what passes
// through the interface, and nothing else; readState and command allocate nothing.
#include "domo/robot/fault_injection.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include <opencv2/core.hpp>

using namespace domo;
using namespace domo::robot;

namespace {

constexpr std::int64_t kTick = 10'000'000;  // 10 ms

struct Rig {
  KinematicRobot robot;
  FaultInjector faults{robot, 7};
  std::int64_t t = 0;
  Rig() {
    // Every frame's image carries its capture time (ms, mod 256) in the blue channel.
    robot.setCameraScript([](double time, Eye, const RobotState&, CameraFrame& f) {
      f.image.setTo(cv::Scalar(static_cast<int>(std::lround(time * 1000)) % 256 + 1, 50, 50));
    });
  }
  void advance(int ticks = 1) {
    for (int i = 0; i < ticks; ++i, t += kTick) robot.advance(t, kTick);
  }
};

RobotCommand armCommand(double angle) {
  RobotCommand c;
  c.set(Joint::right_shoulder_pitch, JointCommand{angle, 0.8, 0.0, JointMode::angle});
  c.set(Joint::right_elbow_pitch, JointCommand{angle, 0.8, 0.0, JointMode::angle});
  return c;
}

TEST(FaultInjector, WithoutFaultsEverythingPassesThrough) {
  Rig r;
  r.advance();
  RobotState a, b;
  ASSERT_EQ(r.faults.readState(a), Status::ok);
  r.robot.readState(b);
  EXPECT_EQ(a.angle, b.angle);
  ASSERT_TRUE(r.faults.command(armCommand(0.3)).ok());
  EXPECT_EQ(r.robot.commands()[body::index(Joint::right_elbow_pitch)].angle, 0.3);
  CameraFrame f;
  ASSERT_EQ(r.faults.grabFrame(Eye::right, f), Status::ok);
  EXPECT_GE(f.index, 0);
  EXPECT_EQ(r.faults.counts().commands_lost, 0u);
}

TEST(FaultInjector, LostCommandsNeverReachTheRobot) {
  Rig r;
  r.advance();
  ASSERT_TRUE(r.faults.command(armCommand(0.2)).ok());
  r.faults.setCommandLoss(true);
  EXPECT_TRUE(r.faults.command(armCommand(0.5)).ok());  // sent: the loss is on the way
  EXPECT_EQ(r.robot.commands()[body::index(Joint::right_elbow_pitch)].angle, 0.2);
  EXPECT_EQ(r.faults.counts().commands_lost, 1u);
  r.faults.setCommandLoss(false);
  r.faults.command(armCommand(0.5));
  EXPECT_EQ(r.robot.commands()[body::index(Joint::right_elbow_pitch)].angle, 0.5);
}

TEST(FaultInjector, ADeadJointGetsZeroForceModeAndTheOthersTheirCommands) {
  Rig r;
  r.faults.setDeadJoint(Joint::right_elbow_pitch, true);
  r.faults.command(armCommand(0.4));
  const JointCommand& elbow = r.robot.commands()[body::index(Joint::right_elbow_pitch)];
  EXPECT_EQ(elbow.mode, JointMode::zero_force);
  EXPECT_EQ(elbow.stiffness, 0.0);
  const JointCommand& shoulder = r.robot.commands()[body::index(Joint::right_shoulder_pitch)];
  EXPECT_EQ(shoulder.mode, JointMode::angle);
  EXPECT_EQ(shoulder.angle, 0.4);
  EXPECT_EQ(r.faults.counts().dead_commands, 1u);
}

TEST(FaultInjector, ReadingFaultsActOnTheirJointOnly) {
  Rig r;
  JointVector q0 = JointVector::Zero();
  for (Eigen::Index i = 0; i < q0.size(); ++i) q0[i] = 0.01 * double(i);
  r.robot.setAngles(q0);
  r.advance();
  const auto e = static_cast<Eigen::Index>(body::index(Joint::right_elbow_pitch));
  const auto s = static_cast<Eigen::Index>(body::index(Joint::right_shoulder_pitch));
  RobotState st;
  // NaN: the interface layer flags the snapshot invalid.
  r.faults.setReadingFault(Joint::right_elbow_pitch, ReadingFault::nan);
  EXPECT_EQ(r.faults.readState(st), Status::invalid_input);
  EXPECT_TRUE(std::isnan(st.angle[e]));
  EXPECT_EQ(st.angle[s], q0[s]);
  // Bias.
  r.faults.setReadingFault(Joint::right_elbow_pitch, ReadingFault::bias, 0.1);
  r.advance();
  EXPECT_EQ(r.faults.readState(st), Status::ok);
  EXPECT_DOUBLE_EQ(st.angle[e], q0[e] + 0.1);
  // Frozen: the value at the onset, whatever the joint does next.
  r.faults.setReadingFault(Joint::right_elbow_pitch, ReadingFault::frozen);
  r.advance();
  r.faults.readState(st);
  const double held = st.angle[e];
  JointVector q1 = q0;
  q1[e] += 0.5;
  r.robot.setAngles(q1);
  r.advance();
  r.faults.readState(st);
  EXPECT_EQ(st.angle[e], held);
  // Noise: σ 0.01 rad, seeded; the sample standard deviation over 400 reads within 15 %.
  r.faults.setReadingFault(Joint::right_elbow_pitch, ReadingFault::noise, 0.01);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < 400; ++i) {
    r.advance();
    r.faults.readState(st);
    const double d = st.angle[e] - q1[e];
    sum += d;
    sum2 += d * d;
  }
  const double sd = std::sqrt(sum2 / 400 - (sum / 400) * (sum / 400));
  EXPECT_NEAR(sd, 0.01, 0.0015);
  r.faults.clearAll();
  r.advance();
  EXPECT_EQ(r.faults.readState(st), Status::ok);
  EXPECT_EQ(st.angle[e], q1[e]);
}

TEST(FaultInjector, FrameFaults) {
  Rig r;
  CameraFrame f;
  // Black: new frames arrive with a black image.
  r.faults.setFrameFault(Eye::right, FrameFault::black);
  r.advance(4);
  ASSERT_EQ(r.faults.grabFrame(Eye::right, f), Status::ok);
  EXPECT_EQ(cv::countNonZero(f.image.reshape(1)), 0);
  // Stopped: the last frame again, stale, whatever the robot captures.
  r.faults.setFrameFault(Eye::right, FrameFault::stopped);
  const std::int64_t last = f.index;
  r.advance(10);
  EXPECT_EQ(r.faults.grabFrame(Eye::right, f), Status::stale);
  EXPECT_EQ(f.index, last);
  // Frozen: index and stamp go on, the image stays.
  r.faults.setFrameFault(Eye::right, FrameFault::frozen);
  r.advance(4);
  r.faults.grabFrame(Eye::right, f);
  const cv::Vec3b px = f.image.at<cv::Vec3b>(3, 3);
  const double stamp = f.stamp;
  r.advance(4);
  r.faults.grabFrame(Eye::right, f);
  EXPECT_GT(f.stamp, stamp);
  EXPECT_EQ(f.image.at<cv::Vec3b>(3, 3), px);
  // Late: three frames behind, each with its own capture stamp.
  r.faults.setFrameFault(Eye::right, FrameFault::late, 0.0, 3);
  std::vector<double> captured, delivered;
  const double seen = f.stamp;  // the newest frame the injector had seen before
  for (int i = 0; i < 40; ++i) {
    r.advance();
    CameraFrame truth;
    r.robot.grabFrame(Eye::right, truth);
    if (truth.stamp > seen && (captured.empty() || truth.stamp != captured.back())) captured.push_back(truth.stamp);
    if (r.faults.grabFrame(Eye::right, f) == Status::ok) delivered.push_back(f.stamp);
  }
  ASSERT_GE(delivered.size(), 5u);
  for (std::size_t i = 0; i < delivered.size(); ++i) EXPECT_EQ(delivered[i], captured[i]);
  EXPECT_EQ(captured.size() - delivered.size(), 3u);
  // Duplicate: every frame comes twice, renumbered.
  r.faults.setFrameFault(Eye::right, FrameFault::duplicate);
  r.advance(4);
  ASSERT_EQ(r.faults.grabFrame(Eye::right, f), Status::ok);
  CameraFrame g;
  ASSERT_EQ(r.faults.grabFrame(Eye::right, g), Status::ok);
  EXPECT_EQ(g.index, f.index + 1);
  EXPECT_EQ(g.stamp, f.stamp);
  EXPECT_EQ(r.faults.grabFrame(Eye::right, g), Status::stale);
  // Drop with probability 1: nothing new arrives.
  r.faults.setFrameFault(Eye::right, FrameFault::drop, 1.0);
  r.faults.grabFrame(Eye::right, f);
  const std::int64_t held = f.index;
  r.advance(10);
  EXPECT_EQ(r.faults.grabFrame(Eye::right, f), Status::stale);
  EXPECT_EQ(f.index, held);
  EXPECT_GT(r.faults.counts().frames_withheld, 0u);
}

TEST(FaultInjector, AudioStopsOrClips) {
  Rig r;
  r.robot.setAudioScript([](double, std::int16_t* s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<std::int16_t>(i % 2 ? 20000 : -20000);
  });
  AudioChunk c;
  r.faults.setAudioFault(AudioFault::clipped, 0.25);
  r.advance(2);
  ASSERT_EQ(r.faults.readAudio(c), Status::ok);
  ASSERT_GT(c.count, 0u);
  for (std::size_t i = 0; i < c.count; ++i) EXPECT_LE(std::abs(int(c.samples[i])), 8191);
  r.faults.setAudioFault(AudioFault::stopped);
  r.advance(2);
  ASSERT_EQ(r.faults.readAudio(c), Status::ok);
  EXPECT_EQ(c.count, 0u);
}

TEST(FaultInjector, StateAndCommandsAllocateNothing) {
  Rig r;
  r.faults.setReadingFault(Joint::right_elbow_pitch, ReadingFault::noise, 0.01);
  r.faults.setReadingFault(Joint::left_elbow_pitch, ReadingFault::frozen);
  r.faults.setDeadJoint(Joint::right_wrist_pitch, true);
  RobotState st;
  const RobotCommand c = armCommand(0.1);
  r.advance();
  r.faults.readState(st);
  domo::test::AllocationCounter count;
  for (int i = 0; i < 100; ++i) {
    r.faults.readState(st);
    r.faults.command(c);
  }
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
