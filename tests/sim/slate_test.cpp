// The simulated robot under a Slate process (docs/robot-interface.md "The time model"): the
// SteppedClock advances the simulation ten 1 kHz steps per 10 ms quantum, RobotBridge imports its
// state and sends the owners' commands.
#include <gtest/gtest.h>

#include <string>

#include "domo/core/clock.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/slate/process.hpp"

using namespace domo;
using namespace domo::sim;

namespace {

/// Holds the right arm out in front (a stand-in for a motor primitive).
class HoldArmOut : public slate::Module {
 public:
  HoldArmOut(slate::Process& p, robot::RobotBridge& bridge)
      : Module(p, "HoldArmOut"), arm_(bridge.claimArm(*this, body::Side::right, 1.0)) {
    addThread("hold", 10, [this] {
      robot::ArmCommand a;
      for (auto& j : a.joints) j = actuation::JointCommand{0.0, 0.7, 0.0, actuation::JointMode::angle};
      a.joints[0].angle = 0.9;  // shoulder pitch
      a.joints[3].angle = 0.9;  // elbow
      arm_.write(a);
    });
  }

 private:
  slate::Writer<robot::ArmCommand> arm_;
};

}  // namespace

TEST(SimSlate, RunsUnderAProcessWithTheRobotBridge) {
  SimParams p;
  p.render_eyes = false;
  SimRobot sim(emptyScenario(), p);
  SteppedClock clock;
  clock.attach(sim);
  slate::Process process(clock);
  robot::RobotBridge bridge(process, sim);
  process.add<HoldArmOut>(bridge);
  process.start();
  process.runFor(3.0);
  EXPECT_NEAR(sim.time(), 3.0, 0.011);
  EXPECT_EQ(sim.timeNs(), clock.nowNs());
  EXPECT_NEAR(bridge.state().angle[0], 0.9, 0.02);
  EXPECT_NEAR(bridge.state().angle[3], 0.9, 0.02);
  EXPECT_FALSE(bridge.state().zero_force_watchdog);  // the bridge feeds the watchdog every cycle
  EXPECT_GT(bridge.commandsSent(), 250u);
  EXPECT_EQ(bridge.rejected(robot::Resource::right_arm), 0u);
  // The left arm, never commanded, is held by the watchdog in zero-force mode (gravity compensated).
  EXPECT_NEAR(bridge.state().angle[6], 0.0, 0.05);
}
