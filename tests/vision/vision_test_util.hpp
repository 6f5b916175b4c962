#pragma once
// Shared helpers of the vision tests: scoring salient points and edge weights against masks.
#include <opencv2/imgproc.hpp>

#include "domo/vision/affine_motion.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::vision::test {

/// The mask grown by `px` pixels (edges on an object's outline belong to it).
inline cv::Mat dilate(const cv::Mat& mask, int px) {
  cv::Mat out;
  cv::dilate(mask, out, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * px + 1, 2 * px + 1)));
  return out;
}

/// The prev pixels an object occupies in prev, or will cover in next (the background there is about
/// to be occluded): mask_prev ∪ mask_next ∘ H, with H the background motion prev → next.
inline cv::Mat objectRegionInPrev(const cv::Mat& mask_prev, const cv::Mat& mask_next, const Mat3& H, int grow = 2) {
  cv::Mat Hcv(3, 3, CV_64F), covered;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  }
  cv::warpPerspective(mask_next, covered, Hcv, mask_prev.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP);
  return dilate(mask_prev | covered, grow);
}

/// Mean endpoint distance between an affine map and a homography over the image (grid every 4 px),
/// optionally only over the central region [w/4, 3w/4) × [h/4, 3h/4).
inline double endpointErrorToHomography(const Mat23& A, const Mat3& H, int width, int height, bool central = false) {
  double sum = 0.0;
  int n = 0;
  for (int v = central ? height / 4 : 0; v < (central ? 3 * height / 4 : height); v += 4) {
    for (int u = central ? width / 4 : 0; u < (central ? 3 * width / 4 : width); u += 4) {
      const Vec3 p = H * Vec3(u, v, 1.0);
      sum += (applyAffine(A, Vec2(u, v)) - p.head<2>() / p.z()).norm();
      ++n;
    }
  }
  return sum / n;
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
