// TipUse (thesis §9.5.4, Fig. 9-15) end to end on the simulated Domo: a spoon in the right hand (a
// fixture), TipPriors' prediction, the presentation posture, WatchHand, WristWiggle, TipEstimate on the
// rendered frames and TipServo to a goal. The true tip scores the run only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/tip_priors.hpp"
#include "domo/skills/tip_use.hpp"
#include "domo/slate/process.hpp"
#include "allocation_counter.hpp"
#include "support/tool_wiggle.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

/// The task that uses the tool: once TipUse has a tip, the goal is that tip moved by `offset` in {W}
/// (from where the robot's own model puts it), final.
class OffsetGoal final : public slate::Module {
 public:
  OffsetGoal(slate::Process& p, robot::RobotBridge& bridge, const body::ArmModel& arm, TipUse& use, const Vec3& offset)
      : Module(p, "OffsetGoal"), bridge_(bridge), arm_(arm), use_(use), offset_(offset) {
    goal_ = writes(use.goal());
    addThread("goal", 10, [this] {
      if (use_.stage() == slate::Stage::control && !set_) {
        const ArmVec q = measuredArm(bridge_, body::Side::right);
        g_.target.valid = true;
        g_.target.tip_W = arm_.handPose(q) * use_.tip().tip_H.value + offset_;
        g_.final = true;
        set_ = true;
      }
      goal_.write(g_);
    });
  }
  const TipUseGoal& goal() const noexcept { return g_; }

 private:
  robot::RobotBridge& bridge_;
  const body::ArmModel& arm_;
  TipUse& use_;
  Vec3 offset_;
  slate::Writer<TipUseGoal> goal_;
  TipUseGoal g_{};
  bool set_ = false;
};

struct TipUseRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  tip::TaskPriorLibrary priors;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<TipRequest> requests;
  LatestValue<ObjectTip> results;
  LatestValue<TipSighting> sightings;
  TipUse* use = nullptr;
  PostureMove* present_ = nullptr;
  WatchHand* watch_ = nullptr;
  TaskRequest* request = nullptr;
  OffsetGoal* task = nullptr;
  std::unique_ptr<TipPerception> perception;

  TipUseRig()
      // A mixing spoon with a 22 mm handle: GraspDetect signals a grasp only above a 20 mm aperture (§7.3),
      // so the catalogue's 12 mm handle never makes TipUse ready.
      : robot(examples::toolScenario("mixing_spoon", 0.022),
              [] {
                sim::SimParams p;
                p.calibration = sim::CalibrationError::realistic();
                return p;
              }()),
        priors(shippedTipPriors()) {
    // Fixture: the spoon across the palm, the arm at RetractArm's posture, the fingers closed on it.
    actuation::JointArray<double> q{};
    const ArmVec rest = RetractArmParams{}.posture;
    for (int i = 0; i < 6; ++i) q[std::size_t(i)] = rest[i];
    examples::fixtureToolInRightHand(robot, q, 0.011, Mat3::Identity(), 0.08);
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    const BodyModules body = BodyModules::declare(*process, *bridge, kit);
    const ArmPrimitives right = ArmPrimitives::declare(*process, body, body::Side::right);
    auto& tip_priors = process->add<TipPriors>(body::Side::right, priors, TipPriorsParams{std::getenv("TIPUSE_NOPRIOR") ? "" : "mixing_spoon"});
    auto& present = process->add<PostureMove>(body, body::Side::right);
    auto& watch = process->add<WatchHand>(*bridge, kit.arm(body::Side::right));
    present_ = &present;
    watch_ = &watch;
    WristWiggleParams wp;
    wp.camera = robot.eyeIntrinsics();
    auto& wiggle = process->add<WristWiggle>(body, body::Side::right, wp, &tip_priors.output());
    auto& estimate = process->add<TipEstimate>(body::Side::right, wiggle.wiggleStatus(), requests, results,
                                               TipEstimateParams{}, &tip_priors.output());
    auto& servo = process->add<TipServo>(body, body::Side::right, &estimate.output(), sightings, robot.eyeIntrinsics());
    TipUseParams up;
    up.camera = robot.eyeIntrinsics();
    use = &process->add<TipUse>(TipUseModules{right, tip_priors.output(), present, watch, wiggle, estimate, servo}, up);
    request = &process->add<TaskRequest>("TipUseRequest", right.task, *use);
    task = &process->add<OffsetGoal>(*bridge, kit.arm(body::Side::right).arm(), *use, Vec3(0.0, 0.05, 0.03));
    // The power grasp holds the spoon while the task runs (the hand's default is to open).
    process->add<examples::WiggleFixture>(*bridge, wiggle, right.power_grasp, q).wiggle = false;
    perception = std::make_unique<TipPerception>(robot, robot.robotModel(), body::Side::right, requests, results,
                                                 TipPerceptionParams{}, &sightings);
    process->start();
  }

  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      process->runCycles(1);
      perception->poll();
      if (std::getenv("TIPUSE_DEBUG") && i % 50 == 0)
        std::printf("t %.1f stage %s owns %d presentation %d %.2f %.2f present phase %d owns %d watch centred %d err %.0f %.0f\n", process->now(),
                    std::string(slate::toString(use->stage())).c_str(), int(use->ownsResources()), int(use->presentation().ok), use->presentation().depth, use->presentation().broadside,
                    int(present_->status().value().phase), int(present_->status().value().owns), int(watch_->lastStatus().centred), watch_->lastStatus().error_px.x(), watch_->lastStatus().error_px.y());
      if (use->successes() + use->failures() > 0) return;
    }
  }
  Vec3 trueTipW() const { return robot.objectFeaturePoint("tool"); }
  Vec3 trueTipH() const {
    return robot.handPose(body::Side::right).inverse(Eigen::Isometry) * robot.objectFeaturePoint("tool");
  }
};

