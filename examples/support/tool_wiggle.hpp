#pragma once
// A tool in the simulated Domo's right hand, presented to the right eye, and the tool-use modules that
// wiggle it and estimate its tip (WristWiggle, TipEstimate with its perception front end): the set-up
// shared by the TipEstimate tests and domo_tip_wiggle_experiment. The tool is put into the hand by a
// fixture (the simulator lays it across the palm, the fingers close on it), not handed over; the true
// tip (SimRobot::objectFeaturePoint, true camera and intrinsics) is recorded only to score the run.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/arm_primitives.hpp"
#include "domo/skills/hand_modules.hpp"
#include "domo/skills/latest_value.hpp"
#include "domo/skills/tip_estimate.hpp"
#include "domo/skills/tip_priors.hpp"
#include "domo/skills/wrist_wiggle.hpp"
#include "domo/slate/process.hpp"

namespace domo::examples {

/// A scene with one object of `kind` (scenario catalogue) named "tool", a cluttered background, no
/// table and no shelf; `diameter` > 0 replaces the kind's (for a tool: its handle's) diameter, m;
/// `bend` >= 0 replaces a hose's bend, degrees.
sim::Scenario toolScenario(const std::string& kind, double diameter = 0.0, double bend = -1.0);

/// The 29-joint posture with the right wrist at `wrist_W` and wrist angles `wrist` (swivel IK at the
/// nearest canonical posture) and the head fixating the point `gaze_H` of the hand frame (converged
/// offline with the head controller).
actuation::JointArray<double> presentationPosture(const kinematics::BodyKit& kit, const Vec3& wrist_W,
                                                  const Vec2& wrist, const Vec3& gaze_H);

/// Fixture: the robot at posture q with the tool laid across the right palm (acrossPalm with `tilt` and
/// `shift`), the fingers closed on it under the power-grasp command for 0.8 s while the simulator holds
/// it, then 0.5 s on the grasp alone.
void fixtureToolInRightHand(sim::SimRobot& robot, const actuation::JointArray<double>& q, double radius,
                            const Mat3& tilt, double shift);

/// Raises WristWiggle on the right arm while `wiggle`, holds PowerGrasp on the right hand and holds the
/// head at the posture it was given (the stand-in for TipUse and WatchHand in these set-ups).
class WiggleFixture final : public slate::Module {
 public:
  /// `hold_head` false: the head is left to the modules that compete for it (WatchHand under TipUse).
  WiggleFixture(slate::Process& p, robot::RobotBridge& bridge, const skills::WristWiggle& wiggler,
                const skills::PowerGrasp& grasp, const actuation::JointArray<double>& posture, bool hold_head = true);
  bool wiggle = false;
  /// false: the fixture lets go of the hand and the head (PowerGrasp's own hold keeps a grasped tool;
  /// a skill that needs the head or the hand, e.g. SwitchHands, can then take them).
  bool hold = true;

 private:
  slate::Raise wiggle_;
  slate::Raise grasp_;
  slate::Writer<robot::HeadCommand> head_;
  robot::HeadCommand head_cmd_{};
};

class ToolWiggleRig;

struct ToolWiggleSetup {
  std::string kind = "mixing_spoon";
  // Replaces toolScenario(kind, diameter) when set (it must hold the object "tool", e.g. containerScenario)
  std::optional<sim::Scenario> scenario;
  double diameter = 0.0;  // m, > 0: replaces the kind's (handle) diameter
  bool hold_head = true;  // the fixture holds the head at the presentation posture (false: WatchHand moves it)
  // The task category whose shipped prior x_q TipPriors gives WristWiggle and TipEstimate ("": none, the
  // free wiggle)
  std::string prior_category;
  bool perfect_calibration = false;
  int image_width = 0;  // > 0: the eyes' width (height 3/4 of it); 0: SimParams' default
  double shift = 0.08;  // m along the tool's axis from its middle (the tip's side out)
  double tilt = 0.0;    // rad: the grasp turned about the palm normal (x_H)
  double roll = 0.0;    // rad: the tool turned about its own axis in the grasp (where a bent hose points)
  double bend = -1.0;   // degrees, >= 0: a hose's bend (0 straight); < 0: the kind's default
  Vec3 wrist_W = Vec3(0.40, -0.05, 0.35);
  Vec2 wrist = Vec2(1.5, 0.4);
  Vec3 gaze_H = Vec3(0.0, 0.12, 0.0);  // the head fixates this point of {H}
  std::uint64_t calibration_seed = 1;
  skills::WristWiggleParams wiggle{};
  skills::TipPerceptionParams perception{};
  /// Called before the process starts, to add more modules to it (e.g. TipPose and TipServo).
  std::function<void(ToolWiggleRig&, const skills::BodyModules&, const skills::ArmPrimitives&)> add_modules;
};

/// The robot, the process and the modules of one wiggle, and the truth that scores it.
class ToolWiggleRig {
 public:
  explicit ToolWiggleRig(const ToolWiggleSetup& setup);

  /// One 10 ms cycle, then the perception front end; records the true tip's pixel of a new frame.
  void cycle();
  /// Wiggles until TipEstimate publishes, at most `seconds`; returns the largest displacement of the
  /// wrist centre from where it was when the wiggle began (m, the simulator's).
  double wiggleUntilEstimated(double seconds);

  /// The true tip in the true {H} (scoring).
  Vec3 trueTipH() const;
  /// The true tip's pixel in the right eye at each frame index (scoring).
  const std::map<std::int64_t, Vec2>& trueTipPixels() const noexcept { return true_px_; }
  /// Detections within `radius` px of the true tip's projection.
  int detectionsNearTheTip(double radius) const;

  sim::SimRobot robot;
  kinematics::BodyKit kit{robot.robotModel()};
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  skills::LatestValue<skills::TipRequest> requests;
  skills::LatestValue<skills::ObjectTip> results;
  tip::TaskPriorLibrary priors;             // the shipped priors (with a prior_category)
  skills::TipPriors* tip_priors = nullptr;  // with a prior_category
  skills::WristWiggle* wiggle = nullptr;
  skills::TipEstimate* estimate = nullptr;
  WiggleFixture* fixture = nullptr;
  std::unique_ptr<skills::TipPerception> perception;

 private:
  std::map<std::int64_t, Vec2> true_px_;
};

}  // namespace domo::examples
