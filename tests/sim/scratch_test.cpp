#include <fstream>
#include <gtest/gtest.h>
#include "domo/sim/sim_robot.hpp"
using namespace domo;
using namespace domo::sim;
TEST(Scratch, Xml) {
  SimParams p; p.render_eyes = false;
  SimRobot r2(loadScenario("/work/main/data/sim/scenarios/handover.json"), p);
  std::ofstream("/tmp/domo_scene_full.xml") << r2.mjcf();
}
