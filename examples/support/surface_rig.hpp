#pragma once
// SurfaceTest and SurfacePlace (thesis §7.4-7.5) on the simulated Domo: the set-up shared by the surface
// tests and the SurfacePlace experiment (domo_surface_place_experiment, Fig. 7-10). A shelf in front of the
// right arm, a table, the cluttered walls; the surface skill graph on one process with ShelfDetect fed from
// the rendered right eye outside the tick. The fixture steps (an object put into the hand, its true tip
// fed as TipEstimate's output) are named as such; everything the skills decide on is sensed.
#include <functional>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"

namespace domo::examples {

/// The shelf scene: the shelf's edge at `edge` (the top of its leading edge's middle, {W}) heading `yaw`,
/// a 60 mm, 180 mm bottle named "bottle" on the table, day lighting, the cluttered walls.
sim::Scenario shelfScene(const Vec3& edge = Vec3(0.50, -0.22, 0.30), double yaw = 0.0);

/// The eyes at 15 Hz; the robot's camera calibration off by CalibrationError::realistic() unless
/// `perfect_calibration`.
sim::SimParams shelfSimParams(int width = 160, int height = 120, bool perfect_calibration = false);

/// Fixture: feeds SurfacePlace the tip `tip_H` while `tip_valid` (TipEstimate's output in the full system)
/// and raises PowerGrasp on the right hand (priority 5) while `hold`, every 10 ms.
class TipAndHold final : public slate::Module {
 public:
  TipAndHold(slate::Process& p, robot::RobotBridge& bridge, skills::SurfacePlace& place,
             const skills::PowerGrasp& grasp);
  bool tip_valid = false;
  bool hold = false;
  Vec3 tip_H = Vec3::Zero();  // the object's tip in {H}, m

 private:
  slate::Raise grasp_;
  slate::Writer<skills::ObjectTip> tip_;
};

class SurfaceRig {
 public:
  SurfaceRig(const sim::Scenario& scenario, const sim::SimParams& sim_params, skills::SurfaceSkillsParams params = {});

  /// One 10 ms cycle, ShelfDetect's perception outside the tick, then `after_cycle` if set.
  void cycle();
  /// Cycles until `done()` or `seconds`; true if done.
  template <class Done>
  bool runUntil(Done done, double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  void run(double seconds) {
    runUntil([] { return false; }, seconds);
  }
  /// The module driving `r` ("none").
  std::string owner(robot::Resource r) const;

  /// SurfaceTest requested until it finishes (then withdrawn, and RetractArm given time to arrive);
  /// true if it succeeded.
  bool surfaceTest(double seconds = 25.0);
  /// Fixture: `object` laid across the right palm at the grasp point for a cylinder of `radius` (shifted
  /// `shift` m along its own axis), fixed there while PowerGrasp closes for 1 s, then held by the grasp alone
  /// for 0.5 s. True if GraspDetect signals a grasp and the object is in the hand.
  bool putInHand(const std::string& object, double radius, double shift = 0.0);
  /// The object's true tip (SimRobot::objectFeaturePoint) in the measured hand frame {H} (fixture).
  Vec3 trueTipH(const std::string& object) const { return inHand(robot.objectFeaturePoint(object)); }
  /// A point of {W} in the hand frame {H} from the forward kinematics of the measured arm.
  Vec3 inHand(const Vec3& p_W) const;
  /// SurfacePlace requested with the tip `tip_H` until it finishes, then withdrawn and `settle` s run;
  /// true if it succeeded.
  bool place(const Vec3& tip_H, double seconds = 20.0, double settle = 2.5);

  /// The object's axis (its z) to the vertical, degrees (scoring).
  double tiltDeg(const std::string& object) const;
  /// The object rests on the board (within its depth and width), scoring.
  bool onTheBoard(const std::string& object) const;

  sim::Scenario scenario;
  sim::SimRobot robot;
  kinematics::BodyKit kit;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  skills::LatestValue<skills::ShelfPercept> percepts;
  skills::SurfaceSkills s;
  skills::TaskRequest* test = nullptr;
  skills::TaskRequest* place_request = nullptr;
  TipAndHold* feed = nullptr;
  skills::ShelfDetector detector;
  std::unique_ptr<skills::ShelfPerceptionRunner> runner;
  std::function<void()> after_cycle;  // called after every cycle (outside the tick)
};

}  // namespace domo::examples
