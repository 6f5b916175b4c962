// TipUse (thesis §9.5.4, Fig. 9-15) on the simulated Domo: the grasped mixing spoon presented to the right
// eye (PostureMove, WatchHand), wiggled (WristWiggle), its tip found in the rendered frames (TipEstimate)
// and servoed to a goal (TipServo) — every decision from the measured joints and the rendered frames. The
// spoon is put into the hand by the fixture (fixtureToolInRightHand) and the true tip
// (SimRobot::objectFeaturePoint) only scores the run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/posture_move.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/skills/tip_use.hpp"
#include "domo/skills/watch_hand.hpp"
#include "allocation_counter.hpp"
#include "support/tool_wiggle.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

/// What a task using the tool writes on TipUse's goal wire: a fixed goal in {W}.
class GoalWriter final : public slate::Module {
 public:
  GoalWriter(slate::Process& p, slate::Wire<TipUseGoal>& wire) : Module(p, "GoalWriter") {
    w_ = writes(wire);
    addThread("write", 10, [this] { w_.write(goal); });
  }
  TipUseGoal goal;

 private:
  slate::Writer<TipUseGoal> w_;
};

/// The spoon (its handle 22 mm thick, so that GraspDetect's aperture of 20 mm sees a grasp, §7.3) in the
/// right hand with TipUse and the modules it coordinates.
struct TipUseRig {
  examples::ToolWiggleSetup setup(std::uint64_t seed) {
    examples::ToolWiggleSetup s;
    s.calibration_seed = seed;
    s.kind = "mixing_spoon";
    s.diameter = 0.022;
    s.hold_head = false;  // WatchHand moves the head
    s.perfect_calibration = false;
    s.wrist_W = Vec3(0.36, -0.20, 0.20);  // the hand starts away from the presentation posture
    s.wrist = Vec2(0.0, 0.0);
    s.gaze_H = Vec3::Zero();
    s.add_modules = [this](examples::ToolWiggleRig& r, const BodyModules& body, const ArmPrimitives& arm) {
      // TipPriors' x_q with a prior_category, else a wire that never has one (the free wiggle)
      prior = r.tip_priors ? &r.tip_priors->output() : &r.process->wire<ObjectTip>("TipUseTest.NoPrior");
      present = &r.process->add<PostureMove>(body, body::Side::right);
      WatchHandParams wp;
      wp.head.reference_width = r.robot.eyeIntrinsics().width;
      watch = &r.process->add<WatchHand>(*r.bridge, r.kit.arm(body::Side::right), wp);
      servo =
          &r.process->add<TipServo>(body, body::Side::right, &r.estimate->output(), sightings, r.robot.eyeIntrinsics());
      TipUseParams tp = params;
      tp.camera = r.robot.eyeIntrinsics();
      use = &r.process->add<TipUse>(TipUseModules{arm, *prior, *present, *watch, *r.wiggle, *r.estimate, *servo}, tp);
      grasp = &arm.grasp.output();
      request = &r.process->add<TaskRequest>("TipUseRequest", arm.task, *use);
      goal = &r.process->add<GoalWriter>(use->goal());
    };
    return s;
  }

  explicit TipUseRig(std::uint64_t seed = 1, const TipUseParams& p = {}) : params(p), rig(setup(seed)) {}

  /// Runs until TipUse is in Control; false after `seconds`.
  bool untilControl(double seconds) {
    return runUntil(seconds, [&] { return use->stage() == slate::Stage::control; });
  }
  /// x̂_t in {W} through the forward kinematics of the measured arm.
  Vec3 estimatedTipW() {
    robot::RobotState s;
    rig.robot.readState(s);
    return rig.kit.arm(body::Side::right).arm().handPose(s.angle.head<6>()) * use->tip().tip_H.value;
  }
  void setGoal(const Vec3& tip_W, bool final) {
    goal->goal.target.valid = true;
    goal->goal.target.tip_W = tip_W;
    goal->goal.final = final;
  }
  /// Who drives the right arm.
  std::string armOwner() const {
    const slate::ModuleId id = rig.bridge->owner(robot::Resource::right_arm);
    return id == slate::kNoModule ? "none" : rig.process->moduleName(id);
  }

  /// Runs until `done` or `seconds`; prints the trace every 0.5 s with TIP_USE_DEBUG set.
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      rig.cycle();
      if (std::getenv("TIP_USE_DEBUG") && (i % 50 == 0 || std::getenv("TIP_USE_EVERY"))) trace();
      if (done()) return true;
    }
    return false;
  }
  void trace() const {
    const TipControlStatus& s = servo->lastStatus();
    const GraspPercept& g = grasp->value();
    std::printf(
        "t %.2f grasp %d %.4f %.3f stage %s outcome %s servo %s err %.4f tip_W %.3f %.3f %.3f true %.3f %.3f %.3f\n",
        rig.process->now(), g.grasped, g.aperture, g.net_torque, std::string(slate::toString(use->stage())).c_str(),
        toString(use->outcome()), toString(s.phase), s.tip_error, s.tip_W.x(), s.tip_W.y(), s.tip_W.z(),
        rig.robot.objectFeaturePoint("tool").x(), rig.robot.objectFeaturePoint("tool").y(),
        rig.robot.objectFeaturePoint("tool").z());
  }

  TipUseParams params;
  LatestValue<TipSighting> sightings;  // no tracker: TipServo controls x̂_t
  slate::Wire<ObjectTip>* prior = nullptr;
  PostureMove* present = nullptr;
  WatchHand* watch = nullptr;
  TipServo* servo = nullptr;
  TipUse* use = nullptr;
  TaskRequest* request = nullptr;
  GoalWriter* goal = nullptr;
  slate::Wire<GraspPercept>* grasp = nullptr;
  examples::ToolWiggleRig rig;
};

