#pragma once
// Targets given in an eye image (thesis §9.2.3, Fig. 9-9: the tip traced around a 100-pixel square of
// a 320 × 240 image at a fixed depth of 350 mm from the camera): a pixel and a depth along the optical
// axis become a point in {W} through the camera pose T_W_C, which comes from the forward kinematics of
// the measured head joints (skills::HandEye), never from the simulator's camera.
#include <limits>

#include "domo/core/types.hpp"
#include "domo/robot/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::skills {

/// The point at `depth` (m, along the optical axis) seen at `pixel` (k', §4.1.1), in {W}. NaN for a
/// non-finite input or a depth ≤ 0 (a TipTarget built from it is rejected by the modules).
inline Vec3 pixelDepthTarget(const vision::CameraIntrinsics& k, const Iso3& T_W_C, const Vec2& pixel,
                             double depth) noexcept {
  if (!pixel.allFinite() || !T_W_C.matrix().allFinite() || !std::isfinite(depth) || !(depth > 0.0) || !(k.f > 0.0)) {
    return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const Vec3 p_C((pixel.x() - k.uc) / k.f * depth, (pixel.y() - k.vc) / k.f * depth, depth);
  return T_W_C * p_C;
}

/// The unit direction in {W} from p_W to the camera's focal point (PalmServo's palm normal: the open
/// hand faces the camera, §9.6.1). NaN when p_W is at the focal point or not finite.
inline Vec3 facingCamera(const Iso3& T_W_C, const Vec3& p_W) noexcept {
  const Vec3 d = T_W_C.translation() - p_W;
  if (!d.allFinite() || !(d.norm() > 1e-9)) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  return d.normalized();
}

}  // namespace domo::skills
