// SwitchHands' posture searches (thesis §10.1, Fig. 10-2 D-E): switch_hands.hpp.
#include <algorithm>
#include <cmath>

#include "domo/kinematics/canonical_postures.hpp"
#include "domo/skills/switch_hands.hpp"

namespace domo::skills {

namespace {

constexpr int kGrid = 16;         // wrist angles searched on a (kGrid + 1)² grid over their limits
constexpr int kPasses = 4;        // searches of the wrist angles, each followed by placing the wrist
constexpr double kPlaced = 0.01;  // m: p_t this close to its goal

/// The best posture with the wrist at x by `cost` (smaller is better) over the wrist grid.
template <class Cost>
bool searchWrist(const kinematics::ArmKit& kit, const Vec3& x, Cost cost, ArmVec& q, double& best) noexcept {
  const kinematics::CanonicalMatch match = kit.postures().nearest(x);
  if (!match.ok()) return false;
  const ArmVec& ref = kit.postures().postures()[static_cast<std::size_t>(match.index)].q;
  const body::ArmModel& arm = kit.arm();
  const ArmVec lo = arm.lowerLimits(), hi = arm.upperLimits();
  best = 1e9;
  bool found = false;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const Vec2 w(lo[4] + (hi[4] - lo[4]) * i / kGrid, lo[5] + (hi[5] - lo[5]) * j / kGrid);
      const kinematics::IkSolution sol = kit.ik().solveWithinLimits(x, match.phi, w, ref);
      if (!sol.reachable() || !sol.withinLimits()) continue;
      const double c = cost(arm.handPose(sol.q));
      if (c < best) {
        best = c;
        q = sol.q;
        found = true;
      }
    }
  }
  return found;
}

double angleBetween(const Vec3& a, const Vec3& b) noexcept {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

bool planHolderPosture(const kinematics::ArmKit& kit, const Vec3& wrist_W, const Vec3& axis_H, const Vec3& dir_W,
                       ArmVec& q, double& error) noexcept {
  if (!wrist_W.allFinite() || !axis_H.allFinite() || !dir_W.allFinite() || !(axis_H.norm() > 1e-6) ||
      !(dir_W.norm() > 1e-6))
    return false;
  // TipPose's role (§10.1: "TipPoseR poses the object at a canonical location"): the axis along dir_W.
  return searchWrist(
      kit, wrist_W, [&](const Iso3& T) { return angleBetween(T.linear() * axis_H, dir_W); }, q, error);
}

bool planReceiverPosture(const kinematics::ArmKit& kit, const Vec3& palm_point_H, const Vec3& palm_W,
                         const Vec3& axis_W, ArmVec& q, double& error) noexcept {
  if (!palm_point_H.allFinite() || !palm_W.allFinite() || !axis_W.allFinite() || !(axis_W.norm() > 1e-6)) return false;
  const Vec3 a = axis_W.normalized();
  // The palm normal +x_H straight down onto the object, the fingers +z_H across its axis (ours).
  const auto cost = [&](const Iso3& T) {
    const Vec3 x_H = T.linear().col(0), z_H = T.linear().col(2);
    return angleBetween(x_H, -Vec3::UnitZ()) + std::asin(std::min(1.0, std::abs(z_H.dot(a))));
  };
  Vec3 x = palm_W + Vec3(0.0, 0.0, palm_point_H.x());  // the wrist above p_t (first guess)
  for (int pass = 0; pass < kPasses; ++pass) {
    ArmVec qs;
    double e = 0.0;
    if (!searchWrist(kit, x, cost, qs, e)) return false;
    // The wrist angles found, with the wrist moved so that p_t lands on palm_W.
    for (int k = 0; k < kPasses; ++k) {
      x += palm_W - kit.arm().handPose(qs) * palm_point_H;
      const kinematics::CanonicalMatch match = kit.postures().nearest(x);
      if (!match.ok()) return false;
      const kinematics::IkSolution sol = kit.ik().solveWithinLimits(
          x, match.phi, qs.tail<2>(), kit.postures().postures()[static_cast<std::size_t>(match.index)].q);
      if (!sol.reachable() || !sol.withinLimits()) break;
      qs = sol.q;
      if ((kit.arm().handPose(qs) * palm_point_H - palm_W).norm() < kPlaced) {
        q = qs;
        error = cost(kit.arm().handPose(q));
        return true;
      }
    }
  }
  return false;
}

}  // namespace domo::skills
