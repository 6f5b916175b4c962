// Uses libdomo through find_package(domo): prints the force-moment transform of a wrench.
#include <cstdio>

#include "domo/body/joints.hpp"
#include "domo/core/se3.hpp"

int main() {
  domo::Vec6 wrench;
  wrench << 10, 0, 0, 0, 0, 0;  // 10 N along x at 0.5 m along y
  const domo::Vec6 about_origin = domo::forceMomentTransform(domo::Mat3::Identity(), domo::Vec3(0, 0.5, 0)) * wrench;
  std::printf("moment z = %.3f N m (expected -5)\n", about_origin[5]);
  std::printf("Domo has %zu joints; joint 3 is %s\n", domo::body::kJointCount,
              std::string(domo::body::kJointNames[3]).c_str());
  return about_origin[5] == -5.0 ? 0 : 1;
}
