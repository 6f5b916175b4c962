// The cooperative skills end to end on the simulated Domo (domo::sim): PersonDetect and PersonSeek
// on rendered images (§8.1.2-8.1.3), AssistedGrasp taking a bottle from the person (§8.2, Fig. 8-8),
// its recovery when nobody hands anything and when the person takes the object back, and
// AssistedGive handing it over. Images at 160×120 and 15 Hz (resolution and rate do not matter here).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>

#include "domo/core/data_path.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "handover_sim_params.hpp"
#include "bottle_in_hand_fixture.hpp"

using namespace domo;
using namespace domo::skills;
using robot::Resource;

namespace {

/// A holding fixture: raises PowerGrasp for the first second so that a bottle placed in the hand by
/// the test stays held until GraspDetect has seen the grasp (then PowerGrasp holds it itself).
class HoldAtStartFixture final : public slate::Module {
 public:
  HoldAtStartFixture(slate::Process& p, robot::RobotBridge& bridge, const PowerGrasp& grasp)
      : Module(p, "HoldAtStartFixture"),
        bridge_(bridge),
        grasp_(raises(bridge.arbitrator(robot::Resource::right_hand), grasp, 5.0, "hold the placed object")) {
    addThread("hold", 10, [this] {
      if (now() < 1.0) grasp_.raise();
    });
  }

 private:
  robot::RobotBridge& bridge_;
  slate::Raise grasp_;  // PowerGrasp on the hand
};

struct SimRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<PersonPercept> percepts;
  CooperativeSkills s;
  TaskRequest* take = nullptr;
  TaskRequest* give = nullptr;
  PersonDetector detector;
  PerceptionRunner runner;

  explicit SimRig(const std::string& scenario, CooperativeSkillsParams params = {}, bool holding = false)
      : robot(sim::loadScenario(dataPath("skills/scenarios/" + scenario)), skills::test::handoverSimParams()),
        detector(skills::test::handoverDetectorParams(robot.robotModel())),
        runner(robot, detector, percepts) {
    if (holding) fixtureBottleInHand();
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    s = CooperativeSkills::declare(*process, *bridge, kit, percepts, params);
    take = &process->add<TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
    give = &process->add<TaskRequest>("GiveRequest", *s.task, *s.assisted_give);
    if (holding) process->add<HoldAtStartFixture>(*bridge, *s.power_grasp);
    process->start();
  }

  void fixtureBottleInHand() { domo::skills::test::fixtureBottleInRightHand(robot); }

  void run(double seconds) { runWithPerception(*process, runner, seconds); }
  /// Runs until pred() holds (checked every cycle) or max_seconds pass; true if it held.
  template <typename Pred>
  bool runUntil(Pred pred, double max_seconds) {
    for (int i = 0; i < int(std::lround(max_seconds * 100)); ++i) {
      run(0.01);
      recordRaises();
      if (pred()) return true;
    }
    return false;
  }
  /// Every (arbitrator, module) whose priority was raised in the last arbitration, as the arbitrators
  /// saw it ("<arbitrator> <module>"): what the skills did at run time, independent of the declarations.
  std::set<std::string> raised;
  void recordRaises() {
    for (const auto& a : process->arbitrators()) {
      for (std::size_t i = 0; i < a->candidateCount(); ++i) {
        const slate::ModuleId m = a->candidateModule(i);
        if (a->wasRaised(m)) raised.insert(a->name() + " " + process->moduleName(m));
      }
    }
  }
  std::string owner(Resource r) const { return bridge->ownerName(r); }
  double angleTo(const attention::SesPoint& x, const Vec3& p_W) const {
    const attention::EgoSphereFrame f(egoSphereOrigin(robot.robotModel()));
    const Vec3 a = (f.toWorld(x) - f.origin()).normalized(), b = (p_W - f.origin()).normalized();
    return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  }
};

}  // namespace

