// Eye camera poses from the forward kinematics of measured joints (pixel_target.hpp).
#include "domo/skills/pixel_target.hpp"

namespace domo::skills {

EyePoses::EyePoses(const body::RobotModel& model)
    : model_(&model),
      data_(model),
      right_(model.chain(body::kHeadRightCameraChain).tip_link),
      left_(model.chain(body::kHeadLeftCameraChain).tip_link) {}

Iso3 EyePoses::pose(const robot::JointVector& angles, robot::Eye eye) noexcept {
  body::forwardKinematics(*model_, data_, angles);  // 29 entries: never throws
  return body::linkPose(data_, eye == robot::Eye::right ? right_ : left_);
}

}  // namespace domo::skills
