#pragma once
// Helpers of the eye camera tests: a scene of coloured marker spheres at known world points, the
// centroid of a marker's colour in an image and noise-free render parameters.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "domo/core/types.hpp"
#include "domo/sim/scenario.hpp"
#include "domo/sim/sim_params.hpp"

namespace domo::sim::test {

struct Marker {
  Vec3 p;
  cv::Vec3b bgr;  // pure colour of the marker
};

inline std::string markerJson(const std::vector<Marker>& ms) {
  std::string s = "[";
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const Marker& m = ms[i];
    s += (i ? "," : "") + std::string("{\"name\":\"m") + std::to_string(i) + "\",\"radius\":0.008,\"position\":[" +
         std::to_string(m.p.x()) + "," + std::to_string(m.p.y()) + "," + std::to_string(m.p.z()) + "],\"color\":[" +
         std::to_string(m.bgr[2] / 255.0) + "," + std::to_string(m.bgr[1] / 255.0) + "," +
         std::to_string(m.bgr[0] / 255.0) + "]}";
  }
  return s + "]";
}

/// Centroid of the pixels within `tol` (per channel) of colour c; nullopt if fewer than 3.
inline std::optional<Vec2> centroid(const cv::Mat& img, const cv::Vec3b& c, int tol = 60) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c[0]) < tol && std::abs(p[1] - c[1]) < tol && std::abs(p[2] - c[2]) < tol) {
        sx += x;
        sy += y;
        n += 1;
      }
    }
  }
  if (n < 3) return std::nullopt;
  return Vec2(sx / n, sy / n);
}

inline Scenario markerScene(const std::vector<Marker>& ms) {
  return parseScenario(std::string(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
     "background": {"clutter": false}, "markers": )") +
                       markerJson(ms) + "}");
}

inline const std::vector<Marker> kMarkers = {
    {Vec3(1.0, 0.0, 0.66), cv::Vec3b(0, 0, 255)},    {Vec3(1.2, 0.25, 0.8), cv::Vec3b(0, 255, 0)},
    {Vec3(0.8, -0.2, 0.5), cv::Vec3b(255, 0, 0)},    {Vec3(1.5, -0.4, 0.9), cv::Vec3b(0, 255, 255)},
    {Vec3(0.9, 0.25, 0.45), cv::Vec3b(255, 0, 255)}, {Vec3(1.1, -0.05, 0.75), cv::Vec3b(255, 255, 0)},
};

inline SimParams renderParams(int w, int h) {
  SimParams p;
  p.image_width = w;
  p.image_height = h;
  p.image_noise_stddev = 0.0;
  return p;
}

}  // namespace domo::sim::test
