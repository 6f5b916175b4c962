#pragma once
// The body's read-only kinematic kits, built once and shared by const& (as Pinocchio's algorithms
// share one const Model&): per arm the fixed-size arm model (§4.3), the swivel-angle IK (§4.3.3)
// and the canonical postures (§4.3.3), and for the body one self-collision model (FCL).
//
//   const body::RobotModel model = body::RobotModel::loadDefault();
//   const kinematics::BodyKit kit(model);            // outlives every module that uses it
//   const kinematics::ArmKit& right = kit.arm(body::Side::right);
//
// Modules, controllers and detectors keep references into the kit; none owns a copy of the arm.
// Nothing in a kit changes after construction.
#include <array>
#include <memory>

#include "domo/body/arm_model.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/body/self_collision.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"

namespace domo::kinematics {

class ArmKit {
 public:
  /// The arm's model, IK and the shipped canonical postures (throws on a bad model or postures file).
  ArmKit(const body::RobotModel& model, body::Side side, const body::SelfCollision& collision);
  ArmKit(const ArmKit&) = delete;
  ArmKit& operator=(const ArmKit&) = delete;

  body::Side side() const noexcept { return side_; }
  const body::RobotModel& model() const noexcept { return *model_; }
  const body::ArmModel& arm() const noexcept { return arm_; }
  const SwivelIK& ik() const noexcept { return ik_; }
  const CanonicalPostures& postures() const noexcept { return postures_; }
  const body::SelfCollision& collision() const noexcept { return *collision_; }

 private:
  const body::RobotModel* model_;
  body::Side side_;
  body::ArmModel arm_;
  SwivelIK ik_;  // refers to arm_
  CanonicalPostures postures_;
  const body::SelfCollision* collision_;
};

class BodyKit {
 public:
  /// Both arms' kits over `model` (which must outlive the kit).
  explicit BodyKit(const body::RobotModel& model);
  explicit BodyKit(const body::RobotModel&&) = delete;
  BodyKit(const BodyKit&) = delete;
  BodyKit& operator=(const BodyKit&) = delete;
  ~BodyKit();

  const body::RobotModel& model() const noexcept { return *model_; }
  const ArmKit& arm(body::Side side) const noexcept { return *arms_[static_cast<std::size_t>(side)]; }
  const body::SelfCollision& collision() const noexcept { return *collision_; }

 private:
  const body::RobotModel* model_;
  std::unique_ptr<body::SelfCollision> collision_;
  std::array<std::unique_ptr<ArmKit>, 2> arms_;
};

}  // namespace domo::kinematics
