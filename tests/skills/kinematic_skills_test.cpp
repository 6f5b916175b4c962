// The chapter 8 module graph on the KinematicRobot test double with scripted perception: where
// PersonReach reaches (§8.2: [θ, φ + π/4, r] of the face), who owns the arm and the hand at each
// stage, re-cueing and giving up when nobody hands anything, the arm going back to RetractArm when
// the person leaves, and no allocation in the tick.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "allocation_counter.hpp"
#include "domo/body/arm_model.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/slate/process.hpp"

using namespace domo;
using namespace domo::skills;
using robot::Resource;

namespace {

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

const kinematics::BodyKit& kit() {
  static const kinematics::BodyKit k(model());
  return k;
}

/// The robot, a process, the skills and a scripted person whose face is at face_W.
/// The "external module" that directs PersonReach's wrist (§8.2): writes `value` every cycle.
class OrientationSource final : public slate::Module {
 public:
  OrientationSource(slate::Process& p, slate::Wire<ReachOrientation>& wire, const ReachOrientation& value)
      : Module(p, "OrientationSource"), out_(writes(wire)), value_(value) {
    addThread("orientation", 10, [this] { out_.write(value_); });
  }

 private:
  slate::Writer<ReachOrientation> out_;
  const ReachOrientation& value_;
};

struct Rig {
  robot::KinematicRobot robot;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<PersonPercept> percepts;
  CooperativeSkills s;
  TaskRequest* take = nullptr;
  TaskRequest* give = nullptr;
  attention::EgoSphereFrame frame{egoSphereOrigin(model())};
  Vec3 face_W = Vec3(1.1, -0.15, 0.72);
  bool person_present = true;
  std::int64_t frame_index = 0;
  ReachOrientation orientation;  // what the "external module" asks of PersonReach (§8.2)

  explicit Rig(CooperativeSkillsParams params = {}) {
    // The arms' SEAs feel their own weight: τ = G(Θ) (the body model's holding torque).
    robot.setTorqueScript([](double, const robot::RobotState& st, robot::JointVector& tau) {
      static const body::ArmModel right(model(), body::Side::right), left(model(), body::Side::left);
      tau.setZero();
      tau.segment<6>(0) = right.gravityTorques(st.angle.segment<6>(0));
      tau.segment<6>(6) = left.gravityTorques(st.angle.segment<6>(6));
    });
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    s = CooperativeSkills::declare(*process, *bridge, kit(), percepts, params);
    process->add<OrientationSource>(*s.reach_orientation, orientation);
    take = &process->add<TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
    give = &process->add<TaskRequest>("GiveRequest", *s.task, *s.assisted_give);
    process->start();
  }
  /// What the perception front end would report at 30 Hz (every third cycle).
  void perceive() {
    if (process->cycle().index % 3 != 0) return;
    PersonPercept p;
    p.frame = frame_index++;
    if (person_present) {
      p.face.present = p.face.detected = true;
      p.face.x_W = face_W;
      p.face.x_S = frame.fromWorld(face_W);
    }
    percepts.write(p);
  }
  void run(double seconds) {
    for (int i = 0; i < int(std::lround(seconds * 100)); ++i) {
      process->runCycles(1);
      perceive();
    }
  }
  std::string owner(Resource r) const { return bridge->ownerName(r); }
  slate::Stage graspStage() const { return s.assisted_grasp->stage(); }
};

}  // namespace

TEST(KinematicSkills, PersonReachAimsBelowTheFaceAtTheReachDistance) {
  Rig rig;
  const attention::SesPoint face = rig.frame.fromWorld(rig.face_W);
  Vec3 wrist;
  ArmVec q;
  ASSERT_TRUE(rig.s.reach->reachTarget(face, wrist, q));
  const body::ArmModel arm(model(), body::Side::right);
  // The solved posture puts the wrist there (FK of the body model, independent of the IK).
  EXPECT_LT((arm.handPose(q).translation() - wrist).norm(), 1e-6);
  // 0.44 m from the shoulder centre, toward the point [θ, φ − π/4, r] of the SES (φ up).
  const Vec3 shoulder = arm.shoulderCentre();
  EXPECT_NEAR((wrist - shoulder).norm(), 0.44, 1e-6);
  const Vec3 aim = rig.frame.toWorld(attention::SesPoint{face.theta, face.phi - M_PI / 4, face.r});
  EXPECT_GT((wrist - shoulder).normalized().dot((aim - shoulder).normalized()), std::cos(0.02));
  // Below the face and in front of the robot: toward the person's midriff.
  EXPECT_LT(wrist.z(), rig.face_W.z() - 0.3);
  EXPECT_GT(wrist.x(), 0.25);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(q[i], arm.lowerLimits()[i]);
    EXPECT_LE(q[i], arm.upperLimits()[i]);
  }
}

