#pragma once
// Lens-distortion correction (thesis §4.1.1: "the lens distortion is corrected in real-time using
// the undistort method in the Intel OpenCV computer vision library"). The pinhole model of
// pinhole_camera.hpp holds for the corrected images. Distortion follows OpenCV's model with
// coefficients (k1, k2, p1, p2, k3) in CameraIntrinsics::distortion.
#include <opencv2/core/mat.hpp>

#include "domo/core/types.hpp"
#include "domo/vision/pinhole_camera.hpp"

namespace domo::vision {

/// The 3×3 camera matrix K of the intrinsics (OpenCV layout, CV_64F).
cv::Mat cameraMatrix(const CameraIntrinsics& cam);

/// An undistorted copy of a raw camera image (cv::undistort), same size and type.
cv::Mat undistortImage(const cv::Mat& raw, const CameraIntrinsics& cam);

/// The undistorted pixel of a raw (distorted) pixel (cv::undistortPoints, back in pixels of K).
Vec2 undistortPixel(const Vec2& raw_pixel, const CameraIntrinsics& cam);

/// The raw (distorted) pixel at which the camera sees the ideal pinhole pixel: the forward model
/// x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + [2 p1 x y + p2 (r² + 2x²), p1 (r² + 2y²) + 2 p2 x y] in
/// normalised coordinates.
Vec2 distortPixel(const Vec2& ideal_pixel, const CameraIntrinsics& cam);

/// Undistortion for a stream of frames: the remapping tables are computed once at construction
/// (cv::initUndistortRectifyMap), so apply() costs one cv::remap into dst (reused when it already
/// has the right size and type; cv::remap itself makes a couple of small allocations per call).
class Undistorter {
 public:
  explicit Undistorter(const CameraIntrinsics& cam);

  const CameraIntrinsics& intrinsics() const noexcept { return cam_; }

  /// Writes the undistorted image into dst. Throws std::invalid_argument if src is empty or not the
  /// size of the intrinsics.
  void apply(const cv::Mat& src, cv::Mat& dst) const;

 private:
  CameraIntrinsics cam_;
  cv::Mat map1_, map2_;
};

}  // namespace domo::vision
