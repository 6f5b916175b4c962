#pragma once
// A point of the Sensory EgoSphere frame {S} (thesis §6.3, Fig. 6-5): x_S = [θ, φ, r].
#include <cmath>

namespace domo::attention {

struct SesPoint {
  double theta = 0.0;  // θ: yaw in the transverse plane, rad (+ to the robot's left)
  double phi = 0.0;    // φ: pitch in the sagittal plane, rad (+ up)
  double r = 0.0;      // radius from the eye midpoint, m

  bool finite() const noexcept { return std::isfinite(theta) && std::isfinite(phi) && std::isfinite(r); }
};

}  // namespace domo::attention
