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

double graspAxisToGravity(const Mat3& R_W_H) noexcept {
  const Vec3 axis = R_W_H.col(1), normal = R_W_H.col(0);
  Vec3 up = Vec3::UnitZ() - Vec3::UnitZ().dot(normal) * normal;  // gravity's direction in the palm's plane
  if (!(up.norm() > 1e-9)) return 0.0;                           // palm facing up or down: every axis is level
  up.normalize();
  const Vec3 side = normal.cross(up);
  double a = std::atan2(axis.dot(side), axis.dot(up));
  // An axis and its opposite are the same axis: wrap to (−π/2, π/2].
  if (a > M_PI / 2) a -= M_PI;
  if (a <= -M_PI / 2) a += M_PI;
  return a;
}

namespace {
double axisDifference(double a, double b) noexcept {  // |a − b| for axes (period π)
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}
}  // namespace

double PersonReach::turnWristToGraspAxis(ArmVec& q, double angle) const noexcept {
  const body::ArmModel& arm = kit_.arm();
  const std::size_t roll = body::armBegin(side_) + 4;
  const double lo = kit_.model().lowerLimits()[static_cast<Eigen::Index>(roll)];
  const double hi = kit_.model().upperLimits()[static_cast<Eigen::Index>(roll)];
  auto error = [&](double r) {
    ArmVec qq = q;
    qq[4] = r;
    return axisDifference(graspAxisToGravity(arm.handPose(qq).rotation()), angle);
  };
  // A coarse scan of the roll range, then a golden-section search around the best sample.
  constexpr int kSamples = 72;
  double best = q[4], best_err = error(q[4]);
  for (int k = 0; k <= kSamples; ++k) {
    const double r = lo + (hi - lo) * k / kSamples;
    const double e = error(r);
    if (e < best_err) {
      best_err = e;
      best = r;
    }
  }
  double a = std::max(lo, best - (hi - lo) / kSamples), b = std::min(hi, best + (hi - lo) / kSamples);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double ec = error(c), ed = error(d);
  for (int i = 0; i < 30; ++i) {  // one new evaluation per step
    if (ec < ed) {
      b = d;
      d = c;
      ed = ec;
      c = b - g * (b - a);
      ec = error(c);
    } else {
      a = c;
      c = d;
      ec = ed;
      d = a + g * (b - a);
      ed = error(d);
    }
  }
  if (error(0.5 * (a + b)) < best_err) best = 0.5 * (a + b);
  q[4] = best;
  return graspAxisToGravity(arm.handPose(q).rotation());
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
  const kinematics::IkSolution sol = kinematics::solveAtNearestPosture(ik, postures, x, wrist);
  if (!sol.reachable() || !sol.withinLimits()) return false;
  wrist_W = sol.reached;
  q = sol.q;
  // The wrist center does not move with the wrist joints: the roll turns the grasp axis. The elbow
  // may also swing about the shoulder-wrist line (the swivel angle, §4.3.3), in 5° steps up to 20°
  // either way (the canonical postures are free of self-collision; swings of 40° and more bring the
  // elbow into the torso at a hand-over reach): of the postures whose roll reaches the angle (within
  // 1°), the one whose palm faces the person best wins (the person brings the object along the palm
  // normal); if none reaches it, the nearest.
  if (has_orientation_ && orientation_->valid && orientation_->by_grasp_axis) {
    const double want = orientation_->grasp_axis_to_gravity;
    constexpr double kReached = 1.0 * M_PI / 180.0;
    const Vec3 face_W = frame_.toWorld(face);
    const double phi0 = ik.swivelAngle(sol.q);
    double best_err = 1e9, best_facing = -2.0;
    const ArmVec q0 = sol.q;
    for (int k = -4; k <= 4; ++k) {
      ArmVec qq = q0;
      Vec3 reached = sol.reached;
      if (k != 0) {
        const kinematics::IkSolution swung =
            ik.solveWithinLimits(x, phi0 + k * M_PI / 36.0, wrist, q0, 0.0872664626, 0.01);
        if (!swung.reachable() || !swung.withinLimits()) continue;
        qq = swung.q;
        reached = swung.reached;
      }
      const double err = axisDifference(turnWristToGraspAxis(qq, want), want);
      const Iso3 T_W_H = kit_.arm().handPose(qq);
      const double facing = T_W_H.rotation().col(0).dot((face_W - T_W_H.translation()).normalized());
      const bool better = (err <= kReached && (best_err > kReached || facing > best_facing)) ||
                          (err > kReached && best_err > kReached && err < best_err);
      if (better) {
        best_err = err;
        best_facing = facing;
        q = qq;
        wrist_W = reached;
      }
    }
  }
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
