#pragma once
// Canny edges with their orientation (thesis §6.1.1 step 1, §6.2): the edge pixels of a grey image,
// each with its Sobel gradient, so that the visual motion model and InterestRegions share one pass.
//
// The detector is the standard Canny (1986) as OpenCV implements it: 3×3 Sobel, L1 gradient
// magnitude |gx| + |gy|, non-maximum suppression in four directions, hysteresis between two
// thresholds with 8-connectivity. Buffers are sized on the first frame of a given size; after that
// detect() never allocates (cv::Canny does, and runs threads).
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "domo/core/status.hpp"

namespace domo::vision {

/// One edge pixel and its 3×3 Sobel gradient (grey levels × 8 per pixel).
struct EdgePixel {
  std::int16_t u = 0;   // column, pixels from the left edge
  std::int16_t v = 0;   // row, pixels from the top edge
  std::int16_t gx = 0;  // Sobel derivative along u
  std::int16_t gy = 0;  // Sobel derivative along v
};

/// An edge as InterestRegions consumes it (§6.2): location x_i, orientation θ_i, weight w_i.
struct WeightedEdge {
  float u = 0.0f;       // column of the edge pixel, pixels
  float v = 0.0f;       // row of the edge pixel, pixels
  float theta = 0.0f;   // direction of the edge's length, radians in [-π/2, π/2) (§6.2)
  float weight = 1.0f;  // w_i: motion weight (Mahalanobis distance, px) or 1 on a single image
};

/// atan2(y, x) in (-π, π] to within 2e-5 rad (a minimax polynomial on [0, 1]); 0 for (0, 0).
inline float fastAtan2(float y, float x) noexcept {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  if (mx == 0.0f) return 0.0f;
  const float z = mn / mx, z2 = z * z;
  float a = z * (0.9998660f + z2 * (-0.3302995f + z2 * (0.1801410f + z2 * (-0.0851330f + z2 * 0.0208351f))));
  if (ay > ax) a = static_cast<float>(M_PI / 2) - a;
  if (x < 0.0f) a = static_cast<float>(M_PI) - a;
  return y < 0.0f ? -a : a;
}

/// θ of §6.2 from a gradient: the edge runs perpendicular to (gx, gy); result in [-π/2, π/2).
inline float edgeOrientation(float gx, float gy) noexcept {
  float t = fastAtan2(gy, gx) + static_cast<float>(M_PI / 2);  // gradient angle + 90°
  while (t >= static_cast<float>(M_PI / 2)) t -= static_cast<float>(M_PI);
  while (t < -static_cast<float>(M_PI / 2)) t += static_cast<float>(M_PI);
  return t;
}

struct CannyParams {
  double low_threshold = 50.0;    // hysteresis low threshold on |gx| + |gy| (Sobel units)
  double high_threshold = 150.0;  // pixels above this start an edge; Canny(50, 150) as the peers
};

class CannyEdgeDetector {
 public:
  explicit CannyEdgeDetector(const CannyParams& params = {});

  const CannyParams& params() const noexcept { return params_; }

  /// Finds the edges of an 8-bit single-channel image. Returns Status::invalid_input (and leaves
  /// no edges) for an empty image, another pixel type or an image smaller than 3×3; ok otherwise,
  /// even with no edges. Pixels on the 1-pixel border are never edges.
  Status detect(const cv::Mat& gray);

  /// 255 at edge pixels, 0 elsewhere (CV_8UC1, the size of the last image).
  const cv::Mat& edgeMap() const noexcept { return edge_map_; }
  /// The edge pixels in raster order.
  const std::vector<EdgePixel>& edges() const noexcept { return edges_; }
  /// Sobel derivatives of the last image (CV_16SC1; zero on the border).
  const cv::Mat& gradientX() const noexcept { return gx_; }
  const cv::Mat& gradientY() const noexcept { return gy_; }

 private:
  void resize(int width, int height);

  CannyParams params_;
  cv::Mat gx_, gy_, edge_map_;
  std::vector<std::int32_t> mag_;    // (width + 2) × 3 rolling rows of magnitudes
  std::vector<std::uint8_t> state_;  // (width + 2) × (height + 2): 0 candidate, 1 not edge, 2 edge
  std::vector<std::int32_t> stack_;  // hysteresis stack, capacity width × height
  std::vector<EdgePixel> edges_;
  int width_ = 0, height_ = 0;
};

}  // namespace domo::vision
