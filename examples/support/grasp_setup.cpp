#include "support/grasp_setup.hpp"

#include <cmath>
#include <sstream>

#include "domo/skills/hand_commands.hpp"

namespace domo::examples {

sim::SimParams physicsOnlyParams() {
  sim::SimParams p;
  p.render_eyes = false;
  return p;
}

sim::Scenario cylinderScenario(double diameter, const std::string& name) {
  std::ostringstream js;
  js << R"({"table": {"enabled": false}, "shelf": {"enabled": false}, "background": {"clutter": false},)"
     << R"("objects": [{"name": "cylinder", "kind": "bottle", "diameter": )" << diameter
     << R"(, "length": 0.2, "mass": 0.2, "position": [0.5, -0.3, 0.3]}]})";
  return sim::parseScenario(js.str(), name);
}

actuation::JointArray<double> randomHandOverPosture(Rng& rng) {
  actuation::JointArray<double> q{};
  q[0] = 0.9 + rng.uniform(-0.2, 0.2);
  q[1] = 0.15 + rng.uniform(-0.1, 0.15);
  q[2] = rng.uniform(-0.3, 0.3);
  q[3] = 0.9 + rng.uniform(-0.2, 0.2);
  q[4] = rng.uniform(-0.5, 0.5);
  q[5] = rng.uniform(-0.3, 0.3);
  return q;
}

Iso3 acrossPalm(const sim::SimRobot& robot, body::Side side, double radius, const Mat3& tilt, double shift) {
  const Iso3 palm = robot.bodyPose(std::string(body::sideName(side)) + "_palm");
  const Mat3 axis_to_palm_x = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX()).toRotationMatrix();
  Iso3 T = Iso3::Identity();
  T.linear() = palm.rotation() * tilt * axis_to_palm_x;
  T.translation() = robot.graspPoint(side, radius) + palm.rotation() * Vec3(shift, 0.0, 0.0);
  return T;
}

CylinderGrasp::CylinderGrasp(double d, const std::string& scenario_name, Rng& rng)
    : diameter(d), robot(cylinderScenario(d, scenario_name), physicsOnlyParams()) {
  const actuation::JointArray<double> q = randomHandOverPosture(rng);
  robot.setPosture(q);
  for (std::size_t j = 0; j < body::kJointCount; ++j) command[j] = {q[j], 0.8, 0.0, actuation::JointMode::angle};
  const robot::HandCommand grasp = skills::powerGraspCommand();
  for (std::size_t k = 0; k < body::kHandDof; ++k) command[body::handBegin(body::Side::right) + k] = grasp.joints[k];
}

void CylinderGrasp::hold(const Mat3& tilt, double shift) {
  robot.setObjectPose("cylinder", acrossPalm(robot, body::Side::right, 0.5 * diameter, tilt, shift));
  robot.fixObjectToPalm("cylinder", body::Side::right, true);
}

void CylinderGrasp::release() { robot.fixObjectToPalm("cylinder", body::Side::right, false); }

void CylinderGrasp::step() {
  robot.setCommands(command);
  robot.run(0.01);
}

void CylinderGrasp::run(double seconds) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds * 100)); ++i) step();
}

}  // namespace domo::examples
