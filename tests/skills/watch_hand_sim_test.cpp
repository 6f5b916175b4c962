// WatchHand (thesis Appendix A 38, §6.3.1, §9.5.4) on the simulated Domo: while a skill raises it, the
// gaze follows the right hand through a reach across the workspace, so the hand stays in the right
// eye's view; without the raise the head keeps its own gaze and the hand leaves the view. Scored with
// the simulator's truth (the hand's pose projected through the real eye pose and intrinsics), under
// the realistic calibration error.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "domo/core/clock.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/kinematics/head_controller.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/joint_trajectory.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/slate/process.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "allocation_counter.hpp"

using namespace domo;
using namespace domo::skills;

namespace {

// Stand-in for the skill whose precondition is "use WatchHand to direct the eye gaze to the hand"
// (TipUse, §9.5.4): raises WatchHand on the head arbitrator every cycle while set.
class WatchHandRequest final : public slate::Module {
 public:
  WatchHandRequest(slate::Process& p, robot::RobotBridge& bridge, const WatchHand& watch)
      : Module(p, "WatchHandRequest") {
    raise_ = raises(bridge.arbitrator(robot::Resource::head), watch, 1.0, "Precondition: watch the hand");
    addThread("request", 10, [this] {
      if (active_) raise_.raise();
    });
  }
  void set(bool active) noexcept { active_ = active; }

 private:
  slate::Raise raise_;
  bool active_ = false;
};

// The head's default behaviour in this test, below WatchHand: the gaze held on a fixed point ({W}).
class FixedGaze final : public slate::Module {
 public:
  FixedGaze(slate::Process& p, robot::RobotBridge& bridge, const body::RobotModel& model, const Vec3& target_W)
      : Module(p, "FixedGaze"),
        bridge_(bridge),
        head_(bridge.claimHead(*this, 0.1)),
        controller_(model),
        target_W_(target_W) {
    addThread("gaze", 10, [this] { update(); });
  }

 private:
  void update() noexcept {
    const kinematics::HeadVec q = bridge_.state().angle.segment<9>(static_cast<Eigen::Index>(body::kHeadBegin));
    const kinematics::GazeCommand g = controller_.step(q, target_W_, 0.01);
    robot::HeadCommand cmd{};
    for (std::size_t i = 0; i < body::kHeadDof; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      double a = g.ok() && g.commanded[i] ? g.angle[k] : q[k];
      if (i == body::kHeadDof - 1 || i == 2 || i == 3) a = 0.0;
      cmd.joints[i] = robot::JointCommand{a, 1.0, 0.0, robot::JointMode::angle};
    }
    head_.write(cmd);
  }
  robot::RobotBridge& bridge_;
  slate::Writer<robot::HeadCommand> head_;
  kinematics::HeadController controller_;
  Vec3 target_W_;
};

// Moves the right arm through canonical postures by minimum-jerk joint moves (a PersonReach-like
// reach across the workspace), starting after `start` seconds.
class ReachAcross final : public slate::Module {
 public:
  static constexpr int kWaypoints = 4;
  ReachAcross(slate::Process& p, robot::RobotBridge& bridge, const std::array<ArmVec, kWaypoints>& waypoints,
              double start)
      : Module(p, "ReachAcross"),
        bridge_(bridge),
        arm_(bridge.claimArm(*this, body::Side::right, 1.0)),
        waypoints_(waypoints),
        start_(start) {
    addThread("reach", 10, [this] { update(); });
  }
  bool done() const noexcept { return next_ >= kWaypoints && trajectory_.finished(now()); }
  /// True while the arm moves between waypoints (after the first one is reached).
  bool reaching() const noexcept { return next_ >= 2 && !done(); }

 private:
  void update() noexcept {
    const double t = now();
    const ArmVec q = bridge_.state().angle.segment<6>(0);
    if (!trajectory_.active()) trajectory_.start(q, q, t, 1.0, 0.0);
    if (t >= start_ && trajectory_.finished(t) && next_ < kWaypoints) {
      trajectory_.start(trajectory_.goal(), waypoints_[static_cast<std::size_t>(next_)], t, 0.9, 1.5);
      ++next_;
    }
    const ArmVec d = trajectory_.at(t);
    robot::ArmCommand c{};
    for (std::size_t i = 0; i < body::kArmDof; ++i) {
      c.joints[i] = robot::JointCommand{d[static_cast<Eigen::Index>(i)], 0.8, 0.0, robot::JointMode::angle};
    }
    arm_.write(c);
  }
  robot::RobotBridge& bridge_;
  slate::Writer<robot::ArmCommand> arm_;
  std::array<ArmVec, kWaypoints> waypoints_;
  double start_;
  JointTrajectory trajectory_;
  int next_ = 0;
};

sim::SimParams realisticEyes(bool render) {
  sim::SimParams p;
  p.calibration = sim::CalibrationError::realistic();  // 1° per head joint, 5 mm / 1° per eye mount, 2 % f
  p.render_eyes = render;
  return p;
}

struct WatchRig {
  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  WatchHand* watch = nullptr;
  WatchHandRequest* request = nullptr;
  ReachAcross* reach = nullptr;