TEST(KinematicSkills, GraspAxisToGravityIsTheSignedAngleInThePalmPlane) {
  // Hand-computed frames: the palm normal x_H along −X_W, the grasp axis y_H turned in the palm's
  // plane (spanned by Y_W and Z_W) from vertical; n × up = (−X) × Z = +Y gives the sign.
  auto frame = [](const Vec3& axis) {
    Mat3 R;
    R.col(0) = -Vec3::UnitX();
    R.col(1) = axis.normalized();
    R.col(2) = R.col(0).cross(R.col(1));
    return R;
  };
  EXPECT_NEAR(graspAxisToGravity(frame(Vec3::UnitZ())), 0.0, 1e-12);
  EXPECT_NEAR(graspAxisToGravity(frame(-Vec3::UnitZ())), 0.0, 1e-12);  // an axis, not a direction
  EXPECT_NEAR(graspAxisToGravity(frame(Vec3(0, 1, 1))), M_PI / 4, 1e-12);
  EXPECT_NEAR(graspAxisToGravity(frame(Vec3(0, -1, 1))), -M_PI / 4, 1e-12);
  EXPECT_NEAR(graspAxisToGravity(frame(Vec3(0, 1, 0))), M_PI / 2, 1e-12);
  EXPECT_NEAR(graspAxisToGravity(frame(Vec3(0, -1, 0))), M_PI / 2, 1e-12);
  // A palm tilted back by 30° (normal (−cos 30°, 0, sin 30°)): gravity's direction in its plane is
  // still the upward one, and an axis along it reads 0.
  Mat3 R;
  R.col(0) = Vec3(-std::cos(M_PI / 6), 0, std::sin(M_PI / 6));
  R.col(1) = Vec3(std::sin(M_PI / 6), 0, std::cos(M_PI / 6));
  R.col(2) = R.col(0).cross(R.col(1));
  EXPECT_NEAR(graspAxisToGravity(R), 0.0, 1e-12);
}

TEST(KinematicSkills, PersonReachTurnsTheWristToTheThesisGraspAxisAngles) {
  // §8.3.1: "the angle formed between z_W and gravity is [0°, −45°, 90°]" at the reach posture.
  // The reach target is the one of an orientation request (the roll alone, or the roll with the
  // elbow swung where the roll's range falls short).
  Rig rig;
  const body::ArmModel arm(model(), body::Side::right);
  for (const double deg : {0.0, -45.0, 90.0}) {
    ReachOrientation o;
    o.valid = o.by_grasp_axis = true;
    o.grasp_axis_to_gravity = deg * M_PI / 180.0;
    rig.orientation = o;
    rig.run(0.02);
    Vec3 wrist;
    ArmVec q;
    const attention::SesPoint face = rig.frame.fromWorld(rig.face_W);
    const domo::test::AllocationCounter count;  // the search runs in PersonReach's 100 Hz thread
    ASSERT_TRUE(rig.s.reach->reachTarget(face, wrist, q));
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_LT((arm.handPose(q).translation() - wrist).norm(), 1e-6);
    ArmVec qq = q;
    const double reached = rig.s.reach->turnWristToGraspAxis(qq, deg * M_PI / 180.0);
    // FK of the body model, independent of the search: the axis makes the angle (within 1°: for 0° at
    // this reach the roll and the swing both end at joint limits 0.7° short).
    const double a = graspAxisToGravity(arm.handPose(qq).rotation());
    EXPECT_NEAR(std::min(std::abs(a - deg * M_PI / 180.0), M_PI - std::abs(a - deg * M_PI / 180.0)), 0.0,
                1.0 * M_PI / 180.0)
        << deg;
    EXPECT_NEAR(reached, a, 1e-12);
    for (int i = 0; i < 6; ++i) {
      EXPECT_GE(q[i], arm.lowerLimits()[i]);
      EXPECT_LE(q[i], arm.upperLimits()[i]);
    }
    EXPECT_NEAR(qq[4], q[4], 1e-6);  // the target already had the roll
  }
}

