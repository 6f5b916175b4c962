#pragma once
// FaceDetector: the Viola-Jones face detector of PersonDetect (thesis §8.1.2: "We use the face
// detector of Viola and Jones (2004) provided in OpenCV to detect one or more faces in 160 × 120
// monochrome images at 30Hz"), with OpenCV's stock frontal-face cascade. Before detecting, the
// grey image is stretched to the full 0-255 range (min-max normalisation): OpenCV's cascade skips
// windows whose grey-level deviation is ≤ 10, so dark images lose every face
// (docs/skills.md, PersonDetect). detect() runs OpenCV, which allocates: call it outside
// the Slate tick (PersonDetector does).
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "domo/core/types.hpp"

namespace domo::skills {

struct FaceDetectorParams {
  // OpenCV's stock cascade (alt2: found more small faces at 160×120, docs/skills.md)
  std::string cascade_file = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml";
  double scale_factor = 1.05;  // cascade scale step (1.05 keeps small and rotated faces; docs/skills.md)
  int min_neighbors = 3;       // overlapping detections needed
  int min_size = 12;           // smallest face searched, pixels
  bool normalize = true;       // min-max stretch of the grey image before detecting (docs/skills.md)
};

/// A detected face: the detector's square box.
struct FaceBox {
  Vec2 centre = Vec2::Zero();  // pixels
  double width = 0.0;          // box side, pixels
};

class FaceDetector {
 public:
  /// Loads the cascade; throws std::runtime_error naming the file if it cannot be loaded.
  explicit FaceDetector(const FaceDetectorParams& params = {});
  ~FaceDetector();
  FaceDetector(FaceDetector&&) noexcept;
  FaceDetector& operator=(FaceDetector&&) noexcept;

  /// Faces in a CV_8UC1 image, largest first (empty for an empty image or another type). Allocates.
  const std::vector<FaceBox>& detect(const cv::Mat& grey);

  const FaceDetectorParams& params() const noexcept { return params_; }

 private:
  struct Impl;
  FaceDetectorParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace domo::skills
