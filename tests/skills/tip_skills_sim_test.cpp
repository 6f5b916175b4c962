// TipPose (thesis §9.2.1), TipServo (§9.2.2) and PalmServo (§9.6.1) as Slate modules on the simulated Domo.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/palm_detector.hpp"
#include "domo/skills/pixel_target.hpp"
#include "domo/skills/tip_modules.hpp"
#include "domo/slate/process.hpp"
#include "allocation_counter.hpp"
#include "tip_fixtures.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

// The spoon held up in front of the right eye (ours): the arm posture, and the fixed point the head looks at.
actuation::JointArray<double> startPosture() {
  actuation::JointArray<double> q{};
  const double arm[6] = {0.6, 0.1, 0.0, 1.6, 0.0, 0.0};
  for (int i = 0; i < 6; ++i) q[std::size_t(i)] = arm[i];
  return q;
}
Vec3 lookAtPoint() {
  Vec3 p(0.36, -0.17, 0.45);
  return p;
}
constexpr double kDepth = 0.35;  // m: Fig. 9-9's depth of the tip from the camera

sim::SimParams tipSimParams(bool realistic_calibration) {
  sim::SimParams p;
  p.image_width = 320;
  p.image_height = 240;
  if (realistic_calibration) p.calibration = sim::CalibrationError::realistic();
  return p;
}

struct TipRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<TipSighting> sightings;
  slate::Wire<ObjectTip>* tip_wire = nullptr;
  TipPoseModule* pose = nullptr;
  TipServo* servo = nullptr;
  TaskRequest* pose_request = nullptr;
  TaskRequest* servo_request = nullptr;
  skills::test::FixtureTipFeed* feed = nullptr;
  skills::test::TargetWriter* pose_target = nullptr;
  skills::test::TargetWriter* servo_target = nullptr;
  std::unique_ptr<skills::test::FixtureTrueTipSightings> truth_sightings;
  HandEye eyes{robot.robotModel(), body::Side::right, robot::Eye::right};
  Vec3 true_tip_H = Vec3::Zero();

  explicit TipRig(bool realistic_calibration, const actuation::JointArray<double>& posture = startPosture())
      : robot(skills::test::spoonScenario(), tipSimParams(realistic_calibration)) {
    skills::test::fixtureSpoonFixedInRightHand(robot, posture, 0.0);
    skills::test::holdArmsAndLookAt(robot, lookAtPoint(), 1.5);
    true_tip_H = skills::test::fixtureTrueTip(robot);
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    const BodyModules body = BodyModules::declare(*process, *bridge, kit);
    const ArmPrimitives arm = ArmPrimitives::declare(*process, body, body::Side::right);
    tip_wire = &process->wire<ObjectTip>("TipEstimate.right.Tip");
    pose = &process->add<TipPoseModule>(body, body::Side::right, *tip_wire);
    servo = &process->add<TipServo>(body, body::Side::right, tip_wire, sightings, robot.eyeIntrinsics());
    slate::Arbitrator& arm_arb = bridge->arbitrator(robot::Resource::right_arm);
    pose_request = &process->add<TaskRequest>("PoseRequest", arm_arb, *pose);
    servo_request = &process->add<TaskRequest>("ServoRequest", arm_arb, *servo);
    feed = &process->add<skills::test::FixtureTipFeed>(*bridge, *tip_wire, arm.power_grasp);
    pose_target = &process->add<skills::test::TargetWriter>("PoseTarget", pose->target());
    servo_target = &process->add<skills::test::TargetWriter>("ServoTarget", servo->target());
    truth_sightings = std::make_unique<skills::test::FixtureTrueTipSightings>(robot, sightings);
    process->start();
  }

  /// T_W_C of the right eye from the forward kinematics of the measured joints.
  Iso3 eyePose() {
    robot::RobotState s;
    robot.readState(s);
    eyes.update(s.angle);
    return eyes.T_W_C();
  }
  /// The true tip's pixel in the right eye (the true camera): the score.
  Vec2 trueTipPixel() const {
    const vision::PinholeCamera truth(robot.trueEyeIntrinsics(robot::Eye::right));
    return truth.project(robot.cameraPose(robot::Eye::right), robot.objectFeaturePoint("spoon"))
        .value_or(Vec2(1e9, 1e9));
  }
  /// Runs `seconds` of Slate cycles, the sightings fixture polled between them; counts what the cycles
  /// allocate into `allocations` when given.
  void run(double seconds, bool sightings_on = false, std::size_t* allocations = nullptr) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      {
        const domo::test::AllocationCounter count;
        process->runCycles(1);
        if (allocations) *allocations += count.allocations();
      }
      if (sightings_on) truth_sightings->poll();
      if (std::getenv("TIP_DEBUG") && i % 25 == 0) {
        const TipControlStatus& s =
            (servo->status().value().owns ? servo : static_cast<TipControlModule*>(pose))->lastStatus();
        const ArmVec q = bridge->state().angle.head<6>();
        const ArmVec l = (servo->status().value().owns ? servo : static_cast<TipControlModule*>(pose))->commanded() - q;
        std::printf("q %.2f %.2f %.2f %.2f %.2f %.2f lead %.3f %.3f %.3f %.3f %.3f %.3f\n", q[0], q[1], q[2], q[3],
                    q[4], q[5], l[0], l[1], l[2], l[3], l[4], l[5]);
        std::printf("t %.2f phase %s src %s err %.4f dir %.3f tip_W %.3f %.3f %.3f true %.3f %.3f %.3f px %.1f %.1f\n",
                    process->now(), toString(s.phase), toString(s.source), s.tip_error, s.direction_error, s.tip_W.x(),
                    s.tip_W.y(), s.tip_W.z(), robot.objectFeaturePoint("spoon").x(),
                    robot.objectFeaturePoint("spoon").y(), robot.objectFeaturePoint("spoon").z(), trueTipPixel().x(),
                    trueTipPixel().y());
      }
    }
  }
  std::string owner() const { return bridge->ownerName(robot::Resource::right_arm); }
};

