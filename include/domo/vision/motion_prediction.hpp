#pragma once
// Kinematic predictions of image motion for the visual motion model (thesis §6.1.2): A_ego from
// the camera's rotation between two frames (Eq. 6.3, the rotation-only, weak-perspective form of
// Eq. 6.2) and A_hand from the projected motion of a point on the hand. Both are 2×3 affine maps
// of Eq. 6.1 taking a pixel of image I1 to image I2, in the pixel coordinates k' of §4.1.1 (origin
// at the upper-left pixel).
#include <optional>

#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::vision {

/// Applies a 2×3 affine map to a pixel: Eq. 6.1 (§6.1.1).
inline Vec2 applyAffine(const Mat23& A, const Vec2& p) noexcept { return A.leftCols<2>() * p + A.col(2); }

/// The identity motion.
inline Mat23 identityAffine() noexcept {
  Mat23 A;
  A << 1, 0, 0, 0, 1, 0;
  return A;
}

/// A map written relative to the principal point (the thesis's k = k' − [u_c, v_c]) expressed in
/// pixel coordinates k': A' = T A T⁻¹ with T the shift by [u_c, v_c].
inline Mat23 centredToPixel(const Mat23& A_centred, double uc, double vc) noexcept {
  Mat23 A = A_centred;
  const Vec2 c(uc, vc);
  A.col(2) = A_centred.col(2) + c - A_centred.leftCols<2>() * c;
  return A;
}

/// Mean endpoint distance (px) between two affine maps over a grid of pixels covering the image:
/// the accuracy measure of the motion-model tests and benchmarks.
inline double affineEndpointError(const Mat23& A, const Mat23& B, int width, int height, int step = 4) {
  double sum = 0.0;
  int n = 0;
  for (int v = 0; v < height; v += step) {
    for (int u = 0; u < width; u += step) {
      const Vec2 p(u, v);
      sum += (applyAffine(A, p) - applyAffine(B, p)).norm();
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

/// A_ego of Eq. 6.3: the image motion of a stationary, distant scene seen by a camera that moved by
/// T_C2_C1 (the pose of {C1} in {C2}; C2_T_C1 = C2_T_W · W_T_C1). With the weak-perspective
/// approximation z2 ≈ z1 and the translation neglected, k2 ≈ R₂ₓ₂ k1 + f [r3, r6]ᵀ, where R₂ₓ₂ is the
/// upper-left block and [r3, r6] the upper part of the last column of R = C2_R_C1. Returned in pixel
/// coordinates of the camera with intrinsics cam.
inline Mat23 egoMotionPrediction(const Iso3& T_C2_C1, const CameraIntrinsics& cam) noexcept {
  const Mat3 R = T_C2_C1.linear();
  Mat23 A;  // Eq. 6.3 (§6.1.2), relative to the principal point
  A << R(0, 0), R(0, 1), cam.f * R(0, 2), R(1, 0), R(1, 1), cam.f * R(1, 2);
  return centredToPixel(A, cam.uc, cam.vc);
}

/// A_ego from the camera poses in the world at the capture of I1 and I2 (§6.1.2: C2_T_C1 =
/// C2_T_W W_T_C1; identity when the head did not move).
inline Mat23 egoMotionPrediction(const Iso3& T_W_C1, const Iso3& T_W_C2, const CameraIntrinsics& cam) noexcept {
  // Eq. 6.2 (§6.1.2): the camera motion C2_T_C1 it applies to a stationary point; Eq. 6.3 keeps its rotation.
  return egoMotionPrediction(Iso3(T_W_C2.inverse() * T_W_C1), cam);
}

/// A_hand of §6.1.2: a point of interest x_H on the hand (a fingertip, the tip of a grasped object)
/// seen at p_C1 = C1_T_H x_H and p_C2 = C2_T_H x_H. Rotation is ignored, so A_hand is the translation
/// [I | k2 − k1] of its projection. (The thesis prints the last column as (1/f)(x2/z2 − x1/z1);
/// the pixel displacement is f (x2/z2 − x1/z1), which is what is used.) nullopt if either point is
/// not in front of the camera.
inline std::optional<Mat23> handMotionPrediction(const Vec3& p_C1, const Vec3& p_C2,
                                                 const CameraIntrinsics& cam) noexcept {
  if (!(p_C1.z() > 1e-9) || !(p_C2.z() > 1e-9) || !p_C1.allFinite() || !p_C2.allFinite()) {
    return std::nullopt;
  }
  Mat23 A = identityAffine();
  A.col(2) = cam.f * (p_C2.head<2>() / p_C2.z() - p_C1.head<2>() / p_C1.z());
  return A;
}

/// What the kinematic model predicts for the next estimate (§6.1.2).
struct MotionPrediction {
  enum class Kind {
    none,  // search windows centred at the edge's own pixel (§6.1.1)
    ego,   // windows centred by A_ego; edges weighted by their distance from the fitted A
    hand,  // windows centred by A_hand; weights inverted, M_hand = max(0, k − M) with M from A_hand
  };
  Kind kind = Kind::none;
  Mat23 A = identityAffine();  // the predicted motion prev → next, pixels

  static MotionPrediction ego(const Mat23& A_ego) { return MotionPrediction{Kind::ego, A_ego}; }
  static MotionPrediction hand(const Mat23& A_hand) { return MotionPrediction{Kind::hand, A_hand}; }
};

}  // namespace domo::vision
