#pragma once
// Posture searches over Domo's 2-DOF wrist (TipPose's role where the Jacobian-transpose springs of
// Eq. 9.8-9.10 converge too slowly on the orientation, docs/tip.md): the wrist angles on a grid over
// their limits, the wrist centre placed by the swivel IK at the nearest canonical posture. Used by
// SwitchHands (§10.1) and ContainerInsert (§10.3). Model only (ArmKit), allocation-free.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "domo/kinematics/arm_kit.hpp"

namespace domo::skills::posture_search {

using ArmVec = body::ArmModel::ArmVec;

constexpr int kGrid = 16;         // wrist angles searched on a (kGrid + 1)² grid over their limits
constexpr int kPasses = 4;        // searches of the wrist angles, each followed by placing the wrist
constexpr double kPlaced = 0.01;  // m: the point this close to its goal

inline double angleBetween(const Vec3& a, const Vec3& b) noexcept {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

/// Optionally also the swivel angle φ (§4.4's redundancy): 2 swivel_steps + 1 values about the nearest
/// canonical posture's, swivel_step apart (0 steps: that φ only).
struct SwivelSearch {
  int steps = 0;
  double step = 0.2;  // rad
};

/// The best posture with the wrist at x by `cost(T_W_H)` (smaller is better) over the wrist grid (and
/// the swivel angles of `swivel`); `phi` the swivel angle of the best.
template <class Cost>
bool searchWrist(const kinematics::ArmKit& kit, const Vec3& x, Cost cost, ArmVec& q, double& best,
                 const SwivelSearch& swivel = {}, double* phi = nullptr) noexcept {
  const kinematics::CanonicalMatch match = kit.postures().nearest(x);
  if (!match.ok()) return false;
  const ArmVec& ref = kit.postures().postures()[static_cast<std::size_t>(match.index)].q;
  const body::ArmModel& arm = kit.arm();
  const ArmVec lo = arm.lowerLimits(), hi = arm.upperLimits();
  best = 1e9;
  bool found = false;
  for (int k = -swivel.steps; k <= swivel.steps; ++k) {
    const double p = match.phi + k * swivel.step;
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; j <= kGrid; ++j) {
        const Vec2 w(lo[4] + (hi[4] - lo[4]) * i / kGrid, lo[5] + (hi[5] - lo[5]) * j / kGrid);
        const kinematics::IkSolution sol = kit.ik().solveWithinLimits(x, p, w, ref);
        if (!sol.reachable() || !sol.withinLimits()) continue;
        const double c = cost(arm.handPose(sol.q));
        if (c < best) {
          best = c;
          q = sol.q;
          found = true;
          if (phi != nullptr) *phi = p;
        }
      }
    }
  }
  return found;
}

/// A posture that puts point_H of {H} on goal_W with the wrist angles of least `cost`: the wrist grid at
/// a first guess x of the wrist centre, then the wrist moved (those angles kept) until the point lands,
/// kPasses times. False if none within the limits.
/// With swivel steps, the re-placed wrist keeps the swivel angle found.
template <class Cost>
bool placePoint(const kinematics::ArmKit& kit, const Vec3& point_H, const Vec3& goal_W, Vec3 x, Cost cost, ArmVec& q,
                double& error, const SwivelSearch& swivel = {}) noexcept {
  for (int pass = 0; pass < kPasses; ++pass) {
    ArmVec qs;
    double e = 0.0, phi = 0.0;
    if (!searchWrist(kit, x, cost, qs, e, swivel, &phi)) return false;
    for (int k = 0; k < kPasses; ++k) {
      x += goal_W - kit.arm().handPose(qs) * point_H;
      const kinematics::CanonicalMatch match = kit.postures().nearest(x);
      if (!match.ok()) return false;
      const kinematics::IkSolution sol =
          kit.ik().solveWithinLimits(x, swivel.steps > 0 ? phi : match.phi, qs.tail<2>(),
                                     kit.postures().postures()[static_cast<std::size_t>(match.index)].q);
      if (!sol.reachable() || !sol.withinLimits()) break;
      qs = sol.q;
      if ((kit.arm().handPose(qs) * point_H - goal_W).norm() < kPlaced) {
        q = qs;
        error = cost(kit.arm().handPose(q));
        return true;
      }
    }
  }
  return false;
}

}  // namespace domo::skills::posture_search
