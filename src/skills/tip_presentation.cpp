// The presentation posture of TipUse (tip_presentation.hpp).
#include "domo/skills/tip_presentation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "domo/kinematics/canonical_postures.hpp"

namespace domo::skills {

void TipPresentationParams::validate() const {
  if (!(min_depth > 0.0)) throw std::invalid_argument("TipPresentationParams.min_depth: must be > 0");
  if (!(fov_margin > 0.0 && fov_margin <= 1.0))
    throw std::invalid_argument("TipPresentationParams.fov_margin: must be in (0, 1]");
  if (!(wrist_clearance >= 0.0)) throw std::invalid_argument("TipPresentationParams.wrist_clearance: must be >= 0");
  if (!(azimuth_max >= azimuth_min) || !(elevation_max >= elevation_min))
    throw std::invalid_argument("TipPresentationParams: empty direction range");
  if (directions < 1 || wrist_steps < 1) throw std::invalid_argument("TipPresentationParams: grid sizes must be >= 1");
}

TipPresentation presentTip(const kinematics::ArmKit& kit, const Vec3& eye_W, const vision::CameraIntrinsics& camera,
                           const Vec3& x_q_H, const TipPresentationParams& p) noexcept {
  TipPresentation best;
  if (!x_q_H.allFinite() || !eye_W.allFinite() || !(camera.f > 0.0)) return best;
  const body::ArmModel& arm = kit.arm();
  // §9.5.4: z_c = ‖x_q‖ f / u, u half the image width.
  const double z_c = std::max(p.min_depth, x_q_H.norm() * camera.f / (0.5 * camera.width));
  const double half_fov = std::atan(0.5 * std::min(camera.width, camera.height) / camera.f);
  const Vec3 mid_H = 0.5 * x_q_H;
  const ArmVec lo = arm.lowerLimits(), hi = arm.upperLimits();
  double best_score = -1e9;
  for (int a = 0; a < p.directions; ++a) {
    for (int e = 0; e < p.directions; ++e) {
      const double az =
          p.directions > 1 ? p.azimuth_min + (p.azimuth_max - p.azimuth_min) * a / (p.directions - 1) : p.azimuth_min;
      const double el = p.directions > 1
                            ? p.elevation_min + (p.elevation_max - p.elevation_min) * e / (p.directions - 1)
                            : p.elevation_min;
      const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      for (int i = 0; i < p.wrist_steps; ++i) {
        for (int j = 0; j < p.wrist_steps; ++j) {
          const double w0 =
              lo[4] + p.wrist_clearance +
              (hi[4] - lo[4] - 2 * p.wrist_clearance) * (p.wrist_steps > 1 ? double(i) / (p.wrist_steps - 1) : 0.5);
          const double w1 =
              lo[5] + p.wrist_clearance +
              (hi[5] - lo[5] - 2 * p.wrist_clearance) * (p.wrist_steps > 1 ? double(j) / (p.wrist_steps - 1) : 0.5);
          // The object's midpoint goes to eye + z_c dir; the wrist is placed from the hand's orientation
          // at these wrist angles, found by one fixed-point step from the wrist at that point.
          Vec3 wrist_W = eye_W + z_c * dir;
          kinematics::IkSolution sol;
          for (int it = 0; it < 2; ++it) {
            sol = kinematics::solveAtNearestPosture(kit.ik(), kit.postures(), wrist_W, Vec2(w0, w1));
            if (!sol.ok()) break;
            const Iso3 T = arm.handPose(sol.q);
            wrist_W += (eye_W + z_c * dir) - T * mid_H;
          }
          if (!sol.ok() || !sol.withinLimits()) continue;
          const Iso3 T = arm.handPose(sol.q);
          const Vec3 tip = T * x_q_H, hand = T.translation(), mid = T * mid_H;
          const Vec3 v = (mid - eye_W).normalized();
          const auto inView = [&](const Vec3& x) {
            const Vec3 r = x - eye_W;
            return r.dot(v) > 0.1 && std::acos(std::clamp(r.normalized().dot(v), -1.0, 1.0)) < p.fov_margin * half_fov;
          };
          if (!inView(tip) || !inView(hand)) continue;
          const double depth = (mid - eye_W).norm();
          const double broadside = (tip - hand).normalized().cross(v).norm();
          const double score = -std::abs(broadside - p.broadside) - 2.0 * std::abs(depth - z_c);
          if (score > best_score) {
            best_score = score;
            best.ok = true;
            best.q = sol.q;
            best.watch_H = mid_H;
            best.depth = depth;
            best.broadside = broadside;
          }
        }
      }
    }
  }
  return best;
}

}  // namespace domo::skills
