// The simulated Domo: the MuJoCo model against the URDF, the SEA physical layer, the DSP layer
// (joint tracking, compliance, the watchdog), the robot interface, the time model, real-time
// discipline and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/core/clock.hpp"
#include "domo/sim/sim_robot.hpp"
#include "sim_test_util.hpp"

using namespace domo;
using namespace domo::sim;
using actuation::JointArray;
using actuation::JointCommand;
using actuation::JointMode;
using body::Joint;

using namespace domo::sim::test;

namespace {}  // namespace

TEST(SimModel, JointsAndMassesMatchTheUrdf) {
  // The MuJoCo model is generated from data/domo.urdf: at random postures every joint axis and
  // anchor and every link pose agree with the body layer's forward kinematics of the same URDF.
  SimRobot r(emptyScenario(), physicsOnly());
  const body::RobotModel& model = r.robotModel();
  body::RobotData data(model);
  std::mt19937 gen(3);
  for (int trial = 0; trial < 3; ++trial) {
    JointArray<double> q{};
    VecX q29(static_cast<Eigen::Index>(body::kJointCount));
    for (std::size_t j = 0; j < body::kJointCount; ++j) {
      const double lo = model.lowerLimits()[static_cast<Eigen::Index>(j)];
      const double hi = model.upperLimits()[static_cast<Eigen::Index>(j)];
      q[j] = std::uniform_real_distribution<double>(lo, hi)(gen);
      q29[static_cast<Eigen::Index>(j)] = q[j];
    }
    r.setPosture(q);
    body::forwardKinematics(model, data, q29);
    for (std::size_t k = 0; k < model.joints().size(); ++k) {
      const body::JointInfo& J = model.joint(static_cast<int>(k));
      const body::LinkInfo& child = model.link(J.child_link);
      const Iso3 T_mj = r.bodyPose(child.name);
      const Iso3& T_urdf = data.link_poses[static_cast<std::size_t>(J.child_link)];
      EXPECT_LT((T_mj.translation() - T_urdf.translation()).norm(), 1e-6) << child.name;
      EXPECT_LT((T_mj.rotation() - T_urdf.rotation()).norm(), 1e-6) << child.name;
      if (!J.isMovable()) continue;
      const SimRobot::ModelJoint mj = r.modelJoint(J.name);
      EXPECT_LT((mj.axis_W - data.joint_axes[k]).norm(), 1e-6) << J.name;
      EXPECT_LT((mj.anchor_W - T_urdf.translation()).norm(), 1e-6) << J.name;
      EXPECT_TRUE(mj.limited) << J.name;
      EXPECT_DOUBLE_EQ(mj.lower, J.limits.lower) << J.name;
      EXPECT_DOUBLE_EQ(mj.upper, J.limits.upper) << J.name;
    }
  }
  for (const body::LinkInfo& L : model.links()) {
    EXPECT_NEAR(r.modelBodyMass(L.name), L.mass, 1e-9) << L.name;
  }
}

TEST(SimModel, NothingTouchesAtRest) {
  // Arms hanging or held out: no self-contact (arm-torso, arm-arm) and no contact with the world.
  SimRobot r(emptyScenario(), physicsOnly());
  r.run(0.3);
  EXPECT_EQ(r.contactCount(), 0);
  r.setPosture(reachPosture());
  r.run(0.3);
  EXPECT_EQ(r.contactCount(), 0);
  // An arm swung across the body meets the torso (arm-torso collisions are on).
  JointArray<double> q{};
  q[body::index(Joint::right_shoulder_roll)] = -0.35;  // adduction into the torso
  q[body::index(Joint::right_shoulder_yaw)] = 0.0;
  r.setPosture(q);
  JointArray<JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) c[j] = JointCommand{q[j], 1.0, 0.0, JointMode::angle};
  bool touched = false;
  for (int i = 0; i < 50 && !touched; ++i) {
    r.setCommands(c);
    r.run(0.01);
    touched = r.contactCount() > 0;
  }
  EXPECT_TRUE(touched);
}