TipTarget tipAt(const Vec3& p) {
  TipTarget t;
  t.valid = true;
  t.tip_W = p;
  return t;
}

/// Fig. 9-9's 100-pixel square in the 320 × 240 right-eye image, centred on the image.
const Vec2 kSquare[4] = {Vec2(109.5, 69.5), Vec2(209.5, 69.5), Vec2(209.5, 169.5), Vec2(109.5, 169.5)};

/// A 2 cm error of x̂_t, across the right eye's optical axis at the start posture (in {H}).
Vec3 lateralError(TipRig& rig) {
  const Iso3 T_W_C = rig.eyePose();
  robot::RobotState st;
  rig.robot.readState(st);
  const Iso3 T_W_H = rig.kit.arm(body::Side::right).arm().handPose(st.angle.head<6>());
  return T_W_H.linear().transpose() * (T_W_C.linear() * Vec3(0.02, 0.0, 0.0));
}

struct SquareRun {
  double mean_px = 0.0;  // mean over the corners of the true tip's pixel error at the end of each
  double max_px = 0.0;
};

/// Traces the square with `module` raised through `request` and `target`, `dwell` seconds per corner.
SquareRun traceSquare(TipRig& rig, TaskRequest& request, skills::test::TargetWriter& target, double dwell,
                      bool sightings) {
  SquareRun out;
  request.set(true);
  for (const Vec2& corner : kSquare) {
    // The target from the pixel at Fig. 9-9's depth through the camera pose of the measured head joints.
    target.target = tipAt(pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), corner, kDepth));
    rig.run(dwell, sightings);
    const double e = (rig.trueTipPixel() - corner).norm();
    out.mean_px += e / 4.0;
    out.max_px = std::max(out.max_px, e);
  }
  request.set(false);
  return out;
}

}  // namespace