TEST(KinematicSkills, WithoutARequestTheDefaultModulesHoldTheLimbs) {
  Rig rig;
  rig.run(4.0);
  EXPECT_EQ(rig.graspStage(), slate::Stage::wait);
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.owner(Resource::right_hand), "GraspRelease.right");
  EXPECT_EQ(rig.owner(Resource::head), "PersonSeek");
  EXPECT_EQ(rig.s.person_seek->mode(), SeekMode::track_face);
  // RetractArm brought the arm to its posture.
  const ArmVec q = rig.robot.trueState().angle.segment<6>(0);
  EXPECT_LT((q - RetractArmParams{}.posture).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_EQ(rig.s.retract->status().value().phase, MotorPhase::arrived);
}

TEST(KinematicSkills, AssistedGrasp_WaitsForContactAndReCuesWithoutOne) {
  // By default Detect waits for ContactDetect (Fig. 8-8): nobody touches the hand, so the hand never
  // closes and the person is cued again after detect_timeout.
  Rig rig;
  rig.take->set(true);
  bool closed = false, detected = false;
  double detect_start = -1.0;
  for (int i = 0; i < 2000 && rig.s.assisted_grasp->totalCues() == 0; ++i) {
    rig.run(0.01);
    if (!detected && rig.graspStage() == slate::Stage::detect) {
      detected = true;
      detect_start = rig.process->now();
    }
    closed = closed || rig.graspStage() == slate::Stage::control;
  }
  ASSERT_TRUE(detected);
  EXPECT_FALSE(closed);
  ASSERT_EQ(rig.s.assisted_grasp->totalCues(), 1u);
  EXPECT_NEAR(rig.process->now() - detect_start, HandOverSkillParams{}.detect_timeout, 0.05);
  EXPECT_EQ(rig.s.assisted_grasp->lastTrigger(), HandOverTrigger::none);
}

TEST(KinematicSkills, AssistedGrasp_WithAnOfferTimeoutClosesOnNothingReCuesThenGivesUp) {
  // With an offer timeout, nobody hands anything: the hand closes on nothing, GraspDetect fails, the
  // person is cued again; after max_cues the skill gives up and RetractArm lowers the arm (§8.2).
  CooperativeSkillsParams params;
  params.assisted_grasp.offer_timeout = 3.5;
  Rig rig(params);
  rig.take->set(true);
  rig.run(0.5);
  EXPECT_EQ(rig.graspStage(), slate::Stage::precondition);
  EXPECT_EQ(rig.owner(Resource::right_arm), "PersonReach.right");
  // PersonReach moves the wrist to its target.
  rig.run(3.0);
  EXPECT_LT((rig.robot.trueState().angle.segment<6>(0) - rig.s.reach->goal()).cwiseAbs().maxCoeff(), 0.02);
  // Detect: the skill's lowered stiffness is what the arm is commanded.
  bool saw_detect = false, saw_low = false;
  for (int i = 0; i < 600 && !saw_low; ++i) {
    rig.run(0.01);
    if (rig.graspStage() == slate::Stage::detect) {
      saw_detect = true;
      saw_low = rig.robot.commands()[0].stiffness == HandOverSkillParams{}.detect_stiffness;
    }
  }
  EXPECT_TRUE(saw_detect);
  EXPECT_TRUE(saw_low);
  // Control: PowerGrasp closes the hand.
  bool closed = false;
  for (int i = 0; i < 600 && !closed; ++i) {
    rig.run(0.01);
    closed = rig.owner(Resource::right_hand) == "PowerGrasp.right";
  }
  EXPECT_TRUE(closed);
  EXPECT_EQ(rig.s.assisted_grasp->lastTrigger(), HandOverTrigger::offer_timeout);  // nobody touched the hand
  // Every cue fails: three cues, then the skill gives up.
  int reach_activations = 0;
  for (int i = 0; i < 6000 && rig.s.assisted_grasp->failures() == 0; ++i) {
    rig.run(0.01);
    reach_activations = int(rig.s.reach->status().value().activations);
  }
  EXPECT_EQ(rig.s.assisted_grasp->failures(), 1u);
  EXPECT_EQ(rig.s.assisted_grasp->successes(), 0u);
  EXPECT_EQ(rig.s.assisted_grasp->totalCues(), 3u);
  EXPECT_EQ(reach_activations, 3);  // PersonReach was reactivated for each cue
  EXPECT_TRUE(rig.s.assisted_grasp->gaveUp());
  rig.run(3.0);
  EXPECT_EQ(rig.graspStage(), slate::Stage::wait);  // still requested, but it gave up
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.owner(Resource::right_hand), "GraspRelease.right");
  // A new request starts it again.
  rig.take->set(false);
  rig.run(0.1);
  rig.take->set(true);
  rig.run(1.0);
  EXPECT_EQ(rig.graspStage(), slate::Stage::precondition);
}

