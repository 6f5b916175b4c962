#pragma once
// BimanualFixture (thesis §10.2, Fig. 10-5) on the simulated Domo with the modules it coordinates: the
// set-up shared by domo_test_bimanual_sim and domo_bimanual_fixture. The scenario is
// data/sim/scenarios/bimanual_box.json without its scripted person actions (the caller enqueues them):
// the 0.30 × 0.22 × 0.16 m, 0.5 kg box on the table and the person 1.25 m in front. PersonDetect (on
// the rendered right-eye frames, outside the tick) and PersonSeek come from the chapter 8 graph;
// BimanualFixture, BimanualServo and PostureMove on each arm (skills::BimanualSkills) run on the measured
// joints and torques.
//
// Fixture (BoxFixture, support/box_fixture.hpp), in place of the person's hand: the box put between the
// palms of the cue posture and held there until BimanualServo holds it. The simulator's truth (object and
// palm poses) is used by the fixture to put the box there and by the callers to score; the skills never see it.
#include <functional>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/bimanual_skills.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/slate/process.hpp"
#include "support/box_fixture.hpp"

namespace domo::examples {

struct BimanualSetup {
  int image_width = 160;  // the eyes (160 × 120: PersonDetect's resolution, §8.1.2)
  bool realistic_calibration = true;
  skills::BimanualFixtureParams fixture{};
  skills::BimanualServoModuleParams servo{};
  double release_after = 0.3;  // s of holding before the fixture lets go of the box
  double press = 0.01;         // m the box is put into the right palm (the person's push, felt by ContactDetect)
  // m the box's centre is put below the palm points: its bottom then reaches below the hands, so that it
  // meets the table before they do (BimanualPlace)
  double below = 0.05;
  std::string box = "box";  // the scenario's object
  // The box's extents and mass in place of the scenario's (0: the scenario's): other boxes for the same
  // fixture (domo_bimanual_experiment). It starts on the table.
  Vec3 box_size = Vec3::Zero();
  double box_mass = 0.0;
};

class BimanualRig {
 public:
  explicit BimanualRig(const BimanualSetup& setup = {});
  BimanualRig(const BimanualRig&) = delete;
  BimanualRig& operator=(const BimanualRig&) = delete;
  ~BimanualRig();

  /// One 10 ms cycle, the perception front end, the box fixture, then `after_cycle` if set.
  void cycle();
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  /// Requests the skill ("domo hold this") and runs until BimanualServo holds the box in Success.
  bool untilHolding(double seconds);
  /// The request to lower the box ("lower the box").
  void requestLower(bool on) { lower->set(on); }

  /// Scoring (the simulator's truth): the box centre, and the box centre from the palms' midpoint (a
  /// box held without slipping keeps it).
  Vec3 boxW() const;
  Vec3 boxFromPalms() const;
  /// The module driving an arm ("none").
  std::string owner(robot::Resource r) const;
  /// The box fixture's step (cycle() calls it after the process cycle).
  void stepFixture();

  std::function<void()> after_cycle;
  BimanualSetup setup;
  BoxFixture box_fixture;
  sim::SimRobot robot;
  kinematics::BodyKit kit;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  std::unique_ptr<skills::BodyModules> body;
  std::unique_ptr<skills::ArmPrimitives> right, left;
  skills::LatestValue<skills::PersonPercept> percepts;
  skills::CooperativeSkills chapter8;
  skills::PostureMove* right_move = nullptr;
  skills::PostureMove* left_move = nullptr;
  skills::BimanualServoModule* servo = nullptr;
  skills::BimanualFixture* fixture = nullptr;
  skills::TaskRequest* hold = nullptr;
  skills::TaskRequest* lower = nullptr;
  std::unique_ptr<skills::PersonDetector> detector;
  std::unique_ptr<skills::PerceptionRunner> perception;
};

}  // namespace domo::examples
