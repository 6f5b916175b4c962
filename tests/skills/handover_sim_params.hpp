#pragma once
// The simulated Domo of the hand-over tests (SimSkills.*, FaultsSim.*): 160×120 eyes at 15 Hz
// (resolution and rate do not matter there) with the realistic calibration error (docs/sim.md,
// "Camera poses and calibration error"), and PersonDetector with the body model's SES origin.
#include "domo/sim/sim_robot.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/skills/person_detector.hpp"

namespace domo::skills::test {

inline sim::SimParams handoverSimParams() {
  sim::SimParams p;
  p.image_width = 160;
  p.image_height = 120;
  p.camera_rate_hz = 15.0;
  p.calibration = sim::CalibrationError::realistic();
  return p;
}

inline PersonDetectorParams handoverDetectorParams(const body::RobotModel& model) {
  PersonDetectorParams p;
  p.ses_origin_W = egoSphereOrigin(model);
  return p;
}

}  // namespace domo::skills::test
