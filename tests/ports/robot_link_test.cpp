// The robot across processes: RobotServer serves a KinematicRobot on ports, RemoteRobot is the robot
// a behavior process sees; a RobotBridge and a Slate module run on it unchanged, on LocalTransport
// and on DDS.
#include "domo/ports/robot_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "allocation_counter.hpp"
#include "domo/core/clock.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/slate/local_transport.hpp"
#include "domo/slate/process.hpp"
#include "test_topics.hpp"
#ifdef DOMO_PORTS_WITH_DDS
#include "domo/ports/dds_transport.hpp"
#endif

namespace domo::ports {
namespace {

using body::Joint;
using body::kJointCount;
using robot::JointMode;
using robot::RobotCommand;
using robot::RobotState;

RobotState distinctState() {
  RobotState s;
  s.stamp = 12.345;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(kJointCount); ++i) {
    s.angle[i] = 0.01 * static_cast<double>(i) - 0.1;
    s.velocity[i] = -0.02 * static_cast<double>(i);
    s.torque[i] = 0.5 + static_cast<double>(i);
  }
  return s;
}

TEST(RobotLink, AStateCrossesAsAJointStateAndBack) {
  const RobotState s = distinctState();
  JointState m;
  toJointState(s, m);
  ASSERT_EQ(m.count, kJointCount);
  EXPECT_EQ(m.name[3].view(), "right_elbow_pitch");
  EXPECT_EQ(m.position[3], s.angle[3]);
  EXPECT_EQ(m.effort[28], s.torque[28]);
  RobotState back;
  ASSERT_TRUE(fromJointState(m, back));
  EXPECT_EQ(back.angle, s.angle);
  EXPECT_EQ(back.velocity, s.velocity);
  EXPECT_EQ(back.torque, s.torque);

  // Any order of the names (a ROS 2 publisher need not use Domo's).
  std::swap(m.name[0], m.name[28]);
  std::swap(m.position[0], m.position[28]);
  std::swap(m.velocity[0], m.velocity[28]);
  std::swap(m.effort[0], m.effort[28]);
  RobotState shuffled;
  ASSERT_TRUE(fromJointState(m, shuffled));
  EXPECT_EQ(shuffled.angle, s.angle);

  // A joint named twice, a name that is not Domo's, a joint missing: refused, nothing written.
  RobotState untouched;
  JointState twice = m;
  twice.name[1] = twice.name[2];
  EXPECT_FALSE(fromJointState(twice, untouched));
  JointState unknown = m;
  unknown.name[5].set("tail");
  EXPECT_FALSE(fromJointState(unknown, untouched));
  JointState missing = m;
  missing.count = kJointCount - 1;
  EXPECT_FALSE(fromJointState(missing, untouched));
  EXPECT_EQ(untouched.angle, RobotState{}.angle);
}

TEST(RobotLink, ACommandCarriesOnlyItsCommandedJoints) {
  RobotCommand c;
  c.set(Joint::left_elbow_pitch, {0.7, 0.4, 1.5, JointMode::angle});
  c.set(Joint::neck_pan, {-0.2, 1.0, 0.0, JointMode::angle});
  c.set(Joint::right_finger1, {0.0, 0.0, 0.0, JointMode::zero_force});
  JointCommands m;
  toJointCommands(c, m);
  ASSERT_EQ(m.count, 3u);
  EXPECT_EQ(m.name[0].view(), "left_elbow_pitch");  // joints.hpp order
  EXPECT_EQ(m.name[1].view(), "right_finger1");
  EXPECT_EQ(m.name[2].view(), "neck_pan");
  EXPECT_EQ(m.mode[1], 1);
  RobotCommand back;
  ASSERT_TRUE(fromJointCommands(m, back));
  EXPECT_EQ(back.mask, c.mask);
  const auto& j = back.joints[body::index(Joint::left_elbow_pitch)];
  EXPECT_EQ(j.angle, 0.7);
  EXPECT_EQ(j.stiffness, 0.4);
  EXPECT_EQ(j.bias_torque, 1.5);
  EXPECT_EQ(back.joints[body::index(Joint::right_finger1)].mode, JointMode::zero_force);

  JointCommands bad = m;
  bad.name[2] = bad.name[0];  // one joint twice
  EXPECT_FALSE(fromJointCommands(bad, back));
  bad = m;
  bad.mode[0] = 3;
  EXPECT_FALSE(fromJointCommands(bad, back));
  bad = m;
  bad.name[0].set("tail");
  EXPECT_FALSE(fromJointCommands(bad, back));
  EXPECT_EQ(back.mask, c.mask);  // untouched by the refusals
}

// A module of the behavior process: holds the left arm at fixed angles.
class HoldLeftArm : public slate::Module {
 public:
  HoldLeftArm(slate::Process& p, robot::RobotBridge& bridge)
      : Module(p, "HoldLeftArm"), out_(bridge.claimArm(*this, body::Side::left, 1.0)) {
    addThread("hold", 10, [this] {
      robot::ArmCommand a;
      for (std::size_t i = 0; i < a.joints.size(); ++i)
        a.joints[i] = {0.1 * static_cast<double>(i + 1), 0.5, 0.0, JointMode::angle};
      out_.write(a);
    });
  }