TEST(SimSkills, PersonDetectFindsTheFaceAndTheWavingHandAndPersonSeekLooksAtThem) {
  SimRig rig("waving.json");
  rig.run(2.5);
  const PersonState& p = rig.s.person_detect->output().value();
  const Vec3 head = rig.robot.person().headPosition();
  ASSERT_TRUE(p.face.ok()) << "no face after 2.5 s";
  // The direction of the face (measured 2.7° with the realistic calibration error, 1.1° without).
  EXPECT_LT(rig.angleTo(p.face.value, head), 3.0 * M_PI / 180.0);
  RecordProperty("face_direction_error_mdeg", int(std::lround(1000 * rig.angleTo(p.face.value, head) * 180 / M_PI)));
  const double distance = (head - egoSphereOrigin(rig.robot.robotModel())).norm();
  EXPECT_NEAR(p.face.value.r, distance, 0.25 * distance);  // its depth from the box width
  EXPECT_TRUE(rig.detector.skinModel().trained());
  EXPECT_GT(rig.detector.faceDistribution().detections(), 10u);
  EXPECT_FALSE(p.waving.ok());  // standing still: no waving
  // PersonSeek fixates the face: it projects near the image centre.
  EXPECT_EQ(rig.s.person_seek->mode(), SeekMode::track_face);
  const vision::PinholeCamera eye(rig.robot.trueEyeIntrinsics(robot::Eye::right));  // where the face is in the image
  const auto px = eye.project(rig.robot.cameraPose(robot::Eye::right), head);
  ASSERT_TRUE(px.has_value());
  EXPECT_LT((*px - Vec2(eye.intrinsics().uc, eye.intrinsics().vc)).norm(), 25.0) << px->transpose();
  RecordProperty("face_from_centre_px",
                 int(std::lround((*px - Vec2(eye.intrinsics().uc, eye.intrinsics().vc)).norm())));
  // The person waves (from t = 3 s): waving is detected where the hand is, and PersonSeek looks there.
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.person_detect->output().value().waving.ok(); }, 4.5))
      << "no waving detected";
  EXPECT_GT(rig.process->now(), 3.0);
  rig.run(1.0);  // the evidence accumulates at the waving location
  const PersonState& q = rig.s.person_detect->output().value();
  ASSERT_TRUE(q.waving.ok());
  EXPECT_LT(rig.angleTo(q.waving.value, rig.robot.person().handPosition(1)), 10.0 * M_PI / 180.0);
  RecordProperty("waving_direction_error_mdeg",
                 int(std::lround(1000 * rig.angleTo(q.waving.value, rig.robot.person().handPosition(1)) * 180 / M_PI)));
  EXPECT_EQ(rig.s.person_seek->mode(), SeekMode::watch_waving);
}

TEST(SimSkills, AssistedGraspTakesTheBottleThePersonHandsOver) {
  SimRig rig("handover_short.json");
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.assisted_grasp->successes() > 0; }, 14.0))
      << "stage " << slate::toString(rig.s.assisted_grasp->stage()) << ", person "
      << rig.robot.person().currentAction();
  EXPECT_EQ(rig.s.assisted_grasp->failures(), 0u);
  // Fig. 8-8's Detect: the grasp was started by the contact ContactDetect felt when the person pressed
  // the bottle into the palm (there is no offer timeout by default).
  EXPECT_EQ(rig.s.assisted_grasp->lastTrigger(), HandOverTrigger::contact);
  EXPECT_GT(rig.robot.person().lastPressApplied(), 1.0);
  EXPECT_TRUE(rig.robot.person().holding(0).empty());  // the person let go
  const GraspPercept& g = rig.s.grasp->output().value();
  EXPECT_TRUE(g.grasped);
  EXPECT_NEAR(g.aperture, 0.06, 0.01);  // GraspAperture on the bottle's 60 mm
  // RetractArm brings the grasped bottle to the robot's side; PowerGrasp keeps holding it.
  rig.run(3.0);
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.owner(Resource::right_hand), "PowerGrasp.right");
  EXPECT_EQ(rig.s.retract->status().value().phase, MotorPhase::arrived);
  EXPECT_TRUE(rig.robot.objectInHand("bottle", body::Side::right));
  EXPECT_LT((rig.robot.objectPose("bottle").translation() - rig.robot.graspPoint(body::Side::right)).norm(), 0.05);
  EXPECT_EQ(rig.s.assisted_grasp->stage(), slate::Stage::ready);  // holding: not ready for another grasp
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}