TEST(SimModel, EyeCamerasSitOnTheHeadChain) {
  SimRobot r(emptyScenario(), physicsOnly());
  JointArray<double> q{};
  q[body::index(Joint::neck_pan)] = 0.4;
  q[body::index(Joint::eye_tilt)] = 0.2;
  q[body::index(Joint::right_eye_pan)] = -0.1;
  r.setPosture(q);
  body::RobotData data(r.robotModel());
  VecX q29 = VecX::Zero(static_cast<Eigen::Index>(body::kJointCount));
  for (std::size_t j = 0; j < body::kJointCount; ++j) q29[static_cast<Eigen::Index>(j)] = q[j];
  body::forwardKinematics(r.robotModel(), data, q29);
  const Iso3 urdf = body::framePose(r.robotModel(), data, "right_camera");
  const Iso3 sim = r.cameraPose(Eye::right);
  EXPECT_LT((sim.translation() - urdf.translation()).norm(), 1e-9);
  EXPECT_LT((sim.rotation() - urdf.rotation()).norm(), 1e-9);
}

TEST(SimSea, SpringTorqueIsKsTimesDeflection) {
  // Eq. 4.1 physical layer: τ = Ks r² (θ_motor − θ) for every SEA, with Ks and r of the actuation params.
  SimRobot r(emptyScenario(), physicsOnly());
  runWith(r, hold(reachPosture(), 0.7), 2.5);
  const actuation::JointControllerParams params = actuation::domoJointControllerParams();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const SimJointState s = r.jointState(static_cast<Joint>(j));
    const actuation::JointParams& p = params.joints[j];
    if (!p.is_sea) {
      EXPECT_EQ(s.spring_torque, 0.0);
      continue;
    }
    const double k = p.sea.spring_stiffness * p.sea.lever_arm * p.sea.lever_arm;
    EXPECT_NEAR(s.spring_torque, k * (s.motor_angle - s.angle), 1e-9) << body::kJointNames[j];
  }
  // Holding the arm out forward, the shoulder spring carries the arm's weight: deflected by G/k.
  const SimJointState sp = r.jointState(Joint::right_shoulder_pitch);
  EXPECT_GT(sp.spring_torque, 3.0);
  EXPECT_NEAR(sp.spring_torque, r.gravityTorques()[0], 0.1);
}

TEST(SimSea, ArmTracksPosturesWithTheDspController) {
  SimRobot r(emptyScenario(), physicsOnly());
  const JointArray<double> q = reachPosture();
  runWith(r, hold(q, 0.8), 2.5);
  for (std::size_t j = 0; j < body::kArmDof; ++j) {
    EXPECT_NEAR(r.measurements()[j].angle, q[j], 0.01) << body::kJointNames[j];
    EXPECT_NEAR(r.measurements()[j].velocity, 0.0, 0.02) << body::kJointNames[j];
  }
  // A 0.5 Hz sinusoid of the elbow, 0.2 rad amplitude: tracked within a few hundredths of a radian.
  JointArray<JointCommand> c = hold(q, 0.8);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.01 * i;
    c[3].angle = q[3] + 0.2 * std::sin(2.0 * M_PI * 0.5 * t);
    ASSERT_TRUE(r.setCommands(c).ok());
    r.run(0.01);
    if (i > 50) worst = std::max(worst, std::abs(r.measurements()[3].angle - c[3].angle));
  }
  EXPECT_LT(worst, 0.08);
  EXPECT_EQ(r.instabilityCount(), 0u);
}

