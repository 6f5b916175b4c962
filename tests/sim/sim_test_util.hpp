#pragma once
// Helpers shared by the simulated-robot tests: physics-only parameters, holding commands, the
// 10 ms command loop of the sensorimotor layer and the right arm's reach posture.
#include <gtest/gtest.h>

#include <cmath>

#include "domo/sim/sim_robot.hpp"

namespace domo::sim::test {

inline SimParams physicsOnly() {
  SimParams p;
  p.render_eyes = false;
  return p;
}

/// Angle-mode commands holding every joint at `q` with stiffness kps.
inline actuation::JointArray<actuation::JointCommand> hold(const actuation::JointArray<double>& q, double kps) {
  actuation::JointArray<actuation::JointCommand> c{};
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    c[j] = actuation::JointCommand{q[j], kps, 0.0, actuation::JointMode::angle};
  }
  return c;
}

/// Runs `seconds` re-sending the commands every 10 ms (as the sensorimotor layer does).
inline void runWith(SimRobot& r, const actuation::JointArray<actuation::JointCommand>& c, double seconds) {
  const int quanta = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < quanta; ++i) {
    ASSERT_TRUE(r.setCommands(c).ok());
    r.run(0.01);
  }
}

/// The right arm reaching forward (shoulder pitch 0.9, roll 0.1, elbow 0.9 rad).
inline actuation::JointArray<double> reachPosture() {
  actuation::JointArray<double> q{};
  q[body::index(body::Joint::right_shoulder_pitch)] = 0.9;
  q[body::index(body::Joint::right_shoulder_roll)] = 0.1;
  q[body::index(body::Joint::right_elbow_pitch)] = 0.9;
  return q;
}

}  // namespace domo::sim::test
