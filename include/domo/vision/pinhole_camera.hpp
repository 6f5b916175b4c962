#pragma once
// The calibrated pinhole camera of thesis §4.1.1 (Fig. 4-2). Frame {C}: origin at the focal point,
// z along the optical axis, x to the right of the image, y down. A point p_C = [x, y, z] projects to
// k = [f x/z, f y/z] relative to the principal point and to k' = k + [u_c, v_c] relative to the
// upper-left pixel. Lens distortion is removed from images beforehand (OpenCV undistort); the
// coefficients are carried here so that the images and the model travel together.
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "domo/core/types.hpp"

namespace domo::vision {

struct CameraIntrinsics {
  double f = 277.1;                    // focal length in pixels (f_x = f_y; square pixels)
  double uc = 159.5;                   // principal point column, pixels from the left edge
  double vc = 119.5;                   // principal point row, pixels from the top edge
  int width = 320;                     // image width, pixels
  int height = 240;                    // image height, pixels
  std::array<double, 5> distortion{};  // OpenCV (k1, k2, p1, p2, k3); zero for a rendered camera

  /// The intrinsics of a camera with vertical field of view fovy (radians), principal point at the
  /// image centre (a MuJoCo camera, for instance).
  static CameraIntrinsics fromFovY(double fovy, int width, int height) {
    CameraIntrinsics c;
    c.width = width;
    c.height = height;
    c.f = 0.5 * height / std::tan(0.5 * fovy);
    c.uc = 0.5 * width - 0.5;
    c.vc = 0.5 * height - 0.5;
    return c;
  }

  /// The same camera at another resolution (e.g. 320x240 → 160x120 with s = 0.5).
  CameraIntrinsics scaled(double s) const {
    CameraIntrinsics c = *this;
    c.f = f * s;
    c.uc = (uc + 0.5) * s - 0.5;
    c.vc = (vc + 0.5) * s - 0.5;
    c.width = static_cast<int>(std::lround(width * s));
    c.height = static_cast<int>(std::lround(height * s));
    return c;
  }

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    if (!(f > 0.0) || !std::isfinite(f)) throw std::invalid_argument("CameraIntrinsics: f must be > 0");
    if (width <= 0 || height <= 0) throw std::invalid_argument("CameraIntrinsics: width and height must be > 0");
    if (!std::isfinite(uc) || !std::isfinite(vc))
      throw std::invalid_argument("CameraIntrinsics: principal point not finite");
  }
};

class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraIntrinsics& k = {}) : k_(k) { k_.validate(); }

  const CameraIntrinsics& intrinsics() const noexcept { return k_; }

  /// Pixel k' of a point in {C} (§4.1.1); nullopt if the point is not in front of the camera.
  std::optional<Vec2> project(const Vec3& p_C) const noexcept {
    if (!(p_C.z() > 1e-9) || !p_C.allFinite()) return std::nullopt;
    return Vec2(k_.f * p_C.x() / p_C.z() + k_.uc, k_.f * p_C.y() / p_C.z() + k_.vc);
  }

  /// Pixel of a world point given the camera pose T_W_C at capture.
  std::optional<Vec2> project(const Iso3& T_W_C, const Vec3& p_W) const noexcept {
    return project(T_W_C.inverse() * p_W);
  }

  /// Projection relative to the principal point, k = [f x/z, f y/z] (the thesis's k).
  std::optional<Vec2> projectCentred(const Vec3& p_C) const noexcept {
    auto k = project(p_C);
    if (k) *k -= Vec2(k_.uc, k_.vc);
    return k;
  }

  /// Unit direction in {C} of the ray through pixel k'.
  Vec3 ray(const Vec2& pixel) const noexcept {
    return Vec3((pixel.x() - k_.uc) / k_.f, (pixel.y() - k_.vc) / k_.f, 1.0).normalized();
  }

  /// The point in {C} at depth z (along the optical axis) seen at pixel k'.
  Vec3 backproject(const Vec2& pixel, double z) const noexcept {
    return Vec3((pixel.x() - k_.uc) / k_.f * z, (pixel.y() - k_.vc) / k_.f * z, z);
  }

  /// Jacobian of project() with respect to p_C (2x3), for p_C.z() > 0.
  Mat23 projectionJacobian(const Vec3& p_C) const noexcept {
    const double iz = 1.0 / p_C.z();
    Mat23 J;
    J << k_.f * iz, 0.0, -k_.f * p_C.x() * iz * iz, 0.0, k_.f * iz, -k_.f * p_C.y() * iz * iz;
    return J;
  }

  bool inImage(const Vec2& pixel, double margin = 0.0) const noexcept {
    return pixel.x() >= -0.5 + margin && pixel.y() >= -0.5 + margin && pixel.x() <= k_.width - 0.5 - margin &&
           pixel.y() <= k_.height - 0.5 - margin;
  }

 private:
  CameraIntrinsics k_;
};

}  // namespace domo::vision
