// Uses libdomo through find_package(domo): prints the force-moment transform of a wrench, then
// loads the installed data/domo.urdf (found by the library itself, domo::dataDirectory()) and
// computes the right hand's pose and gravity torques.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "domo/body/arm_model.hpp"
#include "domo/body/joints.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/core/se3.hpp"

namespace {

int run() {
  domo::Vec6 wrench;
  wrench << 10, 0, 0, 0, 0, 0;  // 10 N along x at 0.5 m along y
  const domo::Vec6 about_origin = domo::forceMomentTransform(domo::Mat3::Identity(), domo::Vec3(0, 0.5, 0)) * wrench;
  std::printf("moment z = %.3f N m (expected -5)\n", about_origin[5]);
  std::printf("Domo has %zu joints; joint 3 is %s\n", domo::body::kJointCount,
              std::string(domo::body::kJointNames[3]).c_str());
  if (about_origin[5] != -5.0) return 1;

  std::printf("data directory: %s\n", domo::dataDirectory().c_str());
  const std::string urdf = domo::dataPath("domo.urdf");
  const domo::body::RobotModel model = domo::body::RobotModel::loadDefault();
  const domo::body::ArmModel arm(model, domo::body::Side::right);
  domo::body::ArmModel::ArmVec q = domo::body::ArmModel::ArmVec::Zero();
  q[3] = M_PI / 2;  // elbow flexed: forearm forward
  const domo::Iso3 T_W_H = arm.handPose(q);
  const domo::body::ArmModel::ArmVec G = arm.gravityTorques(q);
  std::printf("%s: %zu links; right hand at (%.3f, %.3f, %.3f) m, elbow gravity torque %.3f N m\n", urdf.c_str(),
              model.links().size(), T_W_H.translation().x(), T_W_H.translation().y(), T_W_H.translation().z(), G[3]);
  // the forearm points forward by l2 = arm.forearmLength() from the elbow
  return std::abs(T_W_H.translation().x() - arm.forearmLength()) < 1e-9 && G[3] > 0.0 ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "domo_consumer: %s\n", e.what());
    return 2;
  }
}
