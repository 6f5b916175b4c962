// PersonTouch (thesis §5.3.1, Fig. 5-3) on the KinematicRobot with scripted perception: when the
// person disappears during the reach, PersonTouch loses readiness, relinquishes the arm to the
// next-highest module and PersonSeek scans again; when the person comes back and touches the hand,
// the skill succeeds and relinquishes the arm.
#include "domo/robot/person_touch_demo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "domo/robot/kinematic_robot.hpp"

namespace domo::robot::demo {
namespace {

using slate::Stage;

struct Recording {
  std::vector<Stage> stage;           // after each cycle
  std::vector<slate::ModuleId> arm;   // right arm owner after each cycle
  std::vector<slate::ModuleId> head;  // head owner after each cycle
  std::vector<double> pan;            // neck pan after each cycle
  double max_arm_step = 0.0;          // largest change of a right-arm joint in one cycle, rad
  std::string trace;
};

struct Demo {
  SteppedClock clock;
  PersonScript person;
  KinematicRobot robot;
  slate::Process p{clock, slateParams()};
  RobotBridge bridge{p, robot};
  PersonTouchDemo demo;
  Eigen::Matrix<double, 6, 1> last_arm = Eigen::Matrix<double, 6, 1>::Zero();

  explicit Demo(const PersonScript& script = PersonScript{})
      : person(script), demo(PersonTouchDemo::declare(p, bridge, person)) {
    clock.attach(robot);
    robot.setTorqueScript(TouchTorque(person, PersonTouchParams{}));
  }
  static slate::ProcessParams slateParams() {
    slate::ProcessParams params;
    params.trace_capacity = 1 << 15;
    return params;
  }
  Recording run(double seconds) {
    Recording r;
    const auto n = static_cast<int>(std::lround(seconds * 100));
    for (int k = 0; k < n; ++k) {
      p.runCycles(1);
      r.stage.push_back(demo.person_touch.stage());
      r.arm.push_back(bridge.owner(Resource::right_arm));
      r.head.push_back(bridge.owner(Resource::head));
      r.pan.push_back(robot.trueState().angle[static_cast<Eigen::Index>(body::index(body::Joint::neck_pan))]);
      const auto arm = robot.trueState().angle.segment<6>(static_cast<Eigen::Index>(body::armBegin(body::Side::right)));
      if (k > 0) r.max_arm_step = std::max(r.max_arm_step, (arm - last_arm).cwiseAbs().maxCoeff());
      last_arm = arm;
    }
    r.trace = p.drainTrace();
    return r;
  }
};

int firstCycle(const std::vector<Stage>& s, Stage x, int from = 0) {
  for (int k = from; k < static_cast<int>(s.size()); ++k) {
    if (s[static_cast<std::size_t>(k)] == x) return k;
  }
  return -1;
}

TEST(PersonTouch, ReturnsToPersonSeekWhenThePersonDisappearsThenSucceeds) {
  Demo d;
  const Recording r = d.run(12.0);
  const slate::ModuleId touch = d.demo.person_touch.id(), rest = d.demo.arm_rest.id();
  const slate::ModuleId seek = d.demo.person_seek.id(), idle = d.demo.idle_gaze.id();

  // Before anyone is there (t < 2 s): Ready, the arm at rest under ArmRest, PersonSeek raised above
  // IdleGaze and scanning the room.
  EXPECT_EQ(r.stage[150], Stage::ready);
  EXPECT_EQ(r.arm[150], rest);
  EXPECT_EQ(r.head[150], seek);
  EXPECT_GT(std::abs(r.pan[50] - r.pan[100]), 0.3);  // the head moves

  // The first visit (2-3 s): the person is found, the arm granted, the reach starts...
  const int control = firstCycle(r.stage, Stage::control, 200);
  ASSERT_GT(control, 200);
  ASSERT_LT(control, 300);
  EXPECT_EQ(r.arm[static_cast<std::size_t>(control)], touch);
  // ... and the person hides at 3 s, before the hand reaches them: readiness is lost, PersonTouch
  // returns to Ready and the arm goes to the next-highest module, ArmRest.
  const int back = firstCycle(r.stage, Stage::ready, control);
  ASSERT_GE(back, 300);
  EXPECT_LE(back, 305);  // PersonDetect runs every 30 ms
  EXPECT_EQ(r.arm[static_cast<std::size_t>(back)], rest);
  EXPECT_EQ(r.head[static_cast<std::size_t>(back) + 10], seek);  // PersonSeek is scanning again
  EXPECT_GT(std::abs(r.pan[static_cast<std::size_t>(back) + 80] - r.pan[static_cast<std::size_t>(back)]), 0.1);
  EXPECT_NE(r.trace.find("\"fsa\":\"skill\",\"from\":\"Control\",\"to\":\"Ready\",\"reason\":\"readiness_lost\""),
            std::string::npos);
  EXPECT_NE(
      r.trace.find("\"arbitrator\":\"RightArm\",\"from\":\"PersonTouch\",\"to\":\"ArmRest\",\"reason\":\"released\""),
      std::string::npos);

  // The second visit (from 5 s): reach, contact, retract, success; the arm goes back to ArmRest and,
  // with PersonTouch done, IdleGaze gets the head back.
  EXPECT_EQ(d.demo.person_touch.successes(), 1u);
  EXPECT_EQ(d.demo.person_touch.failures(), 0u);
  EXPECT_EQ(d.demo.person_touch.regressions(), 1u);
  const int success = firstCycle(r.stage, Stage::success, 500);
  ASSERT_GT(success, 500);
  const int done = firstCycle(r.stage, Stage::wait, success);
  ASSERT_GT(done, success);
  EXPECT_EQ(r.arm[static_cast<std::size_t>(done)], rest);
  EXPECT_EQ(r.head.back(), idle);
  EXPECT_EQ(r.stage.back(), Stage::wait);
  // The arm is back at its side, and no command was ever rejected.
  const auto pitch = static_cast<Eigen::Index>(body::index(body::Joint::right_shoulder_pitch));
  EXPECT_NEAR(d.robot.trueState().angle[pitch], 0.0, 0.03);
  for (Resource res : kResources) EXPECT_EQ(d.bridge.rejected(res), 0u) << name(res);
  // Handing the arm over never makes it jump: every owner moves it at the reach speed (1 rad/s).
  EXPECT_LE(r.max_arm_step, 0.01 + 1e-9);
}

TEST(PersonTouch, WithoutATouchTheSkillFailsAndSearchesAgain) {
  PersonScript script;
  script.visits = {{1.0, 1e9, false}};  // stays, never touches
  Demo d(script);
  const Recording r = d.run(12.0);
  EXPECT_EQ(d.demo.person_touch.successes(), 0u);
  EXPECT_GE(d.demo.person_touch.failures(), 1u);
  // "If ContactDetect is not signalled, the module reverts to search for a new person": the 4 s
  // contact timeout of the Success stage, then Ready (PersonSeek raised) again.
  EXPECT_NE(r.trace.find("\"from\":\"Success\",\"to\":\"Failure\",\"reason\":\"timeout\""), std::string::npos)
      << r.trace;
  // Failure runs within the timed-out cycle (release, finish) and leaves for Wait; Ready follows.
  const int success = firstCycle(r.stage, Stage::success);
  ASSERT_GT(success, 0);
  const int failed = firstCycle(r.stage, Stage::wait, success);
  ASSERT_GT(failed, success);
  EXPECT_EQ(failed - success, 400);  // 4 s in Success
  EXPECT_EQ(r.stage[static_cast<std::size_t>(failed) + 1], Stage::ready);
  EXPECT_EQ(r.arm[static_cast<std::size_t>(failed)], d.demo.arm_rest.id());
}

TEST(PersonTouch, SameScriptSameTraceAndNoAllocation) {
  Demo a, b;
  a.p.start();
  domo::test::AllocationCounter count;
  a.p.runCycles(1000);
  EXPECT_EQ(count.allocations(), 0u);
  b.p.runCycles(1000);
  EXPECT_EQ(a.p.drainTrace(), b.p.drainTrace());
}

}  // namespace
}  // namespace domo::robot::demo
