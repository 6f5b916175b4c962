// The robot interface: commands checked at the interface layer, the KinematicRobot test double,
// and the Slate bridge (resources owned through arbitrators, state imported every cycle).
#include "domo/robot/robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "allocation_counter.hpp"
#include "domo/robot/camera_frame.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"

namespace domo::robot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

JointCommand angleCmd(double angle, double kps = 0.5, double bias = 0.0) {
  JointCommand c;
  c.angle = angle;
  c.stiffness = kps;
  c.bias_torque = bias;
  c.mode = JointMode::angle;
  return c;
}

TEST(RobotInterface, ChecksEveryCommandedJoint) {
  const CommandLimits lim;
  EXPECT_TRUE(checkCommand(Joint::left_elbow_pitch, angleCmd(1.0), lim).ok());
  EXPECT_TRUE(checkCommand(Joint::left_elbow_pitch, angleCmd(kPi, 1.0, 20.0), lim).ok());  // on the limits
  struct Case {
    JointCommand c;
    const char* problem;
  };
  JointCommand bad_mode = angleCmd(0.0);
  bad_mode.mode = static_cast<JointMode>(7);
  const Case cases[] = {
      {angleCmd(kNaN), "angle is not finite"},
      {angleCmd(std::numeric_limits<double>::infinity()), "angle is not finite"},
      {angleCmd(0.0, kNaN), "stiffness is not finite"},
      {angleCmd(0.0, 0.5, kNaN), "bias torque is not finite"},
      {angleCmd(3.2), "angle outside the joint limits"},
      {angleCmd(0.0, 1.01), "stiffness Kps outside [0, 1]"},
      {angleCmd(0.0, -0.01), "stiffness Kps outside [0, 1]"},
      {angleCmd(0.0, 0.5, -20.5), "bias torque above the joint's limit"},
      {bad_mode, "unknown mode"},
  };
  for (const Case& k : cases) {
    const CommandCheck c = checkCommand(Joint::left_elbow_pitch, k.c, lim);
    EXPECT_EQ(c.status, Status::invalid_input) << k.problem;
    EXPECT_EQ(c.joint, static_cast<int>(body::index(Joint::left_elbow_pitch)));
    EXPECT_EQ(c.problem, k.problem);
  }
  // Hands have a 2 N m bias bound by default, arms 20 N m.
  EXPECT_FALSE(checkCommand(Joint::right_finger1, angleCmd(0.0, 0.5, 2.5), lim).ok());
  EXPECT_TRUE(checkCommand(Joint::right_shoulder_yaw, angleCmd(0.0, 0.5, 2.5), lim).ok());
}

TEST(RobotInterface, InvalidCommandsAreNeverForwarded) {
  KinematicRobot robot;
  RobotCommand cmd;
  cmd.set(Joint::right_elbow_pitch, angleCmd(0.7));
  cmd.set(Joint::left_wrist_roll, angleCmd(kNaN));
  const CommandCheck c = robot.command(cmd);
  EXPECT_EQ(c.status, Status::invalid_input);
  EXPECT_EQ(c.joint, static_cast<int>(body::index(Joint::left_wrist_roll)));
  EXPECT_EQ(robot.commandsRejected(), 1u);
  EXPECT_EQ(robot.commandsSent(), 0u);
  EXPECT_EQ(robot.commandCounts()[body::index(Joint::right_elbow_pitch)], 0u);  // the valid joint was not sent either
  EXPECT_EQ(robot.lastRejection().problem, "angle is not finite");
  robot.advance(0, msToNs(10));
  EXPECT_EQ(robot.trueState().angle[static_cast<Eigen::Index>(body::index(Joint::right_elbow_pitch))], 0.0);
  RobotCommand beyond;
  beyond.mask = 1u << 30;
  EXPECT_EQ(robot.command(beyond).status, Status::invalid_input);
}

