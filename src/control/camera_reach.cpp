// CameraReach: reaching along a camera ray with the swivel IK (thesis §7.4, §4.3.3).
#include "domo/control/camera_reach.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace domo::control {

CameraReach::CameraReach(const kinematics::SwivelIK& ik, const kinematics::CanonicalPostures& postures,
                         const CameraReachParams& params)
    : ik_(&ik), swivel_(postures, params.swivel), p_(params) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(p_.z_start) || !finite(p_.z_end) || !(p_.z_start > 0.0) || !(p_.z_end > p_.z_start)) {
    throw std::invalid_argument("CameraReachParams: need 0 < z_start < z_end");
  }
  if (!finite(p_.speed) || !(p_.speed > 0.0)) throw std::invalid_argument("CameraReachParams: speed must be > 0");
  if (!(p_.stiffness >= 0.0 && p_.stiffness <= 1.0))
    throw std::invalid_argument("CameraReachParams: stiffness must be in [0, 1]");
  if (!finite(p_.retract_distance) || p_.retract_distance < 0.0) {
    throw std::invalid_argument("CameraReachParams: retract_distance must be >= 0");
  }
  if (postures.side() != ik.arm().side()) throw std::invalid_argument("CameraReach: the postures are of the other arm");
}

Status CameraReach::start(const Iso3& T_W_C, const ArmVec& q, const Vec3& ray_C) noexcept {
  const double n = ray_C.norm();
  if (!T_W_C.matrix().allFinite() || !q.allFinite() || !ray_C.allFinite() || !(n > 1e-9) || !(ray_C.z() > 0.0)) {
    return Status::invalid_input;
  }
  origin_ = T_W_C.translation();
  direction_ = T_W_C.linear() * (ray_C / n);
  z_ = p_.z_start;
  limit_ = p_.z_end;
  raised_ = false;
  wrist_ = q.tail<2>();
  last_q_ = q;
  swivel_.reset();
  phase_ = Phase::reaching;
  return Status::ok;
}

void CameraReach::retract() noexcept {
  if (phase_ == Phase::idle) return;
  contact_z_ = z_;
  z_ = std::max(p_.z_start, z_ - p_.retract_distance);
  raised_ = false;
  phase_ = Phase::retracted;
}

Status CameraReach::reapproach(double lift, double past) noexcept {
  if (phase_ != Phase::retracted || raised_ || !std::isfinite(lift) || !std::isfinite(past) || lift < 0.0 ||
      past < 0.0) {
    return Status::invalid_input;
  }
  origin_.z() += lift;
  limit_ = std::min(p_.z_end, contact_z_ + past);
  raised_ = true;
  return Status::ok;
}

Status CameraReach::resume() noexcept {
  if (phase_ != Phase::retracted || !raised_) return Status::invalid_input;
  phase_ = Phase::reaching;
  return Status::ok;
}

CameraReach::Result CameraReach::solveAt(double z) noexcept {
  Result r;
  r.depth = z;
  r.target = origin_ + z * direction_;
  const kinematics::CanonicalSwivel::Result phi = swivel_.update(r.target, last_dt_);
  if (!phi.ok() && !swivel_.smoother().initialized()) {
    r.status = Status::no_estimate;
    return r;
  }
  r.ik = ik_->solveWithinLimits(r.target, phi.phi, wrist_, last_q_);
  r.status = Status::ok;
  return r;
}

CameraReach::Result CameraReach::step(double dt) noexcept {
  Result r;
  if (phase_ == Phase::idle || !std::isfinite(dt) || dt < 0.0) {
    r.phase = phase_;
    return r;
  }
  last_dt_ = dt;
  if (phase_ == Phase::reaching) z_ = std::min(limit_, z_ + p_.speed * dt);
  r = solveAt(z_);
  if (r.ok() && !r.ik.ok() && phase_ == Phase::reaching) {
    // the ray left the workspace: back off to the deepest reachable point found by bisection
    double lo = p_.z_start, hi = z_;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      const kinematics::IkSolution s = ik_->solveWithinLimits(origin_ + mid * direction_, r.ik.phi, wrist_, last_q_);
      (s.ok() ? lo : hi) = mid;
    }
    z_ = lo;
    r = solveAt(z_);
    phase_ = Phase::out_of_reach;
  } else if (phase_ == Phase::reaching && z_ >= limit_) {
    phase_ = Phase::reached;
  }
  r.phase = phase_;
  if (!r.ok()) return r;
  if (r.ik.ok()) last_q_ = r.ik.q;  // otherwise hold the last posture inside the limits
  r.command = makeArmCommand(last_q_, p_.stiffness, ArmVec::Zero());
  return r;
}

}  // namespace domo::control