TEST(KinematicSkills, ThePersonLeavingHandsTheArmBackAndPersonSeekSearches) {
  Rig rig;
  rig.take->set(true);
  rig.run(4.0);
  ASSERT_EQ(rig.owner(Resource::right_arm), "PersonReach.right");
  rig.person_present = false;
  rig.run(1.0);  // the SES forgets the face after 1 s, PersonDetect keeps it located for person_memory
  EXPECT_EQ(rig.owner(Resource::right_arm), "PersonReach.right");
  rig.run(2.5);
  EXPECT_EQ(rig.graspStage(), slate::Stage::ready);
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
  EXPECT_EQ(rig.s.person_seek->mode(), SeekMode::search);
  EXPECT_GT(rig.s.assisted_grasp->regressions(), 0u);
  // The person comes back: the skill reaches again.
  rig.person_present = true;
  rig.run(1.0);
  EXPECT_EQ(rig.owner(Resource::right_arm), "PersonReach.right");
}

TEST(KinematicSkills, AssistedGiveIsNotReadyWithAnEmptyHand) {
  Rig rig;
  rig.give->set(true);
  rig.run(2.0);
  EXPECT_EQ(rig.s.assisted_give->stage(), slate::Stage::ready);  // GraspDetect is not signalled
  EXPECT_EQ(rig.owner(Resource::right_arm), "RetractArm.right");
}

TEST(KinematicSkills, TheTickDoesNotAllocate) {
  Rig rig;
  rig.take->set(true);
  rig.run(3.0);  // warm up: every module has run, the skill is reaching
  domo::test::AllocationCounter count;
  rig.run(20.0);  // reach, detect, control, success, re-cue...
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GT(rig.s.assisted_grasp->totalCues(), 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}

namespace {
/// Writes a scripted GraspPercept (what GraspDetect would say) for PowerGrasp's hold.
class GraspScript final : public slate::Module {
 public:
  GraspScript(slate::Process& p, slate::Wire<GraspPercept>& wire) : Module(p, "GraspScript"), out_(writes(wire)) {
    addThread("grasp", 10, [this] {
      GraspPercept g;
      g.status = Status::ok;
      g.grasped = grasped;
      out_.write(g);
    });
  }
  bool grasped = false;

 private:
  slate::Writer<GraspPercept> out_;
};
}  // namespace

TEST(KinematicSkills, PowerGraspHoldsThroughAShortGraspDetectDropOutAndLetsGoAfterALongOne) {
  robot::KinematicRobot robot;
  SteppedClock clock;
  clock.attach(robot);
  slate::Process process(clock);
  robot::RobotBridge bridge(process, robot);
  slate::Wire<GraspPercept>& wire = process.wire<GraspPercept>("TestGrasp");
  process.add<GraspRelease>(bridge, body::Side::right);
  PowerGraspModuleParams pp;  // hold_grace 0.5 s
  process.add<PowerGrasp>(bridge, body::Side::right, wire, pp);
  auto& script = process.add<GraspScript>(wire);
  process.start();
  auto owner = [&] { return process.moduleName(bridge.owner(Resource::right_hand)); };
  process.runCycles(50);
  EXPECT_EQ(owner(), "GraspRelease.right");  // no grasp: the hand is open
  script.grasped = true;
  process.runCycles(50);
  EXPECT_EQ(owner(), "PowerGrasp.right");  // the grasp reflex holds it
  script.grasped = false;                  // a 0.3 s drop-out (the object shifting in the hand)
  process.runCycles(30);
  EXPECT_EQ(owner(), "PowerGrasp.right");
  script.grasped = true;
  process.runCycles(20);
  script.grasped = false;  // gone for good: held for the grace, then the hand opens
  process.runCycles(40);
  EXPECT_EQ(owner(), "PowerGrasp.right");
  process.runCycles(30);
  EXPECT_EQ(owner(), "GraspRelease.right");
}
