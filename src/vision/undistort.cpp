#include "domo/vision/undistort.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace domo::vision {

cv::Mat cameraMatrix(const CameraIntrinsics& cam) {
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = cam.f;
  K.at<double>(1, 1) = cam.f;
  K.at<double>(0, 2) = cam.uc;
  K.at<double>(1, 2) = cam.vc;
  return K;
}

namespace {
cv::Mat distortionVector(const CameraIntrinsics& cam) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = cam.distortion[std::size_t(i)];
  return d;
}
}  // namespace

cv::Mat undistortImage(const cv::Mat& raw, const CameraIntrinsics& cam) {
  cam.validate();
  if (raw.empty()) throw std::invalid_argument("undistortImage: the image is empty");
  cv::Mat out;
  cv::undistort(raw, out, cameraMatrix(cam), distortionVector(cam));
  return out;
}

Vec2 undistortPixel(const Vec2& raw_pixel, const CameraIntrinsics& cam) {
  cam.validate();
  const cv::Mat K = cameraMatrix(cam);
  std::vector<cv::Point2d> in{cv::Point2d(raw_pixel.x(), raw_pixel.y())}, out;
  cv::undistortPoints(in, out, K, distortionVector(cam), cv::noArray(), K);
  return Vec2(out[0].x, out[0].y);
}

Vec2 distortPixel(const Vec2& ideal_pixel, const CameraIntrinsics& cam) {
  const auto& d = cam.distortion;
  const double x = (ideal_pixel.x() - cam.uc) / cam.f, y = (ideal_pixel.y() - cam.vc) / cam.f;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  return Vec2(cam.f * xd + cam.uc, cam.f * yd + cam.vc);
}

Undistorter::Undistorter(const CameraIntrinsics& cam) : cam_(cam) {
  cam_.validate();
  const cv::Mat K = cameraMatrix(cam_);
  cv::initUndistortRectifyMap(K, distortionVector(cam_), cv::Mat(), K, cv::Size(cam_.width, cam_.height), CV_16SC2,
                              map1_, map2_);
}

void Undistorter::apply(const cv::Mat& src, cv::Mat& dst) const {
  if (src.empty()) throw std::invalid_argument("Undistorter::apply: the image is empty");
  if (src.cols != cam_.width || src.rows != cam_.height) {
    throw std::invalid_argument("Undistorter::apply: image is " + std::to_string(src.cols) + "x" +
                                std::to_string(src.rows) + ", the intrinsics are for " + std::to_string(cam_.width) +
                                "x" + std::to_string(cam_.height));
  }
  cv::remap(src, dst, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace domo::vision