TEST(TipUseSim, FindsTheSpoonTipAndServoesItToAGoal) {
  TipUseRig t;
  t.request->set(true);
  ASSERT_TRUE(t.untilControl(40.0)) << "stage " << slate::toString(t.use->stage()) << " outcome "
                                    << toString(t.use->outcome());
  const Vec3 x_hat = t.use->tip().tip_H.value;
  const double estimate_error = (x_hat - t.rig.trueTipH()).norm();
  std::printf("x_t (%.3f %.3f %.3f), true (%.3f %.3f %.3f): %.1f mm\n", x_hat.x(), x_hat.y(), x_hat.z(),
              t.rig.trueTipH().x(), t.rig.trueTipH().y(), t.rig.trueTipH().z(), 1000 * estimate_error);
  // The realistic calibration error: the thesis's 15-50 mm (§9.1.4); measured 33.8 mm.
  EXPECT_LT(estimate_error, 0.05);
  EXPECT_EQ(t.use->estimates(), 1);
  // The task's goal: 3 cm toward the body and 5 cm below where the tip is now (through x̂_t).
  const Vec3 goal = t.estimatedTipW() + Vec3(-0.03, 0.0, -0.05);
  const double start = (t.rig.robot.objectFeaturePoint("tool") - goal).norm();
  t.setGoal(goal, true);
  const bool finished = t.runUntil(20.0, [&] { return t.use->outcome() != TipUseOutcome::none; });
  t.trace();
  ASSERT_TRUE(finished);
  EXPECT_EQ(t.use->outcome(), TipUseOutcome::arrived);
  EXPECT_EQ(t.use->reEstimates(), 0);
  // The controlled tip x̂_t arrived within goal_tolerance (1 cm); the true tip is off by what x̂_t is off
  // (measured 41.2 mm from the goal, 58 mm at the start).
  const double final_error = (t.rig.robot.objectFeaturePoint("tool") - goal).norm();
  std::printf("the true tip %.1f mm from the goal (%.1f mm at the start)\n", 1000 * final_error, 1000 * start);
  EXPECT_LT(final_error, estimate_error + t.use->params().goal_tolerance);
  EXPECT_TRUE(t.rig.robot.objectInHand("tool", body::Side::right));
  EXPECT_EQ(t.rig.process->faults(), 0u);
}

TEST(TipUseSim, AGoalOutOfReachIsReEstimatedOnceThenReportedLost) {
  TipUseParams p;
  p.servo_timeout = 4.0;
  TipUseRig t(1, p);
  t.request->set(true);
  ASSERT_TRUE(t.untilControl(40.0));
  t.setGoal(t.estimatedTipW() + Vec3(0.6, 0.0, 0.0), true);  // 60 cm farther out: beyond the arm's reach
  bool re_presented = false;
  const bool finished = t.runUntil(40.0, [&] {
    re_presented = re_presented || t.use->stage() == slate::Stage::precondition;
    return t.use->outcome() != TipUseOutcome::none;
  });
  ASSERT_TRUE(finished);
  EXPECT_EQ(t.use->outcome(), TipUseOutcome::lost);
  EXPECT_TRUE(re_presented);  // back through the presentation
  EXPECT_EQ(t.use->reEstimates(), 1);
  EXPECT_EQ(t.use->estimates(), 2);  // the tip estimated again before giving up
  t.runUntil(0.5, [] { return false; });
  EXPECT_EQ(t.use->stage(), slate::Stage::wait);  // finished: not restarted while still requested
  EXPECT_NE(t.armOwner(), "TipServo.right");      // the arm is handed back
}

TEST(TipUseSim, LosingTheSpoonReturnsToReadyAndStopsServoing) {
  TipUseRig t;
  t.request->set(true);
  ASSERT_TRUE(t.untilControl(40.0));
  t.setGoal(t.estimatedTipW() + Vec3(-0.03, 0.0, -0.05), false);
  t.runUntil(1.0, [] { return false; });
  ASSERT_EQ(t.armOwner(), "TipServo.right");
  // Fixture: the spoon is taken out of the hand (the simulator moves it away).
  t.rig.robot.setObjectPose("tool", Iso3(Eigen::Translation3d(0.6, -0.6, -0.4)));
  const bool back = t.runUntil(3.0, [&] { return t.use->stage() == slate::Stage::ready; });
  ASSERT_TRUE(back) << "stage " << slate::toString(t.use->stage());
  EXPECT_EQ(t.use->outcome(), TipUseOutcome::none);  // not finished: waiting for an object again
  t.runUntil(0.5, [] { return false; });
  EXPECT_NE(t.armOwner(), "TipServo.right");
  EXPECT_EQ(t.use->stage(), slate::Stage::ready);
}

TEST(TipUseSim, TicksAllocateNothing) {
  TipUseRig t;
  t.request->set(true);
  std::size_t allocations = 0;
  // Through the presentation, the wiggle and into Control (the perception front end, outside the tick,
  // may allocate).
  bool control = false;
  for (int i = 0; i < 4000 && !control; ++i) {
    {
      domo::test::AllocationCounter count;
      t.rig.process->runCycles(1);
      if (i > 10) allocations += count.allocations();
    }
    t.rig.perception->poll();
    control = t.use->stage() == slate::Stage::control;
  }
  ASSERT_TRUE(control);
  t.setGoal(t.estimatedTipW() + Vec3(-0.03, 0.0, -0.05), true);
  for (int i = 0; i < 200; ++i) {
    domo::test::AllocationCounter count;
    t.rig.process->runCycles(1);
    allocations += count.allocations();
    t.rig.perception->poll();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
