#pragma once
// HandEye: the hand-to-eye transform T_C_H of the body model at a set of measured joint angles (thesis
// §9.1.3: "T_c ... the hand-to-eye transform" through the kinematic chain), and the projection of a
// point fixed in the hand frame {H} into an eye image. The tool-use modules and their perception front
// end compute every configuration c_i with it, from the joint angles a camera frame carries
// (CameraFrame::joint_angles) or from the robot's current measurement — never from the simulator.
// Allocation-free after construction.
#include <optional>

#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/robot/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

class HandEye {
 public:
  /// The model must outlive this object.
  HandEye(const body::RobotModel& model, body::Side hand, robot::Eye eye = robot::Eye::right);
  explicit HandEye(const body::RobotModel&& model, body::Side, robot::Eye = robot::Eye::right) = delete;

  /// Forward kinematics at the 29 joint angles q; then T_W_C(), T_W_H(), T_C_H() hold that posture.
  void update(const robot::JointVector& q) noexcept;

  const Iso3& T_W_C() const noexcept { return T_W_C_; }
  const Iso3& T_W_H() const noexcept { return T_W_H_; }
  /// {H} in {C}: T_C_H = T_W_C⁻¹ T_W_H.
  const Iso3& T_C_H() const noexcept { return T_C_H_; }
  body::Side hand() const noexcept { return hand_; }
  robot::Eye eye() const noexcept { return eye_; }

 private:
  const body::RobotModel& model_;
  body::RobotData data_;
  VecX q_;
  int camera_link_ = -1;
  int hand_link_ = -1;
  body::Side hand_;
  robot::Eye eye_;
  Iso3 T_W_C_ = Iso3::Identity();
  Iso3 T_W_H_ = Iso3::Identity();
  Iso3 T_C_H_ = Iso3::Identity();
};

}  // namespace domo::skills
