#include "support/person_overlay.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace domo::examples {

void drawPersonPercept(cv::Mat& img, const skills::PersonPercept& p, double scale) {
  if (p.face.present) {
    const double w = p.face.width_px * scale;
    const cv::Point c(int(p.face.pixel.x() * scale), int(p.face.pixel.y() * scale));
    cv::rectangle(img, cv::Rect(c.x - int(w / 2), c.y - int(w / 2), int(w), int(w)),
                  p.face.detected ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 200, 255), 1);
  }
  for (int i = 0; i < p.hand_count; ++i) {
    const auto& h = p.hands[std::size_t(i)];
    cv::circle(img, cv::Point(int(h.pixel.x() * scale), int(h.pixel.y() * scale)),
               std::max(2, int(h.radius_px * scale)), cv::Scalar(255, 0, 255), 1);
  }
}

}  // namespace domo::examples
