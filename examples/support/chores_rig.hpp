#pragma once
// HelpWithChores (thesis §10.5, Fig. 10-21) on the simulated Domo: the set-up shared by domo_test_chores_sim
// and the HelpWithChores program. The scenario is data/sim/scenarios/help_with_chores.json (a table both
// palms reach, a shelf with fiducials to the left, the bottle in the person's hand, the box on the table),
// with or without its scripted person (ChoresSetup::person_script; without it the caller enqueues what the
// person does). The person's voice reaches the robot's microphone (SimParams::speech_audio, espeak-ng) and
// VocalRequest decodes it (pocketsphinx); with skills.vocal.listen off, the rig hands the person's text
// channel to VocalRequest instead (a recogniser's output). The eyes' perception — PersonDetector and
// ShelfDetector on the rendered right-eye frames — runs outside the tick, after every cycle, as in the other
// rigs; one process holds skills::ChoresSkills.
//
// Fixture (BoxFixture, support/box_fixture.hpp), in place of the person's hands for the box only: the person
// cannot hand a box over, so once BimanualFixture waits for it the box is put between the palms and held
// there until BimanualServo holds it. The simulator's truth is used by the fixture and for scoring; the
// skills never see it.
#include <functional>
#include <memory>
#include <string>

#include "domo/robot/robot_bridge.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/chores_skills.hpp"
#include "domo/skills/perception_runner.hpp"
#include "domo/skills/person_detector.hpp"
#include "domo/skills/shelf_detect.hpp"
#include "domo/slate/process.hpp"
#include "support/box_fixture.hpp"

namespace domo::examples {

struct ChoresSetup {
  std::string scenario = "sim/scenarios/help_with_chores.json";  // under data/ (or an absolute path)
  std::int64_t seed = -1;          // the scenario's seed replaced (< 0: the scenario's own)
  std::size_t trace_capacity = 0;  // Slate's trace events buffered between drains (0: no trace)
  bool person_script = false;      // keep the scenario's person script (false: the caller enqueues actions)
  int image_width = 160;           // the eyes (160 × 120: PersonDetect's resolution, §8.1.2), 15 Hz
  bool realistic_calibration = true;
  bool render_eyes = true;              // false: no frames, no perception (e.g. a test that feeds the percepts)
  skills::ChoresSkillsParams skills{};  // skills.vocal.listen: the microphone; false: the text channel
  BoxFixtureParams box{};
  bool box_fixture = true;  // put the box between the palms when BimanualFixture waits for it
};

class ChoresRig {
 public:
  explicit ChoresRig(const ChoresSetup& setup = {});
  ChoresRig(const ChoresRig&) = delete;
  ChoresRig& operator=(const ChoresRig&) = delete;
  ~ChoresRig();

  /// One 10 ms cycle, then outside the tick: the perception runners, the text channel (without listen),
  /// the box fixture, `after_cycle` if set.
  void cycle();
  /// What cycle() does after the process cycle (for a caller that runs the cycle itself, e.g. to count
  /// the tick's allocations).
  void outsideTick();
  /// Cycles until `done()` or `seconds`; true if done.
  template <class Done>
  bool runUntil(double seconds, Done done) {
    for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
      cycle();
      if (done()) return true;
    }
    return false;
  }
  void run(double seconds) {
    runUntil(seconds, [] { return false; });
  }

  /// The person's next behaviour (queued after the running ones).
  void enqueue(const sim::PersonAction& action);
  /// The person says `text` (after what they are doing now), e.g. "domo take".
  void say(const std::string& text);

  /// The module driving a resource ("none").
  std::string owner(robot::Resource r) const;
  /// Scoring (the simulator's truth): the object in the robot's hand on `side`; in the person's hand.
  bool inRobotHand(const std::string& object, body::Side side = body::Side::right) const;
  bool withThePerson(const std::string& object);
  Vec3 objectW(const std::string& object) const;

  const skills::ChoresSkills& skills() const { return *chores; }

  std::function<void()> after_cycle;  // called after every cycle (outside the tick)
  ChoresSetup setup;
  BoxFixture box_fixture;
  sim::SimRobot robot;
  kinematics::BodyKit kit;
  SteppedClock clock;
  std::unique_ptr<slate::Process> process;
  std::unique_ptr<robot::RobotBridge> bridge;
  skills::LatestValue<skills::PersonPercept> persons;
  skills::LatestValue<skills::ShelfPercept> shelves;
  std::unique_ptr<skills::ChoresSkills> chores;
  std::unique_ptr<skills::PersonDetector> person_detector;
  std::unique_ptr<skills::PerceptionRunner> person_runner;
  skills::ShelfDetector shelf_detector;
  std::unique_ptr<skills::ShelfPerceptionRunner> shelf_runner;
};

}  // namespace domo::examples
