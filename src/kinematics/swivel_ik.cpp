// Swivel-angle IK of one arm (thesis §4.3.3, Fig. 4-7; Tolani, Goswami & Badler 2000).
#include "domo/kinematics/swivel_ik.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "domo/core/se3.hpp"

namespace domo::kinematics {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

std::string armName(const body::ArmModel& arm) { return std::string(body::sideName(arm.side())) + " arm"; }

// Distance from point p to the line through o along unit a.
double lineDistance(const Vec3& p, const Vec3& o, const Vec3& a) { return (p - o).cross(a).norm(); }

// The representative of q + 2πk inside [lo, hi] if there is one, else the one nearest the range.
double fitIntoRange(double q, double lo, double hi) noexcept {
  if (q >= lo && q <= hi) return q;
  double best = q;
  double best_gap = q < lo ? lo - q : q - hi;
  for (int k = -2; k <= 2; ++k) {
    const double c = q + k * kTwoPi;
    const double gap = c < lo ? lo - c : (c > hi ? c - hi : 0.0);
    if (gap < best_gap) {
      best_gap = gap;
      best = c;
    }
  }
  return best;
}

// Fills the limit report of q; returns the number of violated joints.
int checkLimits(const ArmVec& q, const ArmVec& lo, const ArmVec& hi, double tol, std::uint8_t& mask,
                ArmVec& excess) noexcept {
  mask = 0;
  excess.setZero();
  int n = 0;
  for (Eigen::Index i = 0; i < 6; ++i) {
    if (q[i] > hi[i] + tol) {
      excess[i] = q[i] - hi[i];
    } else if (q[i] < lo[i] - tol) {
      excess[i] = q[i] - lo[i];
    } else {
      continue;
    }
    mask = static_cast<std::uint8_t>(mask | (1u << static_cast<unsigned>(i)));
    ++n;
  }
  return n;
}

}  // namespace

