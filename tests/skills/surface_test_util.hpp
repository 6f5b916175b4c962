#pragma once
// The shelf scene of the SurfaceTest / SurfacePlace tests (thesis §7.4-7.5): a shelf in front of the
// robot's right arm, within the heights the thesis tested (50 mm to −150 mm relative to the shoulder),
// a bottle on the table, day lighting and the cluttered walls.
#include <gtest/gtest.h>

#include "domo/kinematics/head_controller.hpp"
#include "domo/sim/sim_robot.hpp"
#include "support/surface_rig.hpp"

namespace domo::skills::test {

inline sim::Scenario shelfScenario(const Vec3& edge = Vec3(0.50, -0.22, 0.30), double yaw = 0.0) {
  return examples::shelfScene(edge, yaw);
}

/// The eyes at 15 Hz; the robot's camera calibration off by CalibrationError::realistic() (1° per head
/// joint, 5 mm / 1° per eye mount, 2 % focal length) unless `perfect_calibration`.
inline sim::SimParams shelfSimParams(int width = 160, int height = 120, bool perfect_calibration = false) {
  return examples::shelfSimParams(width, height, perfect_calibration);
}

/// Drives the head (HeadController, §4.5.2) toward `target_W` for `seconds`, the arms held at their posture.
inline void lookAt(sim::SimRobot& r, const Vec3& target_W, double seconds) {
  kinematics::HeadControllerParams hp;
  hp.reference_width = 320.0;
  kinematics::HeadController head(r.robotModel(), hp);
  auto c = r.commands();
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    c[j] = actuation::JointCommand{r.measurements()[j].angle, 0.8, 0.0, actuation::JointMode::angle};
  }
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    kinematics::HeadVec q;
    for (std::size_t k = 0; k < body::kHeadDof; ++k)
      q[static_cast<Eigen::Index>(k)] = r.measurements()[body::kHeadBegin + k].angle;
    const kinematics::GazeCommand g = head.step(q, target_W, 0.01);
    for (std::size_t k = 0; k < body::kHeadDof; ++k) {
      double a = g.ok() && g.commanded[k] ? g.angle[static_cast<Eigen::Index>(k)] : q[static_cast<Eigen::Index>(k)];
      if (k == 2 || k == 3 || k == body::kHeadDof - 1) a = 0.0;
      c[body::kHeadBegin + k] = actuation::JointCommand{a, 1.0, 0.0, actuation::JointMode::angle};
    }
    ASSERT_TRUE(r.setCommands(c).ok());
    r.run(0.01);
  }
}

}  // namespace domo::skills::test
