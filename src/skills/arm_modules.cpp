// RetractArm and PersonReach (thesis §8.2, Appendix A).
#include "domo/skills/arm_modules.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/control/arm_command.hpp"

namespace domo::skills {

// --- RetractArm -------------------------------------------------------------------------------------

RetractArm::RetractArm(slate::Process& p, const BodyModules& body, body::Side side, const RetractArmParams& params)
    : ArmMotorModule(p, "RetractArm", body, side, params.fixed_priority, params.stiffness_priority), params_(params) {
  if (!params_.posture.allFinite()) throw std::invalid_argument("RetractArmParams.posture: must be finite");
  if (!(params_.stiffness >= 0.0 && params_.stiffness <= 1.0))
    throw std::invalid_argument("RetractArmParams.stiffness: must be in [0, 1]");
  addThread("retract", params_.period_ms, [this] { update(); });
}

void RetractArm::update() noexcept {
  const double t = now();
  const bool owns_arm = ownsArm();
  const ArmVec q = measuredArm(bridge_, side_);
  if (takes(owns_arm)) {
    trajectory_.start(q, params_.posture, t, params_.max_speed,
                      params_.min_duration);  // a fresh move each time it takes the arm
  }
  ArmVec desired = q;  // not in control: what it writes is "stay where you are" (the first command after a grant)
  if (owns_arm) {
    desired = trajectory_.at(t);
    stiffness_.request(params_.stiffness);
    const bool done =
        trajectory_.finished(t) && (q - params_.posture).cwiseAbs().maxCoeff() < params_.arrived_tolerance;
    setPhase(done ? MotorPhase::arrived : MotorPhase::moving, t);
  } else {
    idle(t);
  }
  command(desired);  // always a request: the default arm module
  publish();
}

// --- PersonReach -------------------------------------------------------------------------------------

PersonReach::PersonReach(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<PersonState>& person,
                         const PersonReachParams& params, slate::Wire<ReachOrientation>* orientation)
    : ArmMotorModule(p, "PersonReach", body, side, params.fixed_priority, params.stiffness_priority),
      params_(params),
      kit_(body.kit.arm(side)),
      frame_(params.ses.origin_W),
      person_(reads(person)) {
  if (!(params_.reach_distance > 0.1)) throw std::invalid_argument("PersonReachParams.reach_distance: must be > 0.1 m");
  if (!(params_.stiffness >= 0.0 && params_.stiffness <= 1.0))
    throw std::invalid_argument("PersonReachParams.stiffness: must be in [0, 1]");
  if (!(params_.max_height > params_.min_height))
    throw std::invalid_argument("PersonReachParams.max_height: must exceed min_height");
  if (orientation) {
    orientation_ = reads(*orientation);
    has_orientation_ = true;
  }
  addThread("reach", params_.period_ms, [this] { update(); });
}

bool PersonReach::reachTarget(const attention::SesPoint& face, Vec3& wrist_W, ArmVec& q) const noexcept {
  if (!face.finite()) return false;
  // [θ, φ + π/4, r] in the thesis's frame: below the face, near the midriff (§8.2).
  const attention::SesPoint aim{face.theta, face.phi + params_.elevation_offset, face.r};
  const Vec3 p = frame_.toWorld(aim);
  const kinematics::SwivelIK& ik = kit_.ik();
  const kinematics::CanonicalPostures& postures = kit_.postures();
  const Vec3& s = ik.shoulder();
  Vec3 d = p - s;
  if (!(d.norm() > 1e-6)) return false;
  Vec3 x = s + params_.reach_distance * d.normalized();
  x.z() = std::clamp(x.z(), params_.min_height, params_.max_height);
  x.x() = std::max(x.x(), params_.min_forward);
  Vec2 wrist = params_.wrist;
  if (has_orientation_ && orientation_->valid) wrist = orientation_->wrist;
  const kinematics::CanonicalMatch m = postures.nearest(x);
  if (!m.ok()) return false;
  const kinematics::IkSolution sol =
      ik.solveWithinLimits(x, m.phi, wrist, postures.postures()[static_cast<std::size_t>(m.index)].q);
  if (!sol.reachable() || !sol.withinLimits()) return false;
  wrist_W = sol.reached;
  q = sol.q;
  return true;
}

void PersonReach::update() noexcept {
  const double t = now();
  const bool owns_arm = ownsArm();
  const ArmVec q = measuredArm(bridge_, side_);
  if (takes(owns_arm)) {
    ArmVec goal;
    Vec3 x;
    const PersonState& person = *person_;
    if (person.face.ok() && reachTarget(person.face.value, x, goal)) {
      target_W_ = x;
      trajectory_.start(q, goal, t, params_.max_speed, params_.min_duration);
      s_.target_status = Status::ok;
      setPhase(MotorPhase::moving, t);
    } else {
      trajectory_.start(q, q, t, params_.max_speed, 0.0);  // no face or no reachable target: hold
      s_.target_status = person.face.ok() ? Status::indeterminate : Status::no_estimate;
      setPhase(MotorPhase::failed, t);
    }
  }
  ArmVec desired = q;
  if (owns_arm) {
    desired = trajectory_.at(t);
    stiffness_.request(params_.stiffness);
    if (s_.phase != MotorPhase::failed) {
      const bool still = measuredArmRates(bridge_, side_).cwiseAbs().maxCoeff() < params_.still_speed;
      setPhase(trajectory_.finished(t) && still ? MotorPhase::arrived : MotorPhase::moving, t);
    }
  } else {
    idle(t);
  }
  command(desired);  // a request at its low fixed priority
  publish();
}

}  // namespace domo::skills