TEST(TipSkillsSim, TipPoseBringsTheSpoonTipToA3dTarget) {
  TipRig rig(false);
  rig.feed->tip_H = rig.true_tip_H;  // fixtureTrueTip: TipEstimate's output stand-in
  rig.feed->valid = true;
  const Vec3 target = pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), Vec2(209.5, 69.5), kDepth);
  rig.pose_target->target = tipAt(target);
  rig.pose_request->set(true);
  rig.run(5.0);
  EXPECT_EQ(rig.owner(), "TipPose.right");
  const TipControlStatus& s = rig.pose->lastStatus();
  EXPECT_EQ(s.source, TipSource::estimate);
  EXPECT_EQ(s.phase, TipControlPhase::arrived);
  // The controller's own error (x̂_t through the forward kinematics of the measured arm): below the
  // arrival threshold.
  EXPECT_LT((s.tip_W - target).norm(), rig.pose->params().arrived_error);
  // The true tip: that, plus how far the spoon sags in the simulated weld since the fixture measured x̂_t
  // (the true tip against x̂_t through the true hand pose; measured here, about 4 mm).
  const Vec3 tip = rig.robot.objectFeaturePoint("spoon");
  const double sag = (rig.robot.handPose(body::Side::right) * rig.true_tip_H - tip).norm();
  EXPECT_LT(sag, 0.005);
  EXPECT_LT((tip - target).norm(), rig.pose->params().arrived_error + sag + 1e-3)
      << "tip " << tip.transpose() << " target " << target.transpose();
  RecordProperty("tip_error_mm", static_cast<int>(std::lround(1000 * (tip - target).norm())));
  rig.pose_request->set(false);
  rig.run(0.5);
  EXPECT_EQ(rig.owner(), "RetractArm.right");
}

TEST(TipSkillsSim, TipServoTracesThePixelSquareBetterThanTipPoseWithA2cmTipError) {
  // Fig. 9-9 with the realistic camera calibration error: x̂_t off by 2 cm across the optical axis.
  // TipPose traces the square open loop; TipServo with the sightings of a perfect tracker stand-in
  // (FixtureTrueTipSightings: the true tip through the true camera).
  SquareRun open_loop, servo;
  {
    TipRig rig(true);
    rig.feed->tip_H = rig.true_tip_H + lateralError(rig);
    rig.feed->valid = true;
    open_loop = traceSquare(rig, *rig.pose_request, *rig.pose_target, 3.0, false);
  }
  {
    TipRig rig(true);
    rig.feed->tip_H = rig.true_tip_H + lateralError(rig);
    rig.feed->valid = true;
    servo = traceSquare(rig, *rig.servo_request, *rig.servo_target, 3.0, true);
    EXPECT_EQ(rig.servo->lastStatus().source, TipSource::online);
    EXPECT_GT(rig.servo->lastStatus().sightings_used, 100u);
    EXPECT_EQ(rig.servo->lastStatus().sightings_rejected, 0u);
  }
  RecordProperty("tippose_mean_px", static_cast<int>(std::lround(open_loop.mean_px)));
  RecordProperty("tipservo_mean_px", static_cast<int>(std::lround(servo.mean_px)));
  std::printf("TipPose %.1f px mean (max %.1f), TipServo %.1f px mean (max %.1f)\n", open_loop.mean_px,
              open_loop.max_px, servo.mean_px, servo.max_px);
  // 2 cm at 350 mm is 16 px at f = 277 px: TipPose is off by at least most of it.
  EXPECT_GT(open_loop.mean_px, 10.0);
  EXPECT_LT(servo.max_px, 4.0);
  EXPECT_LT(servo.mean_px, 0.25 * open_loop.mean_px);
}

TEST(TipSkillsSim, TipServoTicksAllocateNothing) {
  TipRig rig(true);
  rig.feed->tip_H = rig.true_tip_H;
  rig.feed->valid = true;
  rig.servo_target->target = tipAt(pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), kSquare[1], kDepth));
  rig.servo_request->set(true);
  rig.run(1.0, true);  // warm up: the module has taken the arm and y_t
  std::size_t allocations = 0;
  rig.run(3.0, true, &allocations);  // servoing on sightings, then holding
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.servo->lastStatus().source, TipSource::online);
  EXPECT_GT(rig.truth_sightings->written, 60);
  EXPECT_EQ(rig.process->faults(), 0u);
  // TipPose too.
  rig.servo_request->set(false);
  rig.pose_target->target = rig.servo_target->target;
  rig.pose_request->set(true);
  rig.run(0.5);
  allocations = 0;
  rig.run(2.0, false, &allocations);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.owner(), "TipPose.right");
}

