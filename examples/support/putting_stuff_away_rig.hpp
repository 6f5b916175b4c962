#pragma once
// PuttingStuffAway (thesis §10.4) on the simulated Domo: the set-up shared by its tests and
// domo_putting_stuff_away. The chapter 8 and the surface graphs on one process (the body modules and the
// right arm's primitives shared), PuttingStuffAway declared on them with GraspTipPrior's length prior,
// both perception runners (PersonDetect, ShelfDetect) on the right eye outside the tick, and a TaskRequest
// holding the task's request ("Domo, put this on the shelf"). The simulated person answers the robot's
// cue: when AssistedGrasp reaches toward them while they hold the object, they hold it out (hand_over).
// With `place_side` left (the two-arm composition of Fig. 10-16): the chapter 8 graph on the right arm (nearest
// the person), the surface graph on the left (nearest the shelf) and SwitchHands from right to left with
// PostureMove on both arms, PalmServo on a PalmDetector's sightings, WatchHand and CompliantLower on the
// left, SwitchHands' tip from the right hand's GraspTipPrior. The simulator's truth is read only by the
// scoring helpers.
#include <functional>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/compliant_lower_module.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/palm_detector.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/skills/putting_stuff_away.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/skills/switch_hands.hpp"
#include "domo/skills/watch_hand.hpp"
#include "domo/slate/process.hpp"

namespace domo::examples {

/// The eyes at 15 Hz (`width` × `height`); the realistic calibration error unless `perfect_calibration`.
sim::SimParams puttingStuffAwaySimParams(int width = 160, int height = 120, bool perfect_calibration = false);

class PuttingStuffAwayRig {
 public:
  /// `object` names the scenario's object the person holds (its length is the skill's prior); `trace`
  /// sizes Slate's trace buffer (0: none). Throws std::invalid_argument without a shelf, a person or
  /// the object held by them.
  PuttingStuffAwayRig(const sim::Scenario& scenario, const sim::SimParams& sim_params,
                      skills::PuttingStuffAwayParams params = {}, const std::string& object = "bottle",
                      std::size_t trace = 0, body::Side place_side = body::Side::right,
                      const skills::SwitchHandsParams& switch_params = bottleSwitchParams());
  /// SwitchHands' parameters for a bottle held at its middle: the receiving palm 2 cm back from x̂_t (the
  /// default 10 cm, for tools held by the handle, puts it over the holding hand).
  static skills::SwitchHandsParams bottleSwitchParams();

  /// One 10 ms cycle: tick(), then perceive().
  void cycle() {
    tick();
    perceive();
  }
  /// The process's cycle (the Slate tick and the simulator's step).
  void tick() { process->runCycles(1); }
  /// Outside the tick: the perception runners, the person's answer to a cue, then `after_cycle`.
  void perceive();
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
  std::string owner(robot::Resource r) const { return bridge->ownerName(r); }
  /// The task finished (succeeded or failed) since `successes`/`failures` were read.
  bool finished(std::uint64_t successes = 0, std::uint64_t failures = 0) const {
    return skill->successes() > successes || skill->failures() > failures;
  }

  /// The person takes the object out of the robot's hand (a scenario event, between cycles).
  void takeAway();

  // --- scoring (the simulator's truth) ---
  /// The object's axis to the vertical, degrees.
  double tiltDeg() const;
  /// The object rests on the board where the shelf is now (its fiducials), within its depth and width.
  bool onTheBoard() const;
  /// The object touches the placing hand (inHand(side): that hand).
  bool inHand() const { return inHand(place->side); }
  bool inHand(body::Side side) const { return robot.objectInHand(object, side, 1); }

  sim::Scenario scenario;
  std::string object;
  sim::SimRobot robot;
  kinematics::BodyKit kit;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  std::unique_ptr<skills::BodyModules> body;
  std::unique_ptr<skills::ArmPrimitives> arm;    // the right arm's: it takes the item
  std::unique_ptr<skills::ArmPrimitives> left;   // two arms only
  const skills::ArmPrimitives* place = nullptr;  // the arm that tests the shelf and places (arm or left)
  skills::LatestValue<skills::PersonPercept> person_percepts;
  skills::LatestValue<skills::ShelfPercept> shelf_percepts;
  skills::CooperativeSkills c;
  skills::SurfaceSkills s;
  skills::PuttingStuffAway* skill = nullptr;
  // two arms only:
  skills::GraspTipPrior* take_tip = nullptr;
  skills::PostureMove* holder_move = nullptr;
  skills::PostureMove* receiver_move = nullptr;
  skills::PalmServo* palm = nullptr;
  skills::WatchHand* watch = nullptr;
  skills::CompliantLowerModule* lower = nullptr;
  skills::SwitchHands* sw = nullptr;
  skills::LatestValue<skills::TipSighting> palm_sightings;
  std::unique_ptr<skills::PalmDetector> palm_detector;
  std::unique_ptr<skills::PalmPerceptionRunner> palm_runner;
  skills::TaskRequest* request = nullptr;
  bool person_answers = true;  // the person holds the object out when cued (false: they do not)
  // How they hold it out (their habit): the orientation error's σ, the press; type, object, hand and side
  // are set by the rig.
  sim::PersonAction presentation;
  int hand_overs = 0;  // hand_over actions the person started
  skills::ShelfDetector shelf_detector;
  std::unique_ptr<skills::ShelfPerceptionRunner> shelf_runner;
  std::unique_ptr<skills::PersonDetector> person_detector;
  std::unique_ptr<skills::PerceptionRunner> person_runner;
  std::function<void()> after_cycle;  // called after every cycle (outside the tick)
};

}  // namespace domo::examples
