// Prints the declared wiring of a skill graph — every module's threads, FSAs, wires, fixed
// priorities and raises (Slate's declarations, docs/architecture.md) — as text, as a Graphviz dot
// graph or as the Markdown priority table of docs/skills.md. The graph is declared on a kinematic
// robot (no simulation), exactly as the skill programs declare it.
//
//   domo_wiring --graph chapter8 --format dot > chapter8.dot && dot -Tpng chapter8.dot -o chapter8.png
//   domo_wiring --graph chapter8 --format table
//   domo_wiring --graph chores --format table          # HelpWithChores (§10.5), with the speech layer
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "domo/body/robot_model.hpp"
#include "domo/core/clock.hpp"
#include "domo/kinematics/arm_kit.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/cooperative_skills.hpp"
#ifdef DOMO_HAVE_SPEECH
#include "domo/skills/chores_skills.hpp"
#endif
#include "domo/skills/putting_stuff_away.hpp"
#include "domo/skills/surface_skills.hpp"
#include "domo/slate/process.hpp"

int main(int argc, char** argv) {
  using namespace domo;
  CLI::App app{"Print the declared Slate wiring of a skill graph"};
  std::string graph = "chapter8";
  std::string format = "text";
  std::string out;
  bool wires = true;
  app.add_option("--graph", graph,
                 "the skill graph: chapter8 (Fig. 8-8), surface (Fig. 7-6, 7-9), putting_stuff_away (both, and "
                 "Fig. 10-16) or chores (Fig. 10-21, HelpWithChores)")
      ->check(CLI::IsMember({"chapter8", "surface", "putting_stuff_away", "chores"}))
      ->capture_default_str();
  app.add_option("--format", format, "text, dot or table")
      ->check(CLI::IsMember({"text", "dot", "table"}))
      ->capture_default_str();
  app.add_flag("!--no-wires", wires, "dot: leave the single-writer wires out");
  app.add_option("--out", out, "write to this file instead of standard output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  const body::RobotModel model = body::RobotModel::loadDefault();
  const kinematics::BodyKit kit(model);
  robot::KinematicRobot robot;
  SteppedClock clock;
  slate::ProcessParams pp;
  pp.name = graph;
  slate::Process process(clock, pp);
  robot::RobotBridge bridge(process, robot);
  skills::LatestValue<skills::PersonPercept> persons;
  skills::LatestValue<skills::ShelfPercept> shelves;
  if (graph == "chapter8") {
    const skills::CooperativeSkills s = skills::CooperativeSkills::declare(process, bridge, kit, persons);
    process.add<skills::TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
    process.add<skills::TaskRequest>("GiveRequest", *s.task, *s.assisted_give);
  } else if (graph == "chores") {
#ifdef DOMO_HAVE_SPEECH
    skills::ChoresSkillsParams cp;
    cp.vocal.listen = false;  // the declarations only: no recogniser loaded
    skills::ChoresSkills::declare(process, bridge, kit, robot, persons, shelves, cp);
#else
    std::fprintf(stderr, "domo_wiring: --graph chores needs the speech layer (DOMO_WITH_SPEECH)\n");
    return 1;
#endif
  } else if (graph == "putting_stuff_away") {
    // The chapter 8 and the surface graphs on one arm's primitives, PuttingStuffAway layered on them.
    const skills::BodyModules body = skills::BodyModules::declare(process, bridge, kit);
    const skills::ArmPrimitives arm = skills::ArmPrimitives::declare(process, body, body::Side::right);
    const skills::CooperativeSkills c = skills::CooperativeSkills::declare(process, body, arm, persons);
    const skills::SurfaceSkills s = skills::SurfaceSkills::declare(process, body, arm, shelves);
    const skills::PuttingStuffAway& put = skills::PuttingStuffAway::declare(process, arm, c, s);
    process.add<skills::TaskRequest>("ShelfRequest", arm.task, put);
  } else {
    const skills::SurfaceSkills s = skills::SurfaceSkills::declare(process, bridge, kit, shelves);
    process.add<skills::TaskRequest>("TestRequest", *s.task, *s.surface_test);
    process.add<skills::TaskRequest>("PlaceRequest", *s.task, *s.surface_place);
  }
  process.start();  // validates the declarations

  const std::string text = format == "dot"     ? process.wiringDot(wires)
                           : format == "table" ? process.priorityTable()
                                               : process.wiring();
  if (out.empty()) {
    std::cout << text;
    return 0;
  }
  std::ofstream f(out);
  f << text;
  if (!f) {
    std::fprintf(stderr, "domo_wiring: cannot write %s\n", out.c_str());
    return 1;
  }
  return 0;
}
