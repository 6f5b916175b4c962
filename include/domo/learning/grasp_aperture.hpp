#pragma once
// GraspAperture (thesis §7.3, Fig. 7-5): the diameter of a grasped cylinder predicted from the
// hand's four joint angles, g_a(Θ), learned by support vector regression with a Gaussian RBF
// kernel instead of a kinematic model of the compliant fingers ("it would be difficult to measure
// the grasp aperture kinematically without modeling the complex effects of the compliance").
// Trained on power grasps of five cylinders of known diameter between 25 and 75 mm, each pushed
// about within the grasp while the force-controlled fingers keep contact (examples/
// train_grasp_aperture.cpp, on the simulated hand; the model is data/learning/grasp_aperture.json).
// estimate() is noexcept and allocation-free.
#include <string>

#include "domo/core/status.hpp"
#include "domo/core/types.hpp"
#include "domo/learning/support_vector_regressor.hpp"

namespace domo::learning {

/// The hand's four joints in joints.hpp order: finger0 (thumb), finger1, finger2, spread (rad).
using HandVec = Eigen::Matrix<double, 4, 1>;

class GraspAperture {
 public:
  /// g_a must take the four hand joints; throws std::invalid_argument otherwise.
  explicit GraspAperture(SupportVectorRegressor g_a);
  /// The shipped model, data/learning/grasp_aperture.json (ModelError if missing or bad).
  static GraspAperture loadDefault();
  static std::string defaultFile() { return "learning/grasp_aperture.json"; }

  /// g_a(Θ), the grasped cylinder's diameter in metres. ok, or invalid_input for non-finite angles.
  Status estimate(const HandVec& hand, double& diameter) const noexcept;

  const SupportVectorRegressor& model() const noexcept { return g_a_; }

 private:
  SupportVectorRegressor g_a_;
};

}  // namespace domo::learning
