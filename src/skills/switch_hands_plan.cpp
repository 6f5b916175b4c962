// SwitchHands' posture searches (thesis §10.1, Fig. 10-2 D-E): switch_hands.hpp.
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/skills/posture_search.hpp"
#include "domo/skills/switch_hands.hpp"

namespace domo::skills {

using posture_search::angleBetween;
using posture_search::searchWrist;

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
  const Vec3 x = palm_W + Vec3(0.0, 0.0, palm_point_H.x());  // the wrist above p_t (first guess)
  return posture_search::placePoint(kit, palm_point_H, palm_W, x, cost, q, error);
}

}  // namespace domo::skills