SwivelIK::SwivelIK(const body::ArmModel& arm, const SwivelIkParams& params) : arm_(&arm), params_(params) {
  const std::string name = armName(arm);
  if (!(params.limit_tolerance >= 0.0) || !(params.reach_tolerance >= 0.0)) {
    throw std::invalid_argument("SwivelIkParams: tolerances must be >= 0");
  }
  body::ArmModel::Kinematics k0;
  arm.forwardKinematics(ArmVec::Zero(), k0);
  s_ = arm.shoulderCentre();
  constexpr double kGeomTol = 1e-9;  // m, rad
  for (std::size_t i = 0; i < 3; ++i) {
    w_[i] = k0.axes[i].normalized();
    if (lineDistance(s_, k0.origins[i], w_[i]) > kGeomTol) {
      throw std::invalid_argument("SwivelIK (" + name + "): shoulder axis " + std::to_string(i) +
                                  " does not pass through the shoulder centre; the method needs a spherical shoulder");
    }
  }
  if (w_[0].cross(w_[1]).norm() < 1e-6 || w_[1].cross(w_[2]).norm() < 1e-6) {
    throw std::invalid_argument("SwivelIK (" + name + "): consecutive shoulder axes are parallel at the zero posture");
  }
  w_[3] = k0.axes[3].normalized();
  const Vec3 e0 = k0.origins[3];
  const Vec3 w0 = arm.handPose(ArmVec::Zero()).translation();
  a_ = e0 - s_;
  b_ = w0 - e0;
  l1_ = a_.norm();
  l2_ = b_.norm();
  if (!(l1_ > 1e-6) || !(l2_ > 1e-6)) {
    throw std::invalid_argument("SwivelIK (" + name + "): upper arm or forearm has zero length");
  }
  a_hat_ = a_ / l1_;
  if (std::abs(a_hat_.dot(w_[3])) > kGeomTol || std::abs(b_.dot(w_[3])) / l2_ > kGeomTol) {
    throw std::invalid_argument("SwivelIK (" + name +
                                "): the elbow axis is not perpendicular to the upper arm and forearm");
  }
  // {H} must stay at the wrist centre whatever the wrist angles (position-only IK of the wrist).
  for (const Vec2& wr : {Vec2(0.9, -0.7), Vec2(-1.3, 0.4)}) {
    ArmVec q = ArmVec::Zero();
    q.tail<2>() = wr;
    if ((arm.handPose(q).translation() - w0).norm() > kGeomTol) {
      throw std::invalid_argument("SwivelIK (" + name +
                                  "): the hand frame origin moves with the wrist joints; "
                                  "position-only swivel IK needs {H} at the wrist centre");
    }
  }
  // a·Rot(w4, q) b = ea cos q + eb sin q + ec
  ea_ = a_.dot(b_) - a_.dot(w_[3]) * b_.dot(w_[3]);
  eb_ = a_.dot(w_[3].cross(b_));
  ec_ = a_.dot(w_[3]) * b_.dot(w_[3]);

  lower_ = arm.lowerLimits();
  upper_ = arm.upperLimits();
  for (Eigen::Index i = 0; i < 6; ++i) {
    if (!(lower_[i] <= upper_[i])) throw std::invalid_argument("SwivelIK (" + name + "): joint limits inverted");
    // continuous joints: keep the middle finite
    const double lo = std::isfinite(lower_[i]) ? lower_[i] : -M_PI;
    const double hi = std::isfinite(upper_[i]) ? upper_[i] : M_PI;
    middle_[i] = 0.5 * (lo + hi);
  }
  // reachable shell over the elbow's range: f(q) = ea cos q + eb sin q = R cos(q − ψ)
  const double lo4 = std::isfinite(lower_[3]) ? lower_[3] : -M_PI;
  const double hi4 = std::isfinite(upper_[3]) ? upper_[3] : M_PI;
  const double R = std::hypot(ea_, eb_);
  const double psi = std::atan2(eb_, ea_);
  elbow_amplitude_ = R;
  elbow_phase_ = psi;
  auto f = [&](double q) { return ea_ * std::cos(q) + eb_ * std::sin(q); };
  double fmax = std::max(f(lo4), f(hi4));
  double fmin = std::min(f(lo4), f(hi4));
  const double psi_in = fitIntoRange(psi, lo4, hi4);
  if (psi_in >= lo4 && psi_in <= hi4) fmax = R;
  const double anti_in = fitIntoRange(psi + M_PI, lo4, hi4);
  if (anti_in >= lo4 && anti_in <= hi4) fmin = -R;
  const double base = l1_ * l1_ + l2_ * l2_ + 2.0 * ec_;
  d_max_ = std::sqrt(std::max(0.0, base + 2.0 * fmax));
  d_min_ = std::sqrt(std::max(0.0, base + 2.0 * fmin));

  // sign of the zero-posture triangle's normal along the elbow axis, inside the elbow's range
  const double qm = 0.5 * (lo4 + hi4);
  const double t = a_.cross(rotateAbout(w_[3], qm, b_)).dot(w_[3]);
  normal_sign_ = t >= 0.0 ? 1.0 : -1.0;

  yaw_ref_ = w_[2].unitOrthogonal();
  // With mutually perpendicular shoulder axes the two decompositions are (q1, q2, q3) and
  // (q1 + π, π − q2, q3 + π); a yaw range narrower than π holds at most one of them.
  single_branch_within_limits_ =
      std::abs(w_[0].dot(w_[1])) < 1e-9 && std::abs(w_[1].dot(w_[2])) < 1e-9 && upper_[2] - lower_[2] < M_PI;

  // φ reference directions: u hangs along gravity; the only singular direction points across the
  // body (toward the other shoulder), where no target can be; φ grows as the elbow swings outward.
  down_ = Vec3(0.0, 0.0, -1.0);                       // {W} is gravity aligned, z up (docs/body-model.md "Frames")
  const double outward = s_.y() >= 0.0 ? 1.0 : -1.0;  // the arm's side of the body ({W} y is left)
  singular_ = Vec3(0.0, -outward, 0.0);
  const Vec3 n_fwd = Vec3::UnitX();
  const Vec3 u_fwd = swivelReference(n_fwd, singular_, down_);
  side_ = n_fwd.cross(u_fwd).y() * outward > 0.0 ? 1.0 : -1.0;
}