TEST(TipSkillsSim, BadInputNeverBecomesAMotorCommand) {
  TipRig rig(false);
  rig.feed->tip_H = rig.true_tip_H;
  rig.feed->valid = true;
  const Vec3 target = pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), kSquare[1], kDepth);
  rig.servo_target->target = tipAt(target);
  rig.servo_request->set(true);
  rig.run(2.0, true);
  ASSERT_EQ(rig.owner(), "TipServo.right");
  const body::ArmModel& model = rig.kit.arm(body::Side::right).arm();
  auto armCommandFinite = [&] {
    for (std::size_t j = 0; j < 6; ++j) {
      const auto& c = rig.robot.commands()[body::armBegin(body::Side::right) + j];
      if (!std::isfinite(c.angle) || !std::isfinite(c.stiffness) || !std::isfinite(c.bias_torque)) return false;
    }
    return true;
  };
  // A NaN target: held where it is, reported.
  rig.servo_target->target.tip_W.x() = std::nan("");
  const Vec3 before = model.handPose(rig.bridge->state().angle.head<6>()).translation();
  rig.run(1.0, true);
  EXPECT_EQ(rig.servo->lastStatus().phase, TipControlPhase::invalid_input);
  EXPECT_GT(rig.servo->lastStatus().invalid_inputs, 90u);
  EXPECT_TRUE(armCommandFinite());
  EXPECT_LT((model.handPose(rig.bridge->state().angle.head<6>()).translation() - before).norm(), 0.005);
  EXPECT_EQ(rig.owner(), "TipServo.right");
  // NaN sightings: rejected, y_t not updated (it goes stale after max_age and the controller falls back to x̂_t).
  rig.servo_target->target = tipAt(target);
  rig.truth_sightings->corrupt = true;
  rig.run(0.05, true);  // the last good sighting, written before, is taken
  const std::uint64_t used = rig.servo->lastStatus().sightings_used;
  rig.run(1.5, true);
  EXPECT_EQ(rig.servo->lastStatus().sightings_used, used);
  EXPECT_GT(rig.servo->lastStatus().sightings_rejected, 30u);
  EXPECT_EQ(rig.servo->lastStatus().source, TipSource::estimate);
  EXPECT_TRUE(armCommandFinite());
  // A NaN x̂_t from TipEstimate: TipPose holds and reports.
  rig.servo_request->set(false);
  rig.pose_target->target = tipAt(target);
  rig.feed->tip_H.y() = std::nan("");
  rig.pose_request->set(true);
  rig.run(1.0);
  EXPECT_EQ(rig.owner(), "TipPose.right");
  EXPECT_EQ(rig.pose->lastStatus().phase, TipControlPhase::invalid_input);
  EXPECT_TRUE(armCommandFinite());
  // A NaN pixel target never makes a finite target.
  EXPECT_FALSE(pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), Vec2(std::nan(""), 3.0), kDepth).allFinite());
  EXPECT_FALSE(pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), kSquare[0], -0.1).allFinite());
}

TEST(TipSkillsSim, TipServoGatesFreshDetectionsAndTellsTheFrontEnd) {
  // §9.2.2 steps 2-3: a fresh detection near x̂_t's projection (re)initialises the tracker, one far away
  // does not; the decision goes back to the front end on feedback().
  TipRig rig(false);
  rig.feed->tip_H = rig.true_tip_H;
  rig.feed->valid = true;
  rig.servo_target->target = tipAt(pixelDepthTarget(rig.robot.eyeIntrinsics(), rig.eyePose(), kSquare[1], kDepth));
  rig.servo_request->set(true);
  rig.run(0.5);
  robot::RobotState st;
  rig.robot.readState(st);
  TipSighting d;
  d.stamp = rig.robot.time();
  d.frame = 7;
  d.status = Status::ok;
  d.tracked = false;
  d.T_C_H = rig.eyePose().inverse() * rig.kit.arm(body::Side::right).arm().handPose(st.angle.head<6>());
  const vision::PinholeCamera cam(rig.robot.eyeIntrinsics());
  d.pixel = *cam.project(d.T_C_H * rig.true_tip_H);
  rig.sightings.write(d);
  rig.run(0.02);
  TipServoFeedback f;
  ASSERT_TRUE(rig.servo->feedback().read(f));
  EXPECT_TRUE(f.reinitialise);
  EXPECT_EQ(f.frame, 7);
  EXPECT_TRUE(f.x_hat_H.ok());
  EXPECT_EQ(rig.servo->lastStatus().source, TipSource::online);
  d.frame = 8;
  d.pixel += Vec2(60.0, 0.0);  // 12 σ_t away: a false detection
  const std::uint64_t rejected = rig.servo->lastStatus().sightings_rejected;
  rig.sightings.write(d);
  rig.run(0.02);
  ASSERT_TRUE(rig.servo->feedback().read(f));
  EXPECT_FALSE(f.reinitialise);
  EXPECT_EQ(f.frame, 8);
  EXPECT_EQ(rig.servo->lastStatus().sightings_rejected, rejected + 1);
}

