#include "domo/sim/calibration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/core/random.hpp"

namespace domo::sim {

void validate(const CalibrationError& e) {
  auto check = [](double v, const char* field, double max, const char* range) {
    if (!std::isfinite(v) || !(v >= 0.0) || !(v <= max)) {
      throw std::invalid_argument(std::string("SimParams: calibration.") + field + ": must be finite and in " + range +
                                  " (got " + std::to_string(v) + ")");
    }
  };
  check(e.head_joint_offset, "head_joint_offset", 0.5, "[0, 0.5] rad");
  check(e.mount_translation, "mount_translation", 0.1, "[0, 0.1] m");
  check(e.mount_rotation, "mount_rotation", M_PI, "[0, pi] rad");
  check(e.focal_error, "focal_error", 0.4999, "[0, 0.5)");
}

CalibrationDraw drawCalibration(const CalibrationError& e, const body::RobotModel& model) {
  validate(e);
  CalibrationDraw d;
  Rng rng(e.seed);
  std::array<bool, body::kJointCount> on_chain{};
  for (std::string_view name : {body::kHeadRightCameraChain, body::kHeadLeftCameraChain}) {
    for (int j : model.chain(name).actuated) on_chain[static_cast<std::size_t>(j)] = true;
  }
  // Draw every sign whether used or not, so the draw of one joint does not depend on the model.
  for (std::size_t j = 0; j < body::kJointCount; ++j) {
    const double sign = rng.bernoulli(0.5) ? 1.0 : -1.0;
    d.joint_offset[j] = on_chain[j] ? sign * e.head_joint_offset : 0.0;
  }
  for (std::size_t eye = 0; eye < 2; ++eye) {
    const Vec3 direction = rng.unitVector();
    const Vec3 axis = rng.unitVector();
    const double sign = rng.bernoulli(0.5) ? 1.0 : -1.0;
    Iso3 T = Iso3::Identity();
    T.linear() = Eigen::AngleAxisd(e.mount_rotation, axis).toRotationMatrix();
    T.translation() = e.mount_translation * direction;
    d.T_Cn_C[eye] = T;
    d.focal_scale[eye] = 1.0 + sign * e.focal_error;
  }
  return d;
}

}  // namespace domo::sim
