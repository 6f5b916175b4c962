#pragma once
// Shared helpers of the vision tests: scoring salient points and edge weights against masks.
#include <opencv2/imgproc.hpp>

#include "domo/vision/affine_motion.hpp"

namespace domo::vision::test {

/// The mask grown by `px` pixels (edges on an object's outline belong to it).
inline cv::Mat dilate(const cv::Mat& mask, int px) {
  cv::Mat out;
  cv::dilate(mask, out, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * px + 1, 2 * px + 1)));
  return out;
}

struct SaliencyScore {
  double precision = 0.0;     // salient points inside the mask / salient points
  double recall = 0.0;        // mask edges weighted above the threshold / mask edges
  double false_rate = 0.0;    // other edges weighted above the threshold / other edges
  double mean_inside = 0.0;   // mean weight of mask edges
  double mean_outside = 0.0;  // mean weight of other edges
  int salient = 0;
};

inline SaliencyScore scoreSaliency(const MotionEstimate& est, const cv::Mat& mask, double threshold) {
  SaliencyScore s;
  int in = 0, out = 0, in_hi = 0, out_hi = 0;
  double win = 0, wout = 0;
  for (const WeightedEdge& e : est.edges) {
    const bool inside = mask.at<std::uint8_t>(int(e.v), int(e.u)) > 0;
    (inside ? in : out)++;
    (inside ? win : wout) += e.weight;
    if (e.weight > threshold) (inside ? in_hi : out_hi)++;
  }
  int good = 0;
  for (const SalientPoint& p : est.salient) {
    good += mask.at<std::uint8_t>(int(p.prev_pixel.y()), int(p.prev_pixel.x())) > 0;
  }
  s.salient = int(est.salient.size());
  s.precision = s.salient ? double(good) / s.salient : 0.0;
  s.recall = in ? double(in_hi) / in : 0.0;
  s.false_rate = out ? double(out_hi) / out : 0.0;
  s.mean_inside = in ? win / in : 0.0;
  s.mean_outside = out ? wout / out : 0.0;
  return s;
}

}  // namespace domo::vision::test
