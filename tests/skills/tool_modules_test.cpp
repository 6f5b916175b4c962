// TipPriors (§9.4, §9.5.2) with the shipped priors and PostureMove on the KinematicRobot test double.
#include <gtest/gtest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_priors.hpp"
#include "domo/slate/process.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}
const kinematics::BodyKit& kit() {
  static const kinematics::BodyKit k(model());
  return k;
}

/// Writes a PostureGoal every cycle (the skill that uses PostureMove).
class GoalSource final : public slate::Module {
 public:
  GoalSource(slate::Process& p, slate::Wire<PostureGoal>& wire, const PostureGoal& goal)
      : Module(p, "GoalSource"), out_(writes(wire)), goal_(goal) {
    addThread("goal", 10, [this] { out_.write(goal_); });
  }

 private:
  slate::Writer<PostureGoal> out_;
  const PostureGoal& goal_;
};

TEST(TipPriors, TheShippedPriorsPredictTheMixingSpoonsTipAndNothingForAnUnknownCategory) {
  const tip::TaskPriorLibrary library = shippedTipPriors();
  ASSERT_NE(library.find("mixing_spoon"), nullptr);
  robot::KinematicRobot robot;
  SteppedClock clock;
  clock.attach(robot);
  slate::Process process(clock);
  TipPriors& priors = process.add<TipPriors>(body::Side::right, library, TipPriorsParams{"mixing_spoon"});
  process.start();
  process.runCycles(2);
  const ObjectTip& x_q = priors.output().value();
  ASSERT_TRUE(x_q.tip_H.ok());
  // Learned from 15 wiggles with the spoon held 3-13 cm off its middle: its tip 18-28 cm along the grasp axis.
  EXPECT_GT(x_q.tip_H.value.y(), 0.18);
  EXPECT_LT(x_q.tip_H.value.y(), 0.28);
  EXPECT_FALSE(priors.setCategory("teapot"));
  process.runCycles(1);
  EXPECT_EQ(priors.output().value().tip_H.status, Status::no_estimate);
  EXPECT_TRUE(priors.setCategory("mixing_spoon"));
  domo::test::AllocationCounter count;
  process.runCycles(5);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(PostureMove, MovesTheRaisedArmToTheGoalAndHoldsOnANonFiniteGoal) {
  robot::KinematicRobot robot;
  SteppedClock clock;
  clock.attach(robot);
  slate::Process process(clock);
  robot::RobotBridge bridge(process, robot);
  const BodyModules body = BodyModules::declare(process, bridge, kit());
  const ArmPrimitives right = ArmPrimitives::declare(process, body, body::Side::right);
  PostureMove& move = process.add<PostureMove>(body, body::Side::right);
  PostureGoal goal;
  goal.valid = true;
  goal.q << 0.6, 0.2, 0.1, 1.2, 0.3, -0.2;
  goal.sequence = 1;
  process.add<GoalSource>(move.goal(), goal);
  TaskRequest& raise = process.add<TaskRequest>("MoveRequest", right.armArbitrator(), move, 5.0);
  process.start();
  raise.set(true);
  process.runCycles(300);
  EXPECT_EQ(move.status().value().phase, MotorPhase::arrived);
  EXPECT_LT((ArmVec(robot.trueState().angle.head<6>()) - goal.q).cwiseAbs().maxCoeff(), 0.05);
  // A non-finite goal: the arm holds where it is (no command built from it).
  const ArmVec before = robot.trueState().angle.head<6>();
  goal.q[2] = std::nan("");
  domo::test::AllocationCounter count;
  process.runCycles(100);
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(move.status().value().phase, MotorPhase::failed);
  EXPECT_TRUE(robot.trueState().angle.allFinite());
  EXPECT_LT((ArmVec(robot.trueState().angle.head<6>()) - before).cwiseAbs().maxCoeff(), 0.02);
}

}  // namespace