  explicit WatchRig(bool render = false) : robot(sim::emptyScenario(), realisticEyes(render)) {
    clock = SteppedClock(robot.timeNs());
    clock.attach(robot);
    process = std::make_unique<slate::Process>(clock);
    bridge = std::make_unique<robot::RobotBridge>(*process, robot);
    const kinematics::CanonicalPostures& postures = kit.arm(body::Side::right).postures();
    // Hand targets ({W}, m): low on the right, high across the body, out to the right, back low.
    const std::array<Vec3, ReachAcross::kWaypoints> hands = {Vec3(0.35, -0.30, 0.05), Vec3(0.40, 0.05, 0.45),
                                                             Vec3(0.30, -0.50, 0.40), Vec3(0.40, -0.15, -0.05)};
    std::array<ArmVec, ReachAcross::kWaypoints> q{};
    for (std::size_t i = 0; i < hands.size(); ++i) {
      const kinematics::CanonicalMatch m = postures.nearest(hands[i]);
      if (!m.ok()) throw std::runtime_error("no canonical posture near a waypoint");
      q[i] = postures.postures()[static_cast<std::size_t>(m.index)].q;
    }
    watch = &process->add<WatchHand>(*bridge, kit.arm(body::Side::right));
    request = &process->add<WatchHandRequest>(*bridge, *watch);
    // Without WatchHand the eyes hold the first waypoint's hand.
    process->add<FixedGaze>(*bridge, robot.robotModel(), kit.arm(body::Side::right).arm().handPose(q[0]).translation());
    reach = &process->add<ReachAcross>(*bridge, q, 2.0);
    process->start();
  }

  // The true pixel of the right hand's {H} origin in the right eye: where the renderer sees it.
  std::optional<Vec2> handPixel() const {
    const vision::PinholeCamera eye(robot.trueEyeIntrinsics(robot::Eye::right));
    return eye.project(robot.cameraPose(robot::Eye::right), robot.handPose(body::Side::right).translation());
  }
};

struct ViewScore {
  int frames = 0;           // cycles scored (every 10 ms, during the reach)
  int outside = 0;          // cycles with the hand's {H} origin outside the margin
  double worst_edge = 1e9;  // px: smallest distance of the hand's pixel to the image border (negative: outside)
};

// Runs the whole reach, scoring every cycle after the first waypoint is reached.
ViewScore runReach(WatchRig& rig, double margin_px) {
  ViewScore s;
  const vision::CameraIntrinsics k = rig.robot.trueEyeIntrinsics(robot::Eye::right);
  for (int i = 0; i < 3000 && !rig.reach->done(); ++i) {
    rig.process->runCycles(1);
    if (!rig.reach->reaching()) continue;
    ++s.frames;
    const std::optional<Vec2> px = rig.handPixel();
    double edge = -1e9;
    if (px) {
      edge = std::min({px->x() + 0.5, k.width - 0.5 - px->x(), px->y() + 0.5, k.height - 0.5 - px->y()});
    }
    s.worst_edge = std::min(s.worst_edge, edge);
    if (edge < margin_px) ++s.outside;
  }
  return s;
}

// The margin: half the hand's apparent size at the nearest waypoint distance (~0.45 m from the eyes:
// a 10 cm palm spans ~60 px at f = 277 px), so that at least half of the hand is in view.
constexpr double kMarginPx = 30.0;

}  // namespace

TEST(WatchHandSim, TheHandStaysInTheRightEyesViewDuringAReachAcrossTheWorkspace) {
  WatchRig rig;
  rig.request->set(true);
  const ViewScore s = runReach(rig, kMarginPx);
  ASSERT_TRUE(rig.reach->done());
  EXPECT_GT(s.frames, 300);  // the three moves, 1.5 s or more each
  EXPECT_EQ(s.outside, 0) << "worst distance to the border " << s.worst_edge << " px";
  RecordProperty("worst_edge_px", static_cast<int>(std::lround(s.worst_edge)));
  const WatchHandStatus& st = rig.watch->lastStatus();
  EXPECT_TRUE(st.active);
  EXPECT_EQ(st.activations, 1u);
  EXPECT_EQ(rig.bridge->owner(robot::Resource::head), rig.watch->id());
  EXPECT_EQ(rig.robot.instabilityCount(), 0u);
}

TEST(WatchHandSim, WithoutTheRaiseTheHeadKeepsItsGazeAndTheHandLeavesTheView) {
  WatchRig rig;
  const ViewScore s = runReach(rig, kMarginPx);
  ASSERT_TRUE(rig.reach->done());
  EXPECT_FALSE(rig.watch->lastStatus().active);
  EXPECT_EQ(rig.watch->lastStatus().activations, 0u);
  EXPECT_NE(rig.bridge->owner(robot::Resource::head), rig.watch->id());
  EXPECT_GT(s.outside, s.frames / 4) << "the reach should carry the hand out of a fixed gaze";
  EXPECT_LT(s.worst_edge, 0.0);  // fully outside the image
  RecordProperty("frames_outside", s.outside);
}

TEST(WatchHandSim, TheTickDoesNotAllocate) {
  WatchRig rig;
  rig.request->set(true);
  std::size_t allocations = 0;
  for (int i = 0; i < 400; ++i) {
    domo::test::AllocationCounter count;
    rig.process->runCycles(1);
    if (i > 10) allocations += count.allocations();
  }
  EXPECT_TRUE(rig.watch->lastStatus().active);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.process->faults(), 0u);
}