TEST(SimSkills, EveryRaiseOfASimulatedAssistedGraspIsDeclaredInTheWiring) {
  // Fig. 8-8's graph as wiring() prints it must hold every priority raise the skills perform: the
  // raises the arbitrators saw during a hand-over are compared with the declared ones.
  SimRig rig("handover_short.json");
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.assisted_grasp->successes() > 0; }, 14.0));
  const std::string wiring = rig.process->wiring();
  std::set<std::string> declared;  // "<arbitrator> <target>" of every declared raise
  for (std::size_t id = 0; id < rig.process->moduleCount(); ++id) {
    const slate::Module& m = rig.process->module(static_cast<slate::ModuleId>(id));
    for (const auto& r : m.raiseDeclarations()) {
      const std::string target = rig.process->moduleName(r->target);
      declared.insert(r->arbitrator->name() + " " + target);
      EXPECT_NE(wiring.find("module " + m.name() + "\n"), std::string::npos);
      EXPECT_NE(wiring.find("  raises " + target + " by "), std::string::npos) << target;
    }
  }
  for (const std::string& r : rig.raised) EXPECT_EQ(declared.count(r), 1u) << "undeclared raise: " << r;
  // The raises that make the hand-over (Fig. 8-8): the request, the offer, the grasp and the hold.
  for (const char* r :
       {"RightArmTask AssistedGrasp.right", "RightArm PersonReach.right", "RightHand PowerGrasp.right"}) {
    EXPECT_EQ(rig.raised.count(r), 1u) << "not performed: " << r;
  }
}

TEST(SimSkills, AssistedGraspReCuesAndGivesUpWhenNobodyHandsAnything) {
  CooperativeSkillsParams params;
  params.assisted_grasp.max_cues = 2;
  params.assisted_grasp.offer_timeout = 2.0;
  SimRig rig("nobody_hands.json", params);
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.assisted_grasp->failures() > 0; }, 30.0));
  EXPECT_EQ(rig.s.assisted_grasp->totalCues(), 2u);
  EXPECT_EQ(rig.s.reach->status().value().activations, 2u);  // reached once per cue
  EXPECT_EQ(rig.s.assisted_grasp->successes(), 0u);
  rig.run(2.5);
  EXPECT_EQ(rig.s.assisted_grasp->stage(), slate::Stage::wait);  // gave up
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.owner(Resource::right_hand), "GraspRelease.right");
  EXPECT_TRUE(rig.s.grasp->output().value().fingers_open);
  EXPECT_EQ(rig.robot.person().holding(0), "bottle");
}

TEST(SimSkills, AssistedGraspCuesAgainWhenThePersonTakesTheObjectBack) {
  SimRig rig("take_away.json");
  rig.take->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.assisted_grasp->successes() > 0; }, 14.0));
  const std::uint32_t reaches = rig.s.reach->status().value().activations;
  // The person takes the bottle out of the hand: GraspDetect drops, the still-requested skill is
  // ready again and reaches out once more.
  ASSERT_TRUE(rig.runUntil([&] { return rig.robot.person().holding(0) == "bottle"; }, 8.0));
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.reach->status().value().activations > reaches; }, 6.0))
      << "stage " << slate::toString(rig.s.assisted_grasp->stage());
  EXPECT_FALSE(rig.s.grasp->output().value().grasped);
  EXPECT_EQ(rig.owner(Resource::right_arm), "PersonReach.right");
  EXPECT_EQ(rig.s.assisted_grasp->successes(), 1u);
}

TEST(SimSkills, AssistedGiveHandsTheBottleToThePerson) {
  SimRig rig("give_take_back.json", {}, true);
  rig.run(1.5);
  ASSERT_TRUE(rig.s.grasp->output().value().grasped) << "the fixture's grasp was not held";
  ASSERT_EQ(rig.owner(Resource::right_hand), "PowerGrasp.right");
  rig.give->set(true);
  ASSERT_TRUE(rig.runUntil([&] { return rig.s.assisted_give->successes() > 0; }, 14.0))
      << "stage " << slate::toString(rig.s.assisted_give->stage()) << ", person " << rig.robot.person().currentAction();
  EXPECT_EQ(rig.s.assisted_give->failures(), 0u);
  // The hand opened because ContactDetect felt the person pull (no offer timeout by default).
  EXPECT_EQ(rig.s.assisted_give->lastTrigger(), HandOverTrigger::contact);
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.robot.person().idle() || rig.robot.person().currentAction() == "wait"; }, 4.0));
  EXPECT_EQ(rig.robot.person().holding(0), "bottle");  // the person has it
  EXPECT_FALSE(rig.robot.objectInHand("bottle", body::Side::right));
  rig.run(1.0);
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.owner(Resource::right_hand), "GraspRelease.right");
}
