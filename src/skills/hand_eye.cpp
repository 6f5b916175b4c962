// HandEye: T_C_H from the body model at measured joint angles (hand_eye.hpp).
#include "domo/skills/hand_eye.hpp"

#include <string>

namespace domo::skills {

HandEye::HandEye(const body::RobotModel& model, body::Side hand, robot::Eye eye)
    : model_(model),
      data_(model),
      q_(VecX::Zero(static_cast<Eigen::Index>(body::kJointCount))),
      hand_(hand),
      eye_(eye) {
  camera_link_ = model.linkIndex(eye == robot::Eye::right ? "right_camera" : "left_camera");
  hand_link_ = model.linkIndex(std::string(body::sideName(hand)) + "_hand");
  update(robot::JointVector::Zero());
}

void HandEye::update(const robot::JointVector& q) noexcept {
  q_ = q;
  body::forwardKinematics(model_, data_, q_);  // q_ has 29 entries: never throws
  T_W_C_ = body::linkPose(data_, camera_link_);
  T_W_H_ = body::linkPose(data_, hand_link_);
  T_C_H_ = T_W_C_.inverse(Eigen::Isometry) * T_W_H_;
}

}  // namespace domo::skills
