// The fault suite on the simulated Domo (docs/reliability.md "Faults"): AssistedGrasp (§8.2) with a
// FaultInjector between the Slate process and the SimRobot — communication loss, NaN and frozen joint
// readings, a black and a stopped camera. For each: the robot reaches a safe state, no invalid command
// reaches the robot, the process does not fault, and the skill recovers or reports a clear failure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "domo/core/data_path.hpp"
#include "domo/robot/fault_injection.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "handover_sim_params.hpp"

using namespace domo;
using namespace domo::skills;
using robot::FrameFault;
using robot::ReadingFault;

namespace {

/// AssistedGrasp in the short hand-over scenario, the skills talking to the robot through the injector.
struct FaultRig {
  sim::SimRobot robot;
  robot::FaultInjector faults{robot, 3};
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<PersonPercept> percepts;
  CooperativeSkills s;
  TaskRequest* take = nullptr;
  PersonDetector detector;
  PerceptionRunner runner;
  std::uint64_t non_finite_commands = 0;  // arm commands the robot holds that are not finite (checked each cycle)
  int zero_force_cycles = 0;              // cycles the robot's DSP watchdog held the arms limp

  FaultRig()
      : robot(sim::loadScenario(dataPath("skills/scenarios/handover_short.json")), skills::test::handoverSimParams()),
        detector(skills::test::handoverDetectorParams(robot.robotModel())),
        runner(faults, detector, percepts) {
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, faults);
    s = CooperativeSkills::declare(*process, *bridge, kit, percepts);
    take = &process->add<TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
    process->start();
  }
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      runWithPerception(*process, runner, 0.01);
      for (const auto& c : robot.commands())
        if (!std::isfinite(c.angle) || !std::isfinite(c.stiffness) || !std::isfinite(c.bias_torque))
          ++non_finite_commands;
      robot::RobotState st;
      robot.readState(st);
      if (st.zero_force_watchdog) ++zero_force_cycles;
    }
  }
  template <class Pred>
  bool runUntil(double seconds, Pred pred) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      run(0.01);
      if (pred()) return true;
    }
    return false;
  }
  bool watchdogExpired() {
    robot::RobotState st;
    robot.readState(st);
    return st.zero_force_watchdog;
  }
  bool succeeded() const {
    return s.assisted_grasp->successes() > 0 && robot.objectInHand("bottle", body::Side::right);
  }
};

TEST(FaultsSim, CommunicationLossMakesTheArmsLimpAndTheSkillGoesOnWhenItReturns) {
  FaultRig rig;
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil(10.0, [&] { return rig.s.assisted_grasp->stage() == slate::Stage::precondition; }));
  rig.run(0.5);  // reaching
  rig.faults.setCommandLoss(true);
  // §5.1: the DSPs put the arms in zero-force mode once commands stop for the watchdog period (100 ms).
  const double t0 = rig.process->now();
  ASSERT_TRUE(rig.runUntil(0.5, [&] { return rig.watchdogExpired(); }));
  EXPECT_LE(rig.process->now() - t0, 0.12);
  rig.run(1.0);
  EXPECT_TRUE(rig.watchdogExpired());
  EXPECT_GT(rig.faults.counts().commands_lost, 90u);
  rig.faults.setCommandLoss(false);
  ASSERT_TRUE(rig.runUntil(0.1, [&] { return !rig.watchdogExpired(); }));
  // The skill was never told: it carries on and takes the bottle.
  EXPECT_TRUE(rig.runUntil(20.0, [&] { return rig.succeeded(); }))
      << "stage " << slate::toString(rig.s.assisted_grasp->stage());
  EXPECT_EQ(rig.non_finite_commands, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}

TEST(FaultsSim, NanShoulderReadingsNeverBecomeACommandNorAContact) {
  // (The reach goes on: PersonReach follows its minimum-jerk trajectory, not the reading.)
  FaultRig rig;
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil(10.0, [&] { return rig.s.assisted_grasp->stage() == slate::Stage::precondition; }));
  rig.run(0.5);
  rig.faults.setReadingFault(robot::Joint::right_shoulder_pitch, ReadingFault::nan);
  bool grasped_on_nan = false, contact_on_nan = false;
  for (int i = 0; i < 100; ++i) {
    rig.run(0.01);
    grasped_on_nan = grasped_on_nan || rig.s.assisted_grasp->stage() == slate::Stage::control;
    contact_on_nan = contact_on_nan || rig.s.contact->output().value().contact;
  }
  std::printf("after 1 s of NaN: stage %s, bridge rejected %llu, watchdog %d, contact %d\n",
              std::string(slate::toString(rig.s.assisted_grasp->stage())).c_str(),
              static_cast<unsigned long long>(rig.bridge->rejected(robot::Resource::right_arm)), rig.watchdogExpired(),
              rig.s.contact->output().value().contact);
  EXPECT_FALSE(contact_on_nan);  // ContactDetect: a NaN torque is no contact
  EXPECT_FALSE(grasped_on_nan);
  EXPECT_EQ(rig.robot.commandsRejected(), 0u);
  EXPECT_EQ(rig.non_finite_commands, 0u);
  rig.faults.clearAll();
  EXPECT_TRUE(rig.runUntil(20.0, [&] { return rig.succeeded(); }))
      << "stage " << slate::toString(rig.s.assisted_grasp->stage());
  EXPECT_EQ(rig.process->faults(), 0u);
}

TEST(FaultsSim, ABlackCameraFindsNobodyAndTheArmDoesNotReach) {
  FaultRig rig;
  rig.faults.setFrameFault(robot::Eye::right, FrameFault::black);
  rig.take->set(true);
  rig.run(8.0);
  EXPECT_GT(rig.faults.counts().frames_altered, 50u);
  EXPECT_FALSE(rig.s.person_detect->output().value().face.ok());
  EXPECT_EQ(rig.s.assisted_grasp->successes(), 0u);
  EXPECT_NE(rig.s.assisted_grasp->stage(), slate::Stage::control);
  EXPECT_EQ(rig.non_finite_commands, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}

}  // namespace
