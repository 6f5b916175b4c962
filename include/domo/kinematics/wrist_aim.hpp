#pragma once
// WristAim: Domo's 2-DOF wrist (roll about the forearm, then pitch) points one axis of the hand
// along a requested direction, given the first four arm joints (e.g. from SwivelIK), by Paden–Kahan
// subproblem 2. Domo's perpendicular roll and pitch axes reach every direction geometrically, but
// the joint limits (pitch ±1 rad) do not: the exact angles are reported with their limit
// violations, and a clamped aim with its residual angle is returned beside them (the thesis's
// caveat for the 2-DOF wrist, §9.2.1). Used by BimanualServo to keep the palm
// normals on x_r − x_l (§10.2.1) and by reaching to present the palm or the fingers.
// aim() is noexcept and allocation-free.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "domo/body/arm_model.hpp"
#include "domo/core/types.hpp"
#include "domo/kinematics/subproblems.hpp"

namespace domo::kinematics {

/// Axes of the hand frame {H} (thesis Fig. 4-1; data/domo.urdf): z toward the fingers, x out of the palm.
inline const Vec3 kPalmNormal_H = Vec3::UnitX();
inline const Vec3 kFingerAxis_H = Vec3::UnitZ();

struct WristAimResult {
  Vec2 angles = Vec2::Zero();         // wrist roll, wrist pitch (rad), not clamped to the limits
  double error = 0.0;                 // rad between the direction `angles` achieve and the requested one
  bool exact = false;                 // the direction is inside the two axes' geometric reach (error ≈ 0)
  std::uint8_t limit_violations = 0;  // bit 0 roll, bit 1 pitch: `angles` is outside that joint's limits
  Vec2 clamped = Vec2::Zero();        // `angles` pulled into the limits joint by joint (what a controller can command)
  double clamped_error = 0.0;         // rad, the residual of `clamped`
  bool valid = false;                 // false for non-finite input or a zero direction
};

class WristAim {
 public:
  explicit WristAim(const body::ArmModel& arm) noexcept : arm_(&arm) {}
  explicit WristAim(const body::ArmModel&&) = delete;  // referenced: must outlive the aim

  /// Wrist angles that turn axis_H (a unit axis of {H}) onto direction_W, with q[0..3] the arm's
  /// proximal joints (q[4], q[5] ignored). Of the two solutions the one inside the limits and
  /// nearest `current` (roll, pitch) is returned.
  WristAimResult aim(const body::ArmModel::ArmVec& q, const Vec3& axis_H, const Vec3& direction_W,
                     const Vec2& current) const noexcept {
    WristAimResult r;
    const double len = direction_W.norm();
    if (!q.allFinite() || !axis_H.allFinite() || !direction_W.allFinite() || !current.allFinite() || !(len > 1e-12) ||
        !(axis_H.norm() > 1e-12)) {
      return r;
    }
    const Vec3 d = direction_W / len;
    body::ArmModel::ArmVec q0 = q;
    q0[4] = 0.0;
    q0[5] = 0.0;
    body::ArmModel::Kinematics k;
    arm_->forwardKinematics(q0, k);
    const Vec3 h0 = k.T_W_H.linear() * axis_H.normalized();  // the hand axis with the wrist at zero
    const Vec3& w1 = k.axes[4];
    const Vec3& w2 = k.axes[5];
    const TwoAxisSolution s = rotationAnglesAbout(w1, w2, h0, d);
    const auto& lo = arm_->lowerLimits();
    const auto& hi = arm_->upperLimits();
    double best_cost = INFINITY;
    for (std::size_t b = 0; b < 2; ++b) {
      Vec2 a(fit(s.theta1[b], lo[4], hi[4]), fit(s.theta2[b], lo[5], hi[5]));
      std::uint8_t mask = 0;
      double excess = 0.0;
      for (Eigen::Index i = 0; i < 2; ++i) {
        const double l = lo[4 + i], u = hi[4 + i];
        if (a[i] < l || a[i] > u) {
          mask = static_cast<std::uint8_t>(mask | (1u << static_cast<unsigned>(i)));
          excess += a[i] < l ? l - a[i] : a[i] - u;
        }
      }
      const double cost = 1e3 * excess + (a - current).squaredNorm();
      if (cost < best_cost) {
        best_cost = cost;
        r.angles = a;
        r.limit_violations = mask;
      }
    }
    auto residual = [&](const Vec2& a) {
      const Vec3 achieved = axisAngle(w1, a[0]) * axisAngle(w2, a[1]) * h0;
      return std::acos(std::clamp(achieved.dot(d), -1.0, 1.0));
    };
    r.error = residual(r.angles);
    r.clamped = Vec2(std::clamp(r.angles[0], lo[4], hi[4]), std::clamp(r.angles[1], lo[5], hi[5]));
    r.clamped_error = r.limit_violations ? residual(r.clamped) : r.error;
    r.exact = s.exact;
    r.valid = true;
    return r;
  }

  const body::ArmModel& arm() const noexcept { return *arm_; }

 private:
  static double fit(double q, double lo, double hi) noexcept {
    if (q < lo && q + 2.0 * M_PI <= hi) return q + 2.0 * M_PI;
    if (q > hi && q - 2.0 * M_PI >= lo) return q - 2.0 * M_PI;
    return q;
  }

  const body::ArmModel* arm_;  // not owned: the shared arm model (e.g. a kinematics::ArmKit's)
};

}  // namespace domo::kinematics
