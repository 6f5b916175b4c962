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
  examples::ToolWiggleSetup setup() {
    examples::ToolWiggleSetup s;
    s.kind = "mixing_spoon";
    s.diameter = 0.022;
    s.hold_head = false;  // WatchHand moves the head
    s.perfect_calibration = false;
    s.wrist_W = Vec3(0.36, -0.20, 0.20);  // the hand starts away from the presentation posture
    s.wrist = Vec2(0.0, 0.0);
    s.gaze_H = Vec3::Zero();
    s.add_modules = [this](examples::ToolWiggleRig& r, const BodyModules& body, const ArmPrimitives& arm) {
      prior = &r.process->wire<ObjectTip>("TipUseTest.NoPrior");  // no task prior: the free wiggle
      present = &r.process->add<PostureMove>(body, body::Side::right);
      WatchHandParams wp;
      wp.head.reference_width = r.robot.eyeIntrinsics().width;
      watch = &r.process->add<WatchHand>(*r.bridge, r.kit.arm(body::Side::right), wp);
      servo = &r.process->add<TipServo>(body, body::Side::right, &r.estimate->output(), sightings,
                                        r.robot.eyeIntrinsics());
      TipUseParams tp;
      tp.camera = r.robot.eyeIntrinsics();
      use = &r.process->add<TipUse>(TipUseModules{arm, *prior, *present, *watch, *r.wiggle, *r.estimate, *servo}, tp);
      request = &r.process->add<TaskRequest>("TipUseRequest", arm.task, *use);
      goal = &r.process->add<GoalWriter>(use->goal());
    };
    return s;
  }

  TipUseRig() : rig(setup()) {}

  /// Runs until `done` or `seconds`; prints the trace every 0.5 s with TIP_USE_DEBUG set.
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      rig.cycle();
      if (std::getenv("TIP_USE_DEBUG") && i % 50 == 0) trace();
      if (done()) return true;
    }
    return false;
  }
  void trace() const {
    const TipControlStatus& s = servo->lastStatus();
    std::printf("t %.2f stage %s outcome %s servo %s err %.4f tip_W %.3f %.3f %.3f true %.3f %.3f %.3f\n",
                rig.process->now(), std::string(slate::toString(use->stage())).c_str(), toString(use->outcome()), toString(s.phase),
                s.tip_error, s.tip_W.x(), s.tip_W.y(), s.tip_W.z(), rig.robot.objectFeaturePoint("tool").x(),
                rig.robot.objectFeaturePoint("tool").y(), rig.robot.objectFeaturePoint("tool").z());
  }

  LatestValue<TipSighting> sightings;  // no tracker: TipServo controls x̂_t
  slate::Wire<ObjectTip>* prior = nullptr;
  PostureMove* present = nullptr;
  WatchHand* watch = nullptr;
  TipServo* servo = nullptr;
  TipUse* use = nullptr;
  TaskRequest* request = nullptr;
  GoalWriter* goal = nullptr;
  examples::ToolWiggleRig rig;
};

TEST(TipUseSim, FindsTheSpoonTipAndServoesItToAGoal) {
  TipUseRig t;
  t.request->set(true);
  ASSERT_TRUE(t.runUntil(40.0, [&] { return t.use->stage() == slate::Stage::control; }))
      << "stage " << slate::toString(t.use->stage()) << " outcome " << toString(t.use->outcome());
  const Vec3 x_hat = t.use->tip().tip_H.value;
  std::printf("x_t %.3f %.3f %.3f true %.3f %.3f %.3f (%.1f mm)\n", x_hat.x(), x_hat.y(), x_hat.z(),
              t.rig.trueTipH().x(), t.rig.trueTipH().y(), t.rig.trueTipH().z(),
              1000 * (x_hat - t.rig.trueTipH()).norm());
  // The goal: 5 cm below and 3 cm toward the body of where the tip is now (the model's, through x̂_t).
  robot::RobotState s;
  t.rig.robot.readState(s);
  const Vec3 tip_W = t.rig.kit.arm(body::Side::right).arm().handPose(s.angle.head<6>()) * x_hat;
  t.goal->goal.target.valid = true;
  t.goal->goal.target.tip_W = tip_W + Vec3(-0.03, 0.0, -0.05);
  t.goal->goal.final = true;
  const bool finished = t.runUntil(30.0, [&] { return t.use->outcome() != TipUseOutcome::none; });
  t.trace();
  ASSERT_TRUE(finished);
  EXPECT_EQ(t.use->outcome(), TipUseOutcome::arrived);
  const Vec3 true_tip = t.rig.robot.objectFeaturePoint("tool");
  std::printf("true tip %.1f mm from the goal\n", 1000 * (true_tip - t.goal->goal.target.tip_W).norm());
  EXPECT_LT((true_tip - t.goal->goal.target.tip_W).norm(), 0.04);
}

}  // namespace
