// RetractArm and PersonReach (thesis §8.2, Appendix A).
#include "domo/skills/arm_modules.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "domo/control/arm_command.hpp"

namespace domo::skills {

namespace {

std::string moduleName(const char* base, body::Side s) {
  return std::string(base) + "." + std::string(body::sideName(s));
}

/// Angle-mode commands with the per-joint Kps StiffnessAdapt granted.
robot::ArmCommand commandWith(const ArmVec& q, const control::JointStiffness& kps, body::Side side) noexcept {
  robot::ArmCommand c{};
  for (std::size_t i = 0; i < body::kArmDof; ++i) {
    c.joints[i] =
        robot::JointCommand{q[static_cast<Eigen::Index>(i)], std::clamp(kps[body::armBegin(side) + i], 0.0, 1.0), 0.0,
                            robot::JointMode::angle};
  }
  return c;
}

void setPhase(MotorStatus& s, MotorPhase p, double t) noexcept {
  if (s.phase != p) {
    s.phase = p;
    s.since = t;
  }
}

}  // namespace

// --- RetractArm -------------------------------------------------------------------------------------

RetractArm::RetractArm(slate::Process& p, const BodyModules& body, body::Side side, const RetractArmParams& params)
    : Module(p, moduleName("RetractArm", side)), bridge_(body.bridge), side_(side), params_(params) {
  if (!params_.posture.allFinite()) throw std::invalid_argument("RetractArmParams.posture: must be finite");
  if (!(params_.stiffness >= 0.0 && params_.stiffness <= 1.0))
    throw std::invalid_argument("RetractArmParams.stiffness: must be in [0, 1]");
  arm_ = bridge_.claimArm(*this, side, params_.fixed_priority);
  stiffness_ = control::ArmStiffnessRequest(*this, body.stiffness_wires, side, params_.stiffness_priority);
  granted_ = reads(body.stiffness);
  status_wire_ = &p.wire<MotorStatus>(name() + ".Status");
  status_ = writes(*status_wire_);
  addThread("retract", params_.period_ms, [this] { update(); });
}

void RetractArm::update() noexcept {
  const double t = now();
  const bool owns_arm = owns(bridge_.arbitrator(robot::arm(side_)));
  const ArmVec q = measuredArm(bridge_, side_);
  if (owns_arm && !owned_) {
    trajectory_.start(q, params_.posture, t, params_.max_speed,
                      params_.min_duration);  // a fresh move each time it takes the arm
    ++s_.activations;
  }
  owned_ = owns_arm;
  ArmVec desired = q;  // not in control: what it writes is "stay where you are" (the first command after a grant)
  if (owns_arm) {
    desired = trajectory_.at(t);
    stiffness_.request(params_.stiffness);
    const bool done =
        trajectory_.finished(t) && (q - params_.posture).cwiseAbs().maxCoeff() < params_.arrived_tolerance;
    setPhase(s_, done ? MotorPhase::arrived : MotorPhase::moving, t);
  } else {
    trajectory_.stop();
    stiffness_.release();
    setPhase(s_, MotorPhase::idle, t);
  }
  arm_.write(commandWith(desired, *granted_, side_));  // always a request: the default arm module
  s_.owns = owns_arm;
  status_.write(s_);
}

// --- PersonReach -------------------------------------------------------------------------------------

PersonReach::PersonReach(slate::Process& p, const BodyModules& body, body::Side side, slate::Wire<PersonState>& person,
                         const PersonReachParams& params, slate::Wire<ReachOrientation>* orientation)
    : Module(p, moduleName("PersonReach", side)),
      bridge_(body.bridge),
      side_(side),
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
  arm_ = bridge_.claimArm(*this, side, params_.fixed_priority);
  stiffness_ = control::ArmStiffnessRequest(*this, body.stiffness_wires, side, params_.stiffness_priority);
  granted_ = reads(body.stiffness);
  status_wire_ = &p.wire<MotorStatus>(name() + ".Status");
  status_ = writes(*status_wire_);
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
  const bool owns_arm = owns(bridge_.arbitrator(robot::arm(side_)));
  const ArmVec q = measuredArm(bridge_, side_);
  if (owns_arm && !owned_) {
    ++s_.activations;
    ArmVec goal;
    Vec3 x;
    const PersonState& person = *person_;
    if (person.face.ok() && reachTarget(person.face.value, x, goal)) {
      target_W_ = x;
      trajectory_.start(q, goal, t, params_.max_speed, params_.min_duration);
      s_.target_status = Status::ok;
      setPhase(s_, MotorPhase::moving, t);
    } else {
      trajectory_.start(q, q, t, params_.max_speed, 0.0);  // no face or no reachable target: hold
      s_.target_status = person.face.ok() ? Status::indeterminate : Status::no_estimate;
      setPhase(s_, MotorPhase::failed, t);
    }
  }
  owned_ = owns_arm;
  ArmVec desired = q;
  if (owns_arm) {
    desired = trajectory_.at(t);
    stiffness_.request(params_.stiffness);
    if (s_.phase != MotorPhase::failed) {
      const bool still = measuredArmRates(bridge_, side_).cwiseAbs().maxCoeff() < params_.still_speed;
      setPhase(s_, trajectory_.finished(t) && still ? MotorPhase::arrived : MotorPhase::moving, t);
    }
  } else {
    trajectory_.stop();
    stiffness_.release();
    setPhase(s_, MotorPhase::idle, t);
  }
  arm_.write(commandWith(desired, *granted_, side_));  // a request at its low fixed priority
  s_.owns = owns_arm;
  status_.write(s_);
}

}  // namespace domo::skills
