#pragma once
// The box fixture of the bimanual set-ups (BimanualRig, ChoresRig), in place of the person's hands: once
// BimanualFixture has waited for the box (Detect) for 0.5 s, the box is put between the palms of the cue
// posture — its y side across them, upright — pressed `press` into the right palm, its centre `below` the
// palm points, and held there (SimRobot::setObjectPose every cycle) until BimanualServo reports holding for
// `release_after`; then the box is free and only the palms hold it. A fixture: it uses the simulator's
// truth (the palm poses) to put the box there; the skills never see it.
#include <string>

#include "domo/sim/sim_robot.hpp"
#include "domo/skills/bimanual_fixture.hpp"
#include "domo/skills/bimanual_servo_module.hpp"

namespace domo::examples {

struct BoxFixtureParams {
  std::string box = "box";     // the scenario's object
  double release_after = 0.3;  // s of holding before the fixture lets go of the box
  double press = 0.01;         // m the box is put into the right palm (the person's push, felt by ContactDetect)
  // m the box's centre is put below the palm points: its bottom then reaches below the hands, so that it
  // meets the table before they do (BimanualPlace)
  double below = 0.05;
};

/// The box fixture's state: between the palms of the cue posture, held there until the servo holds it.
struct BoxFixture {
  enum class State { waiting, holding, released };
  State state = State::waiting;
  bool enabled = true;  // false: the fixture does not give the box (again)
  Iso3 pose = Iso3::Identity();
  double held_at = -1.0;
  double released_at = -1.0;

  /// One step after a process cycle at process time `t`.
  void step(sim::SimRobot& robot, const skills::BimanualFixture& fixture, const skills::BimanualServoModule& servo,
            const BoxFixtureParams& params, double t);
};

}  // namespace domo::examples
