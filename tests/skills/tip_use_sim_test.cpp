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

#include "allocation_counter.hpp"
#include "support/tip_use_rig.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

/// The shared set-up (examples/support/tip_use_rig.hpp) and a trace for debugging (TIP_USE_DEBUG).
struct TipUseTestRig : examples::TipUseRig {
  explicit TipUseTestRig(const TipUseParams& p = {}) : examples::TipUseRig(setup(p)) {
    if (std::getenv("TIP_USE_DEBUG"))
      after_cycle = [this] {
        if (++cycles_ % 50 == 1) trace();
      };
  }
  static examples::TipUseSetup setup(const TipUseParams& p) {
    examples::TipUseSetup s;
    s.params = p;
    return s;
  }
  void trace() const {
    const TipControlStatus& s = servo->lastStatus();
    const GraspPercept& g = grasp->value();
    const Vec3 truth = trueTipW();
    std::printf("t %.2f grasp %d stage %s outcome %s servo %s err %.4f tip_W %.3f %.3f %.3f true %.3f %.3f %.3f\n",
                rig.process->now(), g.grasped, std::string(slate::toString(use->stage())).c_str(),
                toString(use->outcome()), toString(s.phase), s.tip_error, s.tip_W.x(), s.tip_W.y(), s.tip_W.z(),
                truth.x(), truth.y(), truth.z());
  }
  int cycles_ = 0;
};

TEST(TipUseSim, FindsTheSpoonTipAndServoesItToAGoal) {
  TipUseTestRig t;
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
  const double start = (t.trueTipW() - goal).norm();
  t.setGoal(goal, true);
  const bool finished = t.runUntil(20.0, [&] { return t.use->outcome() != TipUseOutcome::none; });
  t.trace();
  ASSERT_TRUE(finished);
  EXPECT_EQ(t.use->outcome(), TipUseOutcome::arrived);
  EXPECT_EQ(t.use->reEstimates(), 0);
  // The controlled tip x̂_t arrived within goal_tolerance (1 cm); the true tip is off by what x̂_t is off
  // (measured 41.2 mm from the goal, 58 mm at the start).
  const double final_error = (t.trueTipW() - goal).norm();
  std::printf("the true tip %.1f mm from the goal (%.1f mm at the start)\n", 1000 * final_error, 1000 * start);
  EXPECT_LT(final_error, estimate_error + t.use->params().goal_tolerance);
  EXPECT_TRUE(t.rig.robot.objectInHand("tool", body::Side::right));
  EXPECT_EQ(t.rig.process->faults(), 0u);
}

TEST(TipUseSim, AGoalOutOfReachIsReEstimatedOnceThenReportedLost) {
  TipUseParams p;
  p.servo_timeout = 4.0;
  TipUseTestRig t(p);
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
  TipUseTestRig t;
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
  TipUseTestRig t;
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