TEST(TipUseSim, FindsTheSpoonsTipAndServosItToTheGoal) {
  TipUseRig rig;
  rig.request->set(true);
  rig.run(60.0);
  const Vec3 tip_error = rig.use->tip().tip_H.value - rig.trueTipH();
  const Vec3 miss = rig.trueTipW() - rig.task->goal().target.tip_W;
  std::printf("TipUse: %s after %.1f s; %d estimate(s), x_t %.1f mm from the true tip; presentation at %.2f m "
              "(broadside %.2f); the true tip %.1f mm from the goal\n",
              toString(rig.use->outcome()), rig.process->now(), rig.use->estimates(), 1000 * tip_error.norm(),
              rig.use->presentation().depth, rig.use->presentation().broadside, 1000 * miss.norm());
  if (std::getenv("TIPUSE_DEBUG")) {
    cv::Mat img = rig.perception->frame().image.clone();
    for (const auto& d : rig.perception->detections())
      cv::circle(img, cv::Point2d(d.observation.pixel.x(), d.observation.pixel.y()), 1, cv::Scalar(0, 255, 0), -1);
    cv::imwrite("/tmp/tipuse.png", img);
    const Vec3 t = rig.use->tip().tip_H.value, tr = rig.trueTipH();
    std::printf("x_t %.3f %.3f %.3f true %.3f %.3f %.3f\n", t.x(), t.y(), t.z(), tr.x(), tr.y(), tr.z());
  }
  ASSERT_EQ(rig.use->successes(), 1u) << toString(rig.use->outcome()) << " in " << slate::toString(rig.use->stage());
  EXPECT_TRUE(rig.robot.objectInHand("tool", body::Side::right));
  EXPECT_TRUE(rig.use->tip().tip_H.ok());
  // TipServo without visual feedback brings x̂_t (through the arm's model) to the goal: the true tip misses
  // it by the estimate's error plus the controller's 4 mm.
  EXPECT_LT(miss.norm(), tip_error.norm() + 0.01);
  EXPECT_LT(tip_error.norm(), 0.04);
}

}  // namespace
