// PersonTouch (thesis §5.3.1, Fig. 5-3) on the KinematicRobot test double with scripted perception.
// A person stands in front of the robot from 2 s to 3 s and hides before the hand reaches them —
// PersonTouch loses its readiness, relinquishes the arm to ArmRest, and the raised PersonSeek scans
// the room again — then comes back at 5 s and touches the offered hand: contact, retract, success.
// Prints the skill's stages and the ownership of the arm and head as they change, then the JSON-lines
// trace and the final state of the process.
//
//   domo_person_touch [seconds=12]
#include <cstdio>
#include <iostream>
#include <string>

#include "domo/core/clock.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/person_touch_demo.hpp"
#include "support/cli.hpp"

int main(int argc, char** argv) {
  using namespace domo;
  double seconds = 12.0;
  CLI::App app{"PersonTouch (thesis §5.3.1) on the KinematicRobot test double with scripted perception.",
               "domo_person_touch"};
  app.add_option("seconds", seconds, "simulated seconds")->check(examples::positive())->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  SteppedClock clock;
  robot::KinematicRobot kinematic;  // a test double: commands tracked perfectly, sensors scripted
  clock.attach(kinematic);          // each 10 ms quantum advances the robot
  slate::ProcessParams params;
  params.name = "person_touch";
  params.trace_capacity = 1 << 16;
  slate::Process process(clock, params);
  robot::RobotBridge bridge(process, kinematic);
  const robot::demo::PersonScript person;  // visits 2-3 s (hides) and from 5 s (touches)
  kinematic.setTorqueScript(robot::demo::TouchTorque(person, robot::demo::PersonTouchParams{}));
  auto demo = robot::demo::PersonTouchDemo::declare(process, bridge, person);
  std::cout << process.wiring() << "\n";

  std::string last;
  const auto cycles = static_cast<long>(seconds * 100);
  for (long k = 0; k < cycles; ++k) {
    process.runCycles(1);
    const std::string now = std::string(slate::toString(demo.person_touch.stage())) +
                            "  arm: " + process.moduleName(bridge.owner(robot::Resource::right_arm)) +
                            "  head: " + process.moduleName(bridge.owner(robot::Resource::head)) +
                            (demo.face.value().present ? "  (person seen)" : "");
    if (now != last) {
      std::printf("%6.2f s  %s\n", process.now(), now.c_str());
      last = now;
    }
  }
  std::cout << "\nsuccesses " << demo.person_touch.successes() << ", failures " << demo.person_touch.failures()
            << ", readiness lost " << demo.person_touch.regressions() << "\n\ntrace (JSON lines):\n";
  process.drainTrace(std::cout);
  std::cout << "\n" << process.dump();
  return 0;
}
