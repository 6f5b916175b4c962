// FaceDetector: OpenCV's Viola-Jones cascade on 160 × 120 grey images (thesis §8.1.2).
#include "domo/skills/face_detector.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

namespace domo::skills {

struct FaceDetector::Impl {
  cv::CascadeClassifier cascade;
  cv::Mat normalized;
  std::vector<cv::Rect> rects;
  std::vector<FaceBox> boxes;
};

FaceDetector::FaceDetector(const FaceDetectorParams& params) : params_(params), impl_(std::make_unique<Impl>()) {
  if (!(params_.scale_factor > 1.0)) throw std::invalid_argument("FaceDetectorParams.scale_factor: must be > 1");
  if (params_.min_neighbors < 0) throw std::invalid_argument("FaceDetectorParams.min_neighbors: must be >= 0");
  if (params_.min_size < 1) throw std::invalid_argument("FaceDetectorParams.min_size: must be >= 1");
  if (!impl_->cascade.load(params_.cascade_file)) {
    throw std::runtime_error("FaceDetector: cannot load the cascade " + params_.cascade_file);
  }
}

FaceDetector::~FaceDetector() = default;
FaceDetector::FaceDetector(FaceDetector&&) noexcept = default;
FaceDetector& FaceDetector::operator=(FaceDetector&&) noexcept = default;

const std::vector<FaceBox>& FaceDetector::detect(const cv::Mat& grey) {
  Impl& I = *impl_;
  I.boxes.clear();
  if (grey.empty() || grey.type() != CV_8UC1) return I.boxes;
  const cv::Mat* img = &grey;
  if (params_.normalize) {  // windows with a grey-level deviation ≤ 10 are never evaluated
    cv::normalize(grey, I.normalized, 0, 255, cv::NORM_MINMAX);
    img = &I.normalized;
  }
  I.rects.clear();
  I.cascade.detectMultiScale(*img, I.rects, params_.scale_factor, params_.min_neighbors, 0,
                             cv::Size(params_.min_size, params_.min_size));
  for (const cv::Rect& r : I.rects) {
    I.boxes.push_back(FaceBox{Vec2(r.x + 0.5 * r.width - 0.5, r.y + 0.5 * r.height - 0.5), double(r.width)});
  }
  std::stable_sort(I.boxes.begin(), I.boxes.end(),
                   [](const FaceBox& a, const FaceBox& b) { return a.width > b.width; });
  return I.boxes;
}

}  // namespace domo::skills
