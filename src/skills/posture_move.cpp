// PostureMove: a raised joint move to a goal posture (posture_move.hpp).
#include "domo/skills/posture_move.hpp"

#include <stdexcept>

namespace domo::skills {

void PostureMoveParams::validate() const {
  if (!(stiffness >= 0.0 && stiffness <= 1.0))
    throw std::invalid_argument("PostureMoveParams.stiffness: must be in [0, 1]");
  if (!(max_speed > 0.0)) throw std::invalid_argument("PostureMoveParams.max_speed: must be > 0");
  if (!(min_duration >= 0.0)) throw std::invalid_argument("PostureMoveParams.min_duration: must be >= 0");
  if (!(arrived_tolerance > 0.0)) throw std::invalid_argument("PostureMoveParams.arrived_tolerance: must be > 0");
  if (period_ms <= 0) throw std::invalid_argument("PostureMoveParams.period_ms: must be > 0");
}

PostureMove::PostureMove(slate::Process& p, const BodyModules& body, body::Side side, const PostureMoveParams& params)
    : ArmMotorModule(p, "PostureMove", body, side, params.fixed_priority, params.stiffness_priority), params_(params) {
  params_.validate();
  goal_wire_ = &p.wire<PostureGoal>(name() + ".Goal");
  goal_ = reads(*goal_wire_);
  addThread("move", params_.period_ms, [this] { update(); });
}

void PostureMove::update() noexcept {
  const double t = now();
  const bool owns_arm = ownsArm();
  const ArmVec q = measuredArm(bridge_, side_);
  const PostureGoal& g = *goal_;
  const bool usable = g.valid && g.q.allFinite();
  const bool taken = takes(owns_arm);
  ArmVec desired = q;
  if (owns_arm && usable) {
    if (taken || g.sequence != moving_to_ || !trajectory_.active()) {
      trajectory_.start(q, g.q, t, params_.max_speed, params_.min_duration);
      moving_to_ = g.sequence;
    }
    desired = trajectory_.at(t);
    stiffness_.request(params_.stiffness);
    const bool done = trajectory_.finished(t) && (q - g.q).cwiseAbs().maxCoeff() < params_.arrived_tolerance;
    setPhase(done ? MotorPhase::arrived : MotorPhase::moving, t);
  } else if (owns_arm) {
    trajectory_.stop();
    stiffness_.request(params_.stiffness);
    setPhase(MotorPhase::failed, t);  // raised without a usable goal: hold where it is
  } else {
    idle(t);
  }
  command(desired);
  publish();
}

}  // namespace domo::skills