TEST(RobotInterface, LimitsAreValidated) {
  CommandLimits lim;
  lim.angle_min[3] = 1.0;
  lim.angle_max[3] = 0.0;
  try {
    KinematicRobotParams p;
    p.limits = lim;
    KinematicRobot r(p);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("right_elbow_pitch"), std::string::npos) << e.what();
  }
  lim = CommandLimits{};
  lim.max_bias_torque[0] = kNaN;
  EXPECT_THROW(lim.validate(), std::invalid_argument);
}

TEST(KinematicRobot, TracksCommandsPerfectlyAndScriptsTheSensors) {
  KinematicRobotParams params;
  params.initial_angle[static_cast<Eigen::Index>(body::index(Joint::left_shoulder_yaw))] = 0.3;
  KinematicRobot robot(params);
  robot.setTorqueScript([](double t, const RobotState&, JointVector& tau) { tau[0] = 2.0 * t; });
  robot.setGyroScript([](double t, const RobotState&) { return Vec3(0.0, 0.0, t); });
  RobotState s;
  ASSERT_EQ(robot.readState(s), Status::ok);
  EXPECT_EQ(robot.readState(s), Status::stale);  // nothing new since
  RobotCommand cmd;
  cmd.set(Joint::right_elbow_pitch, angleCmd(0.5));
  JointCommand limp;
  limp.mode = JointMode::zero_force;
  limp.angle = 1.0;
  cmd.set(Joint::left_shoulder_yaw, limp);
  ASSERT_TRUE(robot.command(cmd).ok());
  robot.advance(0, msToNs(10));
  ASSERT_EQ(robot.readState(s), Status::ok);
  const auto elbow = static_cast<Eigen::Index>(body::index(Joint::right_elbow_pitch));
  const auto yaw = static_cast<Eigen::Index>(body::index(Joint::left_shoulder_yaw));
  EXPECT_EQ(s.angle[elbow], 0.5);
  EXPECT_DOUBLE_EQ(s.velocity[elbow], 50.0);  // 0.5 rad in 10 ms
  EXPECT_EQ(s.angle[yaw], 0.3);               // zero force: stays where it is
  EXPECT_DOUBLE_EQ(s.stamp, 0.01);
  EXPECT_DOUBLE_EQ(s.torque[0], 0.02);
  EXPECT_DOUBLE_EQ(s.head_gyro.z(), 0.01);
  EXPECT_EQ(s.sequence, 1u);
  robot.advance(msToNs(10), msToNs(10));
  robot.readState(s);
  EXPECT_EQ(s.velocity[elbow], 0.0);
}

TEST(KinematicRobot, CameraFramesCarryStampPoseAndIntrinsics) {
  KinematicRobot robot;
  StereoFrame pair;
  for (int i = 0; i < 5; ++i) robot.advance(i * msToNs(10), msToNs(10));  // t = 50 ms
  ASSERT_EQ(robot.grabStereo(pair), Status::ok);
  EXPECT_EQ(pair.right.index, 1);  // 30 Hz: frame 1 captured at 33.3 ms
  EXPECT_NEAR(pair.right.stamp, 1.0 / 30.0, 1e-12);
  EXPECT_EQ(pair.left.eye, Eye::left);
  EXPECT_EQ(pair.right.image.cols, 320);
  EXPECT_EQ(pair.right.image.rows, 240);
  EXPECT_EQ(pair.right.image.type(), CV_8UC3);
  // The eyes look along +x of {W}; the right eye is 35 mm to the right (−y).
  const Vec3 d = pair.left.T_W_C.translation() - pair.right.T_W_C.translation();
  EXPECT_NEAR(d.y(), 0.07, 1e-12);
  EXPECT_NEAR((pair.right.T_W_C.linear() * Vec3::UnitZ() - Vec3::UnitX()).norm(), 0.0, 1e-12);
  robot.setCameraScript([](double, Eye eye, const RobotState&, CameraFrame& f) {
    f.image.setTo(cv::Scalar(eye == Eye::right ? 10 : 20, 0, 0));
  });
  CameraFrame f;
  ASSERT_EQ(robot.grabFrame(Eye::left, f), Status::ok);
  EXPECT_EQ(f.image.at<cv::Vec3b>(5, 5)[0], 20);
  // A second grab into the same frame reuses its image buffer.
  const uchar* data = f.image.data;
  robot.grabFrame(Eye::left, f);
  EXPECT_EQ(f.image.data, data);
}