 private:
  slate::Writer<robot::ArmCommand> out_;
};

std::unique_ptr<slate::Transport> makeTransport(bool dds, std::uint32_t domain) {
#ifdef DOMO_PORTS_WITH_DDS
  if (dds) {
    DdsTransportParams p;
    p.domain_id = domain;
    return std::make_unique<DdsTransport>(p);
  }
#else
  (void)domain;
  if (dds) return nullptr;
#endif
  return std::make_unique<slate::LocalTransport>();
}

class Split : public ::testing::TestWithParam<bool> {};

TEST_P(Split, ABehaviorProcessCommandsARobotServedByAnotherThroughPorts) {
  auto transport = makeTransport(GetParam(), 79);
  if (!transport) GTEST_SKIP() << "built without Cyclone DDS";
  // The robot's side.
  robot::KinematicRobotParams kp;
  kp.initial_angle = robot::JointVector::Constant(0.05);
  robot::KinematicRobot kinematic(kp);
  SteppedClock robot_clock;
  robot_clock.attach(kinematic);
  const RobotLinkTopics topics{test::T("robot/joint_state"), test::T("robot/joint_commands")};
  RobotServer server(kinematic, *transport, topics);
  // The behavior side: a RobotBridge and a module on the RemoteRobot, as on a local robot.
  RemoteRobot remote(*transport, topics);
  SteppedClock clock;
  slate::Process behavior(clock, slate::ProcessParams{"behavior"});
  robot::RobotBridge bridge(behavior, remote);
  behavior.add<HoldLeftArm>(bridge);

  const std::size_t elbow = body::index(Joint::left_elbow_pitch);
  bool reached = false;
  for (int cycle = 0; cycle < 300 && !reached; ++cycle) {
    robot_clock.advanceNs(10000000);  // the robot moves on 10 ms
    server.step();                    // applies the commands received, publishes its state
    if (GetParam()) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // DDS delivers
    behavior.runCycle();  // reads the state, the module commands, the bridge sends
    if (GetParam()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    reached = bridge.stateStatus() == Status::ok &&
              std::abs(bridge.state().angle[static_cast<Eigen::Index>(elbow)] - 0.4) < 1e-12;
  }
  ASSERT_TRUE(reached) << "the left elbow never read back at its commanded 0.4 rad";
  // The robot got the module's command for the left arm and nothing else.
  EXPECT_EQ(kinematic.commands()[elbow].angle, 0.4);
  EXPECT_EQ(kinematic.commands()[elbow].stiffness, 0.5);
  EXPECT_GT(kinematic.commandCounts()[elbow], 0u);
  EXPECT_EQ(kinematic.commandCounts()[body::index(Joint::right_elbow_pitch)], 0u);
  // The state the behavior process sees is the robot's.
  EXPECT_EQ(bridge.state().angle[0], 0.05);  // the right arm, not commanded, stays where it was
  EXPECT_NEAR(bridge.state().stamp, kinematic.time(), 0.0201);
  EXPECT_EQ(server.commandsRefused(), 0u);
  EXPECT_GT(server.commandsApplied(), 0u);
  EXPECT_EQ(remote.malformedStates(), 0u);
}

TEST_P(Split, ServingAndReadingTheRobotMakeNoAllocation) {
  // operator new only (libdomo's code); on DDS, Cyclone's own malloc calls are not counted.
  auto transport = makeTransport(GetParam(), 80);
  if (!transport) GTEST_SKIP() << "built without Cyclone DDS";
  robot::KinematicRobot kinematic;
  SteppedClock robot_clock;
  robot_clock.attach(kinematic);
  const RobotLinkTopics topics{test::T("alloc/joint_state"), test::T("alloc/joint_commands")};
  RobotServer server(kinematic, *transport, topics);
  RemoteRobot remote(*transport, topics);
  RobotCommand c;
  c.set(Joint::neck_pan, {0.2, 0.5, 0.0, JointMode::angle});
  RobotState s;
  domo::test::AllocationCounter count;
  for (int i = 0; i < 100; ++i) {
    robot_clock.advanceNs(10000000);
    server.step();
    if (GetParam()) std::this_thread::sleep_for(std::chrono::microseconds(500));
    remote.readState(s);
    remote.command(c);
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(server.statesPublished(), 90u);
  EXPECT_GT(server.commandsApplied(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Transport, Split, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "dds" : "local"; });

TEST(RobotLink, TheServerRefusesACommandTheRobotRejects) {
  // A command written straight to the port (not through RemoteRobot, whose interface layer would
  // stop it) with Kps 2: the served robot's own checks refuse it.
  slate::LocalTransport t;
  robot::KinematicRobot kinematic;
  RobotServer server(kinematic, t);
  slate::OutPort<JointCommands> out(t, "robot/joint_commands");
  JointCommands m;
  m.count = 1;
  m.name[0].set("left_elbow_pitch");
  m.angle[0] = 0.3;
  m.stiffness[0] = 2.0;
  out.send(m, 0);
  m.name[0].set("tail");  // and one for a joint Domo does not have
  m.stiffness[0] = 0.5;
  out.send(m, 0);
  server.step();
  EXPECT_EQ(server.commandsRefused(), 2u);
  EXPECT_EQ(server.commandsApplied(), 0u);
  EXPECT_EQ(kinematic.commandCounts()[body::index(Joint::left_elbow_pitch)], 0u);
}

TEST(RobotLink, ARemoteRobotWithoutAServerHasNoEstimate) {
  slate::LocalTransport t;
  RemoteRobot remote(t);
  RobotState s;
  EXPECT_EQ(remote.readState(s), Status::no_estimate);
}

}  // namespace
}  // namespace domo::ports
