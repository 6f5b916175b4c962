#pragma once
// The calibration error of a simulated Domo drawn from SimParams::calibration (docs/sim.md,
// "Camera poses and calibration error"): the head encoders' offsets, where each eye camera really
// sits on its link and its real focal length. The simulator applies it (the measured head angles,
// the rendered cameras); the robot's body model does not know it. Truth: for scoring and tests.
#include <array>

#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/types.hpp"
#include "domo/sim/sim_params.hpp"

namespace domo::sim {

struct CalibrationDraw {
  /// [rad] reported − true angle per joint (joints.hpp order); nonzero only on the head joints that
  /// move a camera (the union of the two head camera chains).
  std::array<double, body::kJointCount> joint_offset{};
  /// The true eye camera {C} in the nominal {C} of the URDF mount (right = 0, left = 1).
  std::array<Iso3, 2> T_Cn_C{{Iso3::Identity(), Iso3::Identity()}};
  /// True focal length / nominal focal length per eye.
  std::array<double, 2> focal_scale{{1.0, 1.0}};
};

/// Throws std::invalid_argument naming the field ("SimParams: calibration.<field>: ...") unless
/// every magnitude is finite and non-negative, mount_rotation ≤ π and focal_error < 0.5.
void validate(const CalibrationError& e);

/// Draws the signs, directions and axes from e.seed (deterministic: the same e gives the same draw)
/// and scales them by the magnitudes of e; `model` names the head joints on the camera chains.
/// Validates e first.
CalibrationDraw drawCalibration(const CalibrationError& e, const body::RobotModel& model);

}  // namespace domo::sim