namespace {

// --- PalmServo (§9.6.1) ------------------------------------------------------------------------------------

sim::Scenario palmScenario() {
  sim::Scenario sc = sim::emptyScenario();
  sc.name = "palm_servo";
  sc.background.clutter = true;  // an everyday cluttered background behind the hand (Fig. 9-16)
  sc.table.enabled = true;
  return sc;
}

// The open right hand up in front of the right eye, the palm facing it (ours).
actuation::JointArray<double> palmPosture() {
  actuation::JointArray<double> q{};
  const double arm[6] = {0.15, 0.45, 0.0, 2.0, -1.5, 0.0};
  for (int i = 0; i < 6; ++i) q[std::size_t(i)] = arm[i];
  return q;
}

struct PalmRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  LatestValue<TipSighting> sightings;
  PalmServo* palm = nullptr;
  TaskRequest* request = nullptr;
  skills::test::TargetWriter* target = nullptr;
  PalmDetector detector;
  PalmPerceptionRunner runner;
  HandEye eyes{robot.robotModel(), body::Side::right, robot::Eye::right};
  std::vector<PalmDetection> detections;

  explicit PalmRig(bool realistic_calibration)
      : robot(palmScenario(), tipSimParams(realistic_calibration)),
        detector(robot.robotModel()),
        runner(robot, detector, sightings) {
    robot.setPosture(palmPosture());
    skills::test::holdArmsAndLookAt(robot, Vec3(0.30, -0.25, 0.36), 1.5);
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    const BodyModules body = BodyModules::declare(*process, *bridge, kit);
    ArmPrimitives::declare(*process, body, body::Side::right);  // GraspRelease keeps the hand open
    palm = &process->add<PalmServo>(body, body::Side::right, sightings, robot.eyeIntrinsics());
    request = &process->add<TaskRequest>("PalmRequest", bridge->arbitrator(robot::Resource::right_arm), *palm);
    target = &process->add<skills::test::TargetWriter>("PalmTarget", palm->target());
    process->start();
  }
  Iso3 eyePose() {
    robot::RobotState s;
    robot.readState(s);
    eyes.update(s.angle);
    return eyes.T_W_C();
  }
  /// The true palm point's pixel in the true camera.
  Vec2 truePalmPixel() const {
    const vision::PinholeCamera truth(robot.trueEyeIntrinsics(robot::Eye::right));
    const Vec3 p = robot.handPose(body::Side::right) * palm->servoParams().fixed_tip_H;
    return truth.project(robot.cameraPose(robot::Eye::right), p).value_or(Vec2(1e9, 1e9));
  }
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) {
      process->runCycles(1);
      if (runner.poll() && detector.last().sighting.status == Status::ok) detections.push_back(detector.last());
      if (std::getenv("TIP_DEBUG") && i % 25 == 0) {
        const TipControlStatus& s = palm->lastStatus();
        const PalmDetection& d = detector.last();
        const ArmVec q = bridge->state().angle.head<6>();
        std::printf("q %.2f %.2f %.2f %.2f %.2f %.2f\n", q[0], q[1], q[2], q[3], q[4], q[5]);
        std::printf(
            "t %.2f phase %s src %s err %.4f dir %.3f used %d rej %d | pred %.1f %.1f r %.1f mot %.1f regions %d cand "
            "%d det %.1f %.1f | true %.1f %.1f\n",
            process->now(), toString(s.phase), toString(s.source), s.tip_error, s.direction_error,
            int(s.sightings_used), int(s.sightings_rejected), d.predicted.x(), d.predicted.y(), d.predicted_radius,
            d.predicted_motion, d.regions, d.candidates, d.region.centre.x(), d.region.centre.y(), truePalmPixel().x(),
            truePalmPixel().y());
      }
    }
  }
};

}  // namespace