TEST(KinematicRobot, MicrophoneAndSpeech) {
  KinematicRobot robot;
  robot.setAudioScript([](double, std::int16_t* s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<std::int16_t>(i);
  });
  AudioChunk chunk;
  for (int i = 0; i < 2; ++i) robot.advance(i * msToNs(10), msToNs(10));
  ASSERT_EQ(robot.readAudio(chunk), Status::ok);
  EXPECT_EQ(chunk.count, 320u);  // 20 ms at 16 kHz
  EXPECT_EQ(chunk.samples[319], 319);
  EXPECT_EQ(chunk.stamp, 0.0);
  robot.advance(msToNs(20), msToNs(10));
  robot.readAudio(chunk);
  EXPECT_EQ(chunk.count, 160u);
  EXPECT_DOUBLE_EQ(chunk.stamp, 0.02);
  EXPECT_EQ(robot.say(""), Status::invalid_input);
  EXPECT_EQ(robot.say("Domo take"), Status::ok);
  EXPECT_TRUE(robot.speaking());
  EXPECT_EQ(robot.spoken(), (std::vector<std::string>{"Domo take"}));
}

// --- the bridge ----------------------------------------------------------------------------------

class Arm : public slate::Module {
 public:
  Arm(slate::Process& p, std::string name, RobotBridge& bridge, double priority, double angle)
      : Module(p, std::move(name)), out_(bridge.claimArm(*this, Side::left, priority)) {
    addThread("cmd", 10, [this, angle] {
      if (!enabled) return;
      ArmCommand a;
      for (auto& j : a.joints) j = angleCmd(angle);
      out_.write(a);
    });
  }
  bool enabled = true;

 private:
  slate::Writer<ArmCommand> out_;
};

TEST(RobotBridge, OnlyTheOwnerCommandsAnArm) {
  SteppedClock clock;
  KinematicRobot robot;
  clock.attach(robot);
  slate::Process p(clock);
  RobotBridge bridge(p, robot);
  auto& low = p.add<Arm>("Low", bridge, 1.0, 0.2);
  auto& high = p.add<Arm>("High", bridge, 2.0, kNaN);  // High's command is invalid
  const auto shoulder = static_cast<Eigen::Index>(body::armBegin(Side::left));
  high.enabled = false;
  p.runCycles(3);
  EXPECT_EQ(bridge.owner(Resource::left_arm), low.id());
  EXPECT_EQ(bridge.ownerName(Resource::left_arm), p.moduleName(low.id()));
  EXPECT_EQ(bridge.ownerName(Resource::right_arm), "none");  // nobody claimed it
  EXPECT_EQ(robot.trueState().angle[shoulder], 0.2);
  EXPECT_EQ(bridge.state().angle[shoulder], 0.2);  // the state imported at the start of cycle 2
  // High takes the arm: its NaN command is rejected at the bridge and never reaches the robot; the
  // arm is not commanded by Low either (Low is not the owner).
  high.enabled = true;
  const std::uint64_t low_commands = robot.commandCounts()[static_cast<std::size_t>(shoulder)];
  p.runCycles(5);
  EXPECT_EQ(bridge.owner(Resource::left_arm), high.id());
  EXPECT_EQ(bridge.rejected(Resource::left_arm), 5u);
  EXPECT_EQ(bridge.lastRejection(Resource::left_arm).problem, "angle is not finite");
  EXPECT_EQ(robot.commandCounts()[static_cast<std::size_t>(shoulder)], low_commands);
  EXPECT_EQ(robot.commandsRejected(), 0u);  // caught before the robot
  EXPECT_EQ(robot.trueState().angle[shoulder], 0.2);
  // High stops and releases: the arm goes back to Low.
  high.enabled = false;
  high.release(bridge.arbitrator(Resource::left_arm));
  p.runCycles(2);
  EXPECT_EQ(bridge.owner(Resource::left_arm), low.id());
  EXPECT_GT(robot.commandCounts()[static_cast<std::size_t>(shoulder)], low_commands);
  // Other resources are untouched.
  EXPECT_EQ(robot.commandCounts()[body::index(Joint::right_shoulder_pitch)], 0u);
}

