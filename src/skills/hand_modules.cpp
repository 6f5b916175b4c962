// PowerGrasp and GraspRelease (thesis Appendix A 21, 14).
#include "domo/skills/hand_modules.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace domo::skills {

PowerGrasp::PowerGrasp(slate::Process& p, robot::RobotBridge& bridge, body::Side side, slate::Wire<GraspPercept>& grasp,
                       const PowerGraspModuleParams& params)
    : MotorModule(p, "PowerGrasp", bridge, side), params_(params), grasp_(reads(grasp)) {
  if (!(params_.grasp.stiffness >= 0.0 && params_.grasp.stiffness <= 1.0)) {
    throw std::invalid_argument("PowerGraspModuleParams.grasp.stiffness: must be in [0, 1]");
  }
  if (!(params_.hold_boost >= 0.0)) throw std::invalid_argument("PowerGraspModuleParams.hold_boost: must be >= 0");
  if (!(params_.hold_grace >= 0.0)) throw std::invalid_argument("PowerGraspModuleParams.hold_grace: must be >= 0");
  hand_ = bridge.claimHand(*this, side, params_.fixed_priority);
  if (params_.hold_boost > 0.0) {
    hold_ = raises(bridge.arbitrator(robot::hand(side)), *this, params_.hold_boost, "hold a grasped object");
  }
  addThread("grasp", params_.period_ms, [this] { update(); });
}

void PowerGrasp::update() noexcept {
  const double t = now();
  slate::Arbitrator& arb = bridge_.arbitrator(robot::hand(side_));
  const bool owns_hand = owns(arb);
  if (takes(owns_hand)) still_since_ = -1.0;
  // The grasp reflex: a held object stays held after the skill that formed the grasp finished.
  if (grasp_->grasped) grasped_at_ = t;
  if (grasped_at_ >= 0.0 && t - grasped_at_ <= params_.hold_grace) hold_.raise();  // empty handle (boost 0): nothing
  hand_.write(powerGraspCommand(params_.grasp));  // always a request at the low fixed priority
  if (owns_hand) {
    const auto b = static_cast<Eigen::Index>(body::handBegin(side_));
    const auto& v = bridge_.state().velocity;
    const double net = std::abs(v[b] + v[b + 1] + v[b + 2]);
    if (net < params_.still_speed) {
      if (still_since_ < 0.0) still_since_ = t;
    } else {
      still_since_ = -1.0;
    }
    setPhase(still_since_ >= 0.0 && t - still_since_ >= params_.still_time ? MotorPhase::arrived : MotorPhase::moving,
             t);
  } else {
    setPhase(MotorPhase::idle, t);
  }
  publish();
}

GraspRelease::GraspRelease(slate::Process& p, robot::RobotBridge& bridge, body::Side side,
                           const GraspReleaseModuleParams& params)
    : MotorModule(p, "GraspRelease", bridge, side), params_(params) {
  hand_ = bridge.claimHand(*this, side, params_.fixed_priority);
  addThread("release", params_.period_ms, [this] { update(); });
}

void GraspRelease::update() noexcept {
  const double t = now();
  const bool owns_hand = owns(bridge_.arbitrator(robot::hand(side_)));
  takes(owns_hand);
  hand_.write(graspReleaseCommand(params_.release));  // always a request: the default hand module
  if (owns_hand) {
    const auto b = static_cast<Eigen::Index>(body::handBegin(side_));
    const auto& q = bridge_.state().angle;
    const bool open = q[b] < params_.open_angle && q[b + 1] < params_.open_angle && q[b + 2] < params_.open_angle;
    setPhase(open ? MotorPhase::arrived : MotorPhase::moving, t);
  } else {
    setPhase(MotorPhase::idle, t);
  }
  publish();
}

}  // namespace domo::skills
