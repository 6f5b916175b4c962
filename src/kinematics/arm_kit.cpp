// The shared kinematic kits (arm_kit.hpp).
#include "domo/kinematics/arm_kit.hpp"

namespace domo::kinematics {

ArmKit::ArmKit(const body::RobotModel& model, body::Side side, const body::SelfCollision& collision)
    : model_(&model),
      side_(side),
      arm_(model, side),
      ik_(arm_),
      postures_(CanonicalPostures::loadDefault(ik_, model)),
      collision_(&collision) {}

BodyKit::BodyKit(const body::RobotModel& model)
    : model_(&model), collision_(std::make_unique<body::SelfCollision>(model)) {
  arms_[static_cast<std::size_t>(body::Side::right)] = std::make_unique<ArmKit>(model, body::Side::right, *collision_);
  arms_[static_cast<std::size_t>(body::Side::left)] = std::make_unique<ArmKit>(model, body::Side::left, *collision_);
}

BodyKit::~BodyKit() = default;

}  // namespace domo::kinematics