// A parameterised module instantiated once per arm (thesis §5.2.1: "multiple module instances
// acting on different robot limbs").
class RetractArm : public slate::Module {
 public:
  RetractArm(slate::Process& p, RobotBridge& bridge, Side side)
      : Module(p, "RetractArm." + std::string(body::sideName(side))), out_(bridge.claimArm(*this, side, 1.0)) {
    const double angle = side == Side::right ? -0.3 : 0.3;
    addThread("hold", 20, [this, angle] {
      ArmCommand a;
      for (auto& j : a.joints) j = angleCmd(angle);
      out_.write(a);
    });
  }

 private:
  slate::Writer<ArmCommand> out_;
};

TEST(RobotBridge, OneModuleClassPerLimb) {
  SteppedClock clock;
  KinematicRobot robot;
  clock.attach(robot);
  slate::Process p(clock);
  RobotBridge bridge(p, robot);
  auto& right = p.add<RetractArm>(bridge, Side::right);
  auto& left = p.add<RetractArm>(bridge, Side::left);
  p.runCycles(4);
  EXPECT_EQ(bridge.owner(Resource::right_arm), right.id());
  EXPECT_EQ(bridge.owner(Resource::left_arm), left.id());
  for (std::size_t k = 0; k < body::kArmDof; ++k) {
    EXPECT_EQ(robot.trueState().angle[static_cast<Eigen::Index>(body::armBegin(Side::right) + k)], -0.3);
    EXPECT_EQ(robot.trueState().angle[static_cast<Eigen::Index>(body::armBegin(Side::left) + k)], 0.3);
  }
  EXPECT_NE(p.wiring().find("module RetractArm.left\n  thread hold every 20 ms\n  writes LeftArmCommand"),
            std::string::npos)
      << p.wiring();
}

class Speaker : public slate::Module {
 public:
  Speaker(slate::Process& p, RobotBridge& bridge) : Module(p, "Speaker"), out_(bridge.claimVoice(*this, 1.0)) {
    addThread("talk", 10, [this] {
      if (process().cycle().index == 2 || process().cycle().index == 6) u_.say("Domo give");
      out_.write(u_);  // every cycle: the same utterance is a repeat
    });
  }

 private:
  slate::Writer<Utterance> out_;
  Utterance u_;
};

TEST(RobotBridge, SpeaksEachNewUtteranceOnce) {
  SteppedClock clock;
  KinematicRobot robot;
  clock.attach(robot);
  slate::Process p(clock);
  RobotBridge bridge(p, robot);
  p.add<Speaker>(bridge);
  p.runCycles(10);
  EXPECT_EQ(bridge.utterancesSpoken(), 2u);
  EXPECT_EQ(robot.spoken(), (std::vector<std::string>{"Domo give", "Domo give"}));
}

TEST(RobotBridge, TheTickWithTheRobotAllocatesNothing) {
  SteppedClock clock;
  KinematicRobot robot;
  clock.attach(robot);
  slate::Process p(clock);
  RobotBridge bridge(p, robot);
  auto& low = p.add<Arm>("Low", bridge, 1.0, 0.2);
  auto& high = p.add<Arm>("High", bridge, 2.0, 0.4);
  p.add<Speaker>(bridge);
  p.start();
  domo::test::AllocationCounter count;
  for (int k = 0; k < 200; ++k) {
    high.enabled = (k / 20) % 2 == 0;
    if (!high.enabled) high.release(bridge.arbitrator(Resource::left_arm));
    p.runCycles(1);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(bridge.arbitrator(Resource::left_arm).ownerChanges(), 5u);
  EXPECT_GT(bridge.commandsSent(), 150u);
  (void)low;
}

}  // namespace
}  // namespace domo::robot