SwivelCircle SwivelIK::circle(const Vec3& x) const noexcept {
  return swivelCircle(s_, l1_, l2_, x, singular_, down_, side_);
}

void SwivelIK::elbowAndWrist(const ArmVec& q, Vec3& elbow, Vec3& wrist) const noexcept {
  body::ArmModel::Kinematics k;
  arm_->forwardKinematics(q, k);
  elbow = body::ArmModel::elbow(k);
  wrist = k.T_W_H.translation();
}

double SwivelIK::swivelAngle(const ArmVec& q) const noexcept {
  Vec3 e, w;
  elbowAndWrist(q, e, w);
  return swivelAngle(e, w);
}

IkSolution SwivelIK::solve(const Vec3& x, double phi) const noexcept {
  return solveImpl(x, phi, Vec2::Zero(), nullptr);
}

IkSolution SwivelIK::solve(const Vec3& x, double phi, const Vec2& wrist) const noexcept {
  return solveImpl(x, phi, wrist, nullptr);
}

IkSolution SwivelIK::solve(const Vec3& x, double phi, const Vec2& wrist, const ArmVec& reference) const noexcept {
  return solveImpl(x, phi, wrist, reference.allFinite() ? &reference : nullptr);
}

IkSolution SwivelIK::solveImpl(const Vec3& x, double phi, const Vec2& wrist, const ArmVec* reference) const noexcept {
  IkSolution out;
  out.target = x;
  out.phi = phi;
  if (!x.allFinite() || !std::isfinite(phi) || !wrist.allFinite()) {
    out.status = IkStatus::invalid_input;
    return out;
  }
  // Reachability: the nearest point of the shell d_min ≤ ‖x − s‖ ≤ d_max.
  const Vec3 d = x - s_;
  const double D = d.norm();
  const Vec3 n = D > 1e-12 ? Vec3(d / D) : down_;
  IkStatus status = IkStatus::ok;
  double Dr = D;
  if (D > d_max_ + params_.reach_tolerance) {
    status = IkStatus::too_far;
    Dr = d_max_;
  } else if (D < d_min_ - params_.reach_tolerance) {
    status = IkStatus::too_close;
    Dr = d_min_;
  }
  out.reached = status == IkStatus::ok ? x : Vec3(s_ + Dr * n);

  // 1. Elbow: ‖a + Rot(w4, q4) b‖ = Dr  ⇔  ea cos q4 + eb sin q4 = K.
  const double K = 0.5 * (Dr * Dr - l1_ * l1_ - l2_ * l2_) - ec_;
  const double R = elbow_amplitude_;
  const double psi = elbow_phase_;
  const double half = std::acos(std::clamp(K / R, -1.0, 1.0));
  const double lo4 = lower_[3], hi4 = upper_[3];
  double q4 = 0.0;
  {
    const double c1 = fitIntoRange(psi + half, lo4, hi4);
    const double c2 = fitIntoRange(psi - half, lo4, hi4);
    auto gap = [&](double q) { return q < lo4 ? lo4 - q : (q > hi4 ? q - hi4 : 0.0); };
    const double g1 = gap(c1), g2 = gap(c2);
    if (g1 < g2) {
      q4 = c1;
    } else if (g2 < g1) {
      q4 = c2;
    } else {
      const double ref4 = reference ? (*reference)[3] : middle_[3];
      q4 = std::abs(c1 - ref4) <= std::abs(c2 - ref4) ? c1 : c2;
    }
    if (gap(q4) <= 1e-12) q4 = std::clamp(q4, lo4, hi4);  // rounding at the shell's edge
  }

  // 2. The elbow on the swivel circle, e(φ) = c + r(cos φ u + sin φ v) (Fig. 4-7). c and r come
  //    from the triangle of the elbow angle actually used, so that e and q4 agree to rounding.
  const Vec3 w0 = a_ + rotateAbout(w_[3], q4, b_);
  SwivelCircle k = swivelCircle(s_, l1_, l2_, out.reached, singular_, down_, side_);
  {
    const double d0 = w0.norm();
    k.centre = s_ + a_.dot(w0) / d0 * k.normal;  // l1 cos α
    k.radius = a_.cross(w0).norm() / d0;         // l1 sin α
  }
  const Vec3 m = std::cos(phi) * k.u + std::sin(phi) * k.v;
  out.elbow = k.centre + k.radius * m;

  // 3. The shoulder rotation carrying (â, N0) onto (ê, N1), N the normal of the arm's triangle.
  const double t = a_.cross(w0).dot(w_[3]);
  const double sign = std::abs(t) > 1e-12 * l1_ * l2_ ? (t > 0.0 ? 1.0 : -1.0) : normal_sign_;
  const Vec3 N0 = sign * w_[3];
  const Vec3 e_hat = (out.elbow - s_).normalized();
  const Vec3 N1 = m.cross(k.normal);  // ∝ (e − s) × (x − s), defined even when r = 0
  Mat3 F0, F1;
  F0 << a_hat_, N0, a_hat_.cross(N0);
  F1 << e_hat, N1, e_hat.cross(N1);
  const Mat3 Rsh = F1 * F0.transpose();

  // 4. Rsh = Rot(w1, q1) Rot(w2, q2) Rot(w3, q3): subproblem 2 on the yaw axis, then subproblem 1.
  const Vec3 target_yaw = Rsh * w_[2];
  const TwoAxisSolution sp = rotationAnglesAbout(w_[0], w_[1], w_[2], target_yaw);
  const bool gimbal = target_yaw.cross(w_[0]).norm() < 1e-9;  // yaw ∥ pitch: q1 and q3 are coupled

  ArmVec best = ArmVec::Zero();
  int best_violations = 7;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t br = 0; br < 2; ++br) {
    ArmVec q;
    q[0] = sp.theta1[br];
    q[1] = sp.theta2[br];
    if (gimbal) {
      q[0] = reference ? (*reference)[0] : middle_[0];
      q[1] = rotationAngleAbout(w_[1], w_[2], rotateAbout(w_[0], -q[0], target_yaw));
    }
    // q3 from Rot(w2, −q2) Rot(w1, −q1) Rsh applied to a vector ⊥ the yaw axis
    const Vec3 r3 = rotateAbout(w_[1], -q[1], rotateAbout(w_[0], -q[0], Rsh * yaw_ref_));
    q[2] = rotationAngleAbout(w_[2], yaw_ref_, r3);
    q[3] = q4;
    q[4] = wrist[0];
    q[5] = wrist[1];
    for (Eigen::Index i = 0; i < 3; ++i) q[i] = fitIntoRange(q[i], lower_[i], upper_[i]);
    std::uint8_t mask = 0;
    ArmVec excess;
    const int nv = checkLimits(q, lower_, upper_, params_.limit_tolerance, mask, excess);
    const ArmVec& ref = reference ? *reference : middle_;
    const double cost = excess.cwiseAbs().sum() * 1e3 + (q.head<4>() - ref.head<4>()).squaredNorm();
    if (nv < best_violations || (nv == best_violations && cost < best_cost)) {
      best_violations = nv;
      best_cost = cost;
      best = q;
      out.limit_violations = mask;
      out.limit_excess = excess;
    }
    // the other branch differs by π in yaw: it cannot also be inside a yaw range narrower than π
    if (nv == 0 && single_branch_within_limits_) break;
  }
  out.q = best;
  if (status == IkStatus::ok && out.limit_violations != 0) status = IkStatus::joint_limits;
  out.status = status;
  return out;
}

IkSolution SwivelIK::solveWithinLimits(const Vec3& x, double phi, const Vec2& wrist, const ArmVec& reference,
                                       double step, double max_deviation) const noexcept {
  const ArmVec* ref = reference.allFinite() ? &reference : nullptr;
  const IkSolution first = solveImpl(x, phi, wrist, ref);
  if (first.status == IkStatus::invalid_input || first.withinLimits() || !(step > 0.0)) return first;
  const int steps = static_cast<int>(std::floor(std::max(0.0, max_deviation) / step));
  for (int i = 1; i <= steps; ++i) {
    for (const double sgn : {1.0, -1.0}) {
      const IkSolution s = solveImpl(x, phi + sgn * i * step, wrist, ref);
      if (s.withinLimits()) return s;
    }
  }
  return first;
}

}  // namespace domo::kinematics