TEST(TipSkillsSim, PalmServoBringsThePalmToAPixelTargetWithItsOwnDetector) {
  PalmRig rig(true);
  // The target: 40 px right and 30 px down of where the kinematics put the palm now, 3 cm nearer the eye.
  robot::RobotState st;
  rig.robot.readState(st);
  const Iso3 T_W_C = rig.eyePose();
  const Vec3 p0 =
      rig.kit.arm(body::Side::right).arm().handPose(st.angle.head<6>()) * rig.palm->servoParams().fixed_tip_H;
  const vision::PinholeCamera cam(rig.robot.eyeIntrinsics());
  const Vec3 p0_C = T_W_C.inverse() * p0;
  const Vec2 target_px = *cam.project(p0_C) + Vec2(40.0, 30.0);
  TipTarget t;
  t.valid = true;
  t.tip_W = pixelDepthTarget(rig.robot.eyeIntrinsics(), T_W_C, target_px, p0_C.z() - 0.03);
  t.orient = true;
  t.direction_W = facingCamera(T_W_C, t.tip_W);  // the open hand faces the camera
  rig.target->target = t;
  rig.request->set(true);
  // Detections while the hand moves; y_t is kept for max_age = 5 s after the last one (palmServoParams).
  std::vector<double> all_bias_px,
      bias_px;  // each sighting against the true palm point's pixel in the true camera at that time
  for (int i = 0; i < 450; ++i) {
    const std::size_t n = rig.detections.size();
    rig.run(0.01);
    if (rig.detections.size() > n) {
      const TipSighting& d = rig.detections.back().sighting;
      all_bias_px.push_back((d.pixel - rig.truePalmPixel()).norm());
      // The sightings TipServo's gate lets through (p(d | p_t, c) > ε, §9.2.2), which move y_t.
      if (rig.palm->onlineTip().shouldReinitialiseTracker(d.pixel, d.T_C_H)) bias_px.push_back(all_bias_px.back());
    }
  }
  const TipControlStatus& s = rig.palm->lastStatus();
  // The detector found the open hand: sightings passed the kinematic filter and landed on the hand, within
  // 1.5 × the palm's predicted image radius of the true palm point (the open hand, fingers included, is about
  // that large; the convex shape's centre is not exactly p_t), on average within the radius.
  ASSERT_GE(all_bias_px.size(), 5u);
  ASSERT_GE(bias_px.size(), 3u);
  double mean_all = 0.0;
  for (double b : all_bias_px) {
    EXPECT_LT(b, 1.5 * rig.detections.back().predicted_radius);
    mean_all += b / static_cast<double>(all_bias_px.size());
  }
  EXPECT_LT(mean_all, rig.detections.back().predicted_radius);
  double mean_bias = 0.0;
  for (double b : bias_px) mean_bias += b / static_cast<double>(bias_px.size());
  EXPECT_GT(s.sightings_used, 3u);
  // The visual loop closed: the controlled point y_t (through the measured arm) is at the target.
  EXPECT_EQ(s.source, TipSource::online);
  EXPECT_LT(s.tip_error, rig.palm->params().arrived_error);
  // The true palm point: within the arrival threshold plus the detector's measured offset from p_t at the
  // target's depth, plus 5 mm (the sightings' pixel noise and the hand still moving at the last one).
  const Vec3 palm_true = rig.robot.handPose(body::Side::right) * rig.palm->servoParams().fixed_tip_H;
  const double allowed = rig.palm->params().arrived_error + mean_bias * (p0_C.z() - 0.03) / cam.intrinsics().f + 0.005;
  EXPECT_LT((palm_true - t.tip_W).norm(), allowed);
  // In the image (the true camera): the same offset, plus 5 px.
  EXPECT_LT((rig.truePalmPixel() - target_px).norm(), mean_bias + 5.0);
  std::printf(
      "PalmServo: %zu sightings (%d used, %d gated out), offset of the gated ones from p_t %.1f px mean; y_t %.1f mm "
      "from the target, "
      "the true palm %.1f mm (allowed %.1f), %.1f px in the image\n",
      all_bias_px.size(), int(s.sightings_used), int(s.sightings_rejected), mean_bias, 1000 * s.tip_error,
      1000 * (palm_true - t.tip_W).norm(), 1000 * allowed, (rig.truePalmPixel() - target_px).norm());
  RecordProperty("palm_error_mm", static_cast<int>(std::lround(1000 * (palm_true - t.tip_W).norm())));
}