TEST(SimSea, SpringTorqueSensesAnExternalLoad) {
  // Compliance: a 10 N downward force on the palm changes each arm SEA's spring torque by the
  // joint torque of that force, (axis × (p − anchor)) · F, computed independently from the geometry.
  SimRobot r(emptyScenario(), physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  runWith(r, hold(q, 1.0), 1.5);
  JointArray<double> before{};
  for (std::size_t j = 0; j < body::kArmDof; ++j) before[j] = r.measurements()[j].spring_torque;
  const Vec3 p = r.bodyPose("right_palm") * Vec3(0.0, 0.0, -0.05);
  const Vec3 F(0.0, 0.0, -10.0);
  r.applyExternalForce("right_palm", F, p);
  runWith(r, hold(q, 1.0), 3.0);
  for (std::size_t j = 0; j < 4; ++j) {
    const SimRobot::ModelJoint mj = r.modelJoint(std::string(body::kJointNames[j]));
    const double load = mj.axis_W.cross(p - mj.anchor_W).dot(F);  // torque the force exerts on the joint
    const double change = r.measurements()[j].spring_torque - before[j];
    EXPECT_NEAR(change, -load, 0.05 * std::abs(load) + 0.05) << body::kJointNames[j];
  }
}

TEST(SimSea, StiffnessSetsHowFarAPushMovesTheArm) {
  // Kps = 0 (zero-gravity mode) lets a small push move the arm; Kps = 1 resists it (§4.3.2).
  auto displacement = [](double kps, JointMode mode) {
    SimRobot r(emptyScenario(), physicsOnly());
    const JointArray<double> q = reachPosture();
    r.setPosture(q);
    runWith(r, hold(q, 1.0), 1.0);
    JointArray<JointCommand> c = hold(q, kps);
    for (std::size_t j = 0; j < body::kArmDof; ++j) c[j].mode = mode;
    const Vec3 start = r.bodyPose("right_palm").translation();
    r.applyExternalForce("right_palm", Vec3(0.0, 4.0, 0.0), start);
    runWith(r, c, 1.0);
    return (r.bodyPose("right_palm").translation() - start).norm();
  };
  const double stiff = displacement(1.0, JointMode::angle);
  const double soft = displacement(0.0, JointMode::angle);
  const double limp = displacement(0.0, JointMode::zero_force);
  EXPECT_LT(stiff, 0.03);
  EXPECT_GT(soft, 0.08);
  EXPECT_GT(limp, 0.08);
  EXPECT_GT(soft, 4.0 * stiff);
}

TEST(SimDsp, WatchdogPutsTheArmsInZeroForceWhenCommandsStop) {
  // §5.1: lost commands put the arms in zero-force mode (gravity compensated: they do not fall).
  SimRobot r(emptyScenario(), physicsOnly());
  const JointArray<double> q = reachPosture();
  r.setPosture(q);
  runWith(r, hold(q, 0.8), 1.0);
  EXPECT_FALSE(r.watchdogExpired());
  r.run(0.5);  // no commands for 0.5 s > 0.1 s timeout
  EXPECT_TRUE(r.watchdogExpired());
  robot::RobotState st;
  ASSERT_EQ(r.readState(st), Status::ok);
  EXPECT_TRUE(st.zero_force_watchdog);
  // Zero force with gravity compensation: a limp arm drifts only slowly.
  EXPECT_NEAR(r.measurements()[0].angle, q[0], 0.15);
  // A push now moves it freely.
  const Vec3 start = r.bodyPose("right_palm").translation();
  r.applyExternalForce("right_palm", Vec3(0, 4.0, 0), start);
  r.run(0.8);
  EXPECT_GT((r.bodyPose("right_palm").translation() - start).norm(), 0.05);
  r.clearExternalForces();
  // Commands resume: control is restored.
  runWith(r, hold(q, 0.8), 2.5);
  EXPECT_FALSE(r.watchdogExpired());
  EXPECT_NEAR(r.measurements()[0].angle, q[0], 0.02);
  // The safety invariants ran on every step of the run (watchdog_zero_force among them) and held.
  EXPECT_EQ(r.invariants().ticks(), static_cast<std::uint64_t>(std::llround(r.time() * 1000)));
  EXPECT_TRUE(r.invariants().ok());
}

TEST(SimDsp, HicSpeedLimitKeepsTheHandBelow084MetresPerSecond) {
  // §4.6.1: the DSPs limit joint speeds so that the hand moves at most 0.84 m/s (HIC ≈ 100).
  auto peakHandSpeed = [](bool limit) {
    SimParams p = physicsOnly();
    p.hic_speed_limit = limit;
    SimRobot r(emptyScenario(), p);
    JointArray<double> q{};
    q[body::index(Joint::right_elbow_pitch)] = 0.2;
    r.setPosture(q);
    JointArray<JointCommand> c = hold(q, 1.0);
    runWith(r, c, 0.5);
    c[0].angle = 1.9;  // a big, fast reach: shoulder pitch forward
    c[1].angle = 0.6;  // and out
    c[3].angle = 1.6;  // while flexing the elbow
    double peak = 0.0;
    Vec3 last = r.handPose(body::Side::right).translation();
    for (int i = 0; i < 250; ++i) {
      runWith(r, c, 0.01);
      const Vec3 now = r.handPose(body::Side::right).translation();
      peak = std::max(peak, (now - last).norm() / 0.01);
      last = now;
    }
    return peak;
  };
  const double limited = peakHandSpeed(true), unlimited = peakHandSpeed(false);
  EXPECT_GT(unlimited, 0.9);       // the nominal joint limits alone allow more
  EXPECT_LT(limited, 0.84 * 1.1);  // the HIC limit holds (the reference is limited; tracking adds a little)
}

TEST(SimRobotInterface, StateCommandsAndRejections) {
  SimRobot r(emptyScenario(), physicsOnly());
  robot::RobotState st;
  EXPECT_EQ(r.readState(st), Status::ok);
  EXPECT_EQ(r.readState(st), Status::stale);  // nothing new since the last read
  r.step();
  ASSERT_EQ(r.readState(st), Status::ok);
  EXPECT_DOUBLE_EQ(st.stamp, 0.001);
  // A command with a NaN is rejected at the interface and never reaches the DSPs.
  robot::RobotCommand bad;
  bad.set(Joint::right_elbow_pitch, JointCommand{std::nan(""), 0.5, 0.0, JointMode::angle});
  const robot::CommandCheck check = r.command(bad);
  EXPECT_FALSE(check.ok());
  EXPECT_EQ(check.joint, static_cast<int>(body::index(Joint::right_elbow_pitch)));
  EXPECT_EQ(r.commands()[3].mode, JointMode::zero_force);
  robot::RobotCommand good;
  good.set(Joint::right_elbow_pitch, JointCommand{0.5, 0.5, 0.0, JointMode::angle});
  EXPECT_TRUE(r.command(good).ok());
  EXPECT_DOUBLE_EQ(r.commands()[3].angle, 0.5);
  // Speech output is recorded.
  EXPECT_EQ(r.say("hello"), Status::ok);
  EXPECT_TRUE(r.speaking());
  ASSERT_EQ(r.robotSpeech().size(), 1u);
  EXPECT_EQ(r.robotSpeech()[0].text, "hello");
  // Without rendering there is no frame.
  robot::CameraFrame f;
  EXPECT_EQ(r.grabFrame(Eye::right, f), Status::no_estimate);
}

TEST(SimRobotInterface, HeadGyroMeasuresTheHeadsAngularVelocity) {
  // §4.5.1: the gyroscope in the head. Panning the neck (head upright) turns the head about its z.
  SimRobot r(emptyScenario(), physicsOnly());
  JointArray<JointCommand> c = hold(JointArray<double>{}, 1.0);
  c[body::index(Joint::neck_pan)].angle = 1.0;
  double worst = 0.0, peak = 0.0;
  for (int i = 0; i < 40; ++i) {
    runWith(r, c, 0.01);
    robot::RobotState st;
    r.readState(st);
    const double pan_rate = st.velocity[static_cast<Eigen::Index>(body::index(Joint::neck_pan))];
    worst = std::max(worst, std::abs(st.head_gyro.z() - pan_rate));
    peak = std::max(peak, std::abs(st.head_gyro.z()));
  }
  EXPECT_GT(peak, 1.0);  // the neck pans at up to its 3 rad/s limit
  EXPECT_LT(worst, 0.05 * peak);
}

TEST(SimRobotInterface, SteppedClockAdvancesTenPhysicsStepsPerQuantum) {
  SimRobot r(emptyScenario(), physicsOnly());
  SteppedClock clock;
  clock.attach(r);
  clock.sleepUntilNs(msToNs(10));
  EXPECT_EQ(r.timeNs(), msToNs(10));
  clock.sleepUntilNs(msToNs(250));
  EXPECT_EQ(r.timeNs(), msToNs(250));
  EXPECT_EQ(r.timeNs(), clock.nowNs());
}

TEST(SimRealTime, PhysicsAndDspStepDoesNotAllocate) {
  Scenario s = parseScenario(R"({
    "objects": [{"name": "bottle", "kind": "bottle", "position": [0.7, 0.0, -0.06]}],
    "person": {"position": [1.2, 0, 0], "script": [{"action": "wave", "duration": 5}]}})");
  SimRobot r(s, physicsOnly());
  const JointArray<JointCommand> c = hold(reachPosture(), 0.6);
  r.setCommands(c);
  r.run(0.05);
  robot::RobotState st;
  domo::test::AllocationCounter count;
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) {
      r.setCommands(c);
      r.readState(st);
    }
    r.step();
  }
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(SimRealTime, StepsThatRenderTheEyesDoNotAllocateEither) {
  SimParams p;
  p.image_width = 160;
  p.image_height = 120;
  p.calibration = CalibrationError::realistic();  // the frame poses from forward kinematics, offsets applied
  SimRobot r(emptyScenario(), p);
  r.run(0.05);
  const std::int64_t before = r.latestFrameIndex(Eye::right);
  domo::test::AllocationCounter count;
  for (int i = 0; i < 100; ++i) r.step();
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(r.latestFrameIndex(Eye::right) - before, 3);  // 0.1 s at 30 Hz
  // Grabbing into a frame whose buffer has the right size reuses it.
  robot::CameraFrame f;
  ASSERT_EQ(r.grabFrame(Eye::right, f), Status::ok);
  const uchar* data = f.image.data;
  domo::test::AllocationCounter grab;
  ASSERT_EQ(r.grabFrame(Eye::left, f), Status::ok);
  EXPECT_EQ(f.image.data, data);
  EXPECT_EQ(grab.allocations(), 0u);
}

TEST(SimDeterminism, SameSeedSameStateLog) {
  const Scenario s = parseScenario(R"({
    "seed": 11,
    "objects": [{"name": "bottle", "kind": "bottle", "position": [0.7, 0.1, -0.06]},
                {"name": "cup", "kind": "paper_cup", "position": [0.7, -0.2, -0.1025]}],
    "person": {"position": [1.2, 0, 0], "script": [
      {"action": "wander", "area_min": [1.0, -0.4, 0], "area_max": [1.5, 0.4, 0], "duration": 1.0},
      {"action": "take_away", "object": "cup", "hand": "left"}]}})");
  auto runLog = [&](const Scenario& sc) {
    SimRobot r(sc, physicsOnly());
    std::string log;
    const JointArray<JointCommand> c = hold(reachPosture(), 0.6);
    for (int i = 0; i < 150; ++i) {
      r.setCommands(c);
      r.run(0.01);
      if (i % 10 == 0) log += r.stateJson() + "\n";
    }
    return log;
  };
  const std::string a = runLog(s);
  const std::string b = runLog(s);
  EXPECT_EQ(a, b);
  Scenario other = s;
  other.seed = 12;  // a different seed changes the person's random walk
  EXPECT_NE(a, runLog(other));
}
