#include "domo/vision/undistort.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/vision/synthetic_scene.hpp"

namespace domo::vision {
namespace {

CameraIntrinsics distorted() {
  CameraIntrinsics cam;                                    // 320×240, f = 277.1
  cam.distortion = {-0.28, 0.09, 0.0012, -0.0008, -0.01};  // a wide-angle webcam lens
  return cam;
}

TEST(Undistort, ForwardModelMatchesCvProjectPoints) {
  const CameraIntrinsics cam = distorted();
  std::vector<cv::Point3d> rays;
  std::vector<Vec2> ideal;
  for (int v = 0; v < cam.height; v += 20) {
    for (int u = 0; u < cam.width; u += 20) {
      ideal.emplace_back(u, v);
      rays.emplace_back((u - cam.uc) / cam.f, (v - cam.vc) / cam.f, 1.0);
    }
  }
  std::vector<cv::Point2d> projected;
  cv::Mat dist(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = cam.distortion[std::size_t(i)];
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(cam), dist, projected);
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    const Vec2 d = distortPixel(ideal[i], cam);
    EXPECT_NEAR(d.x(), projected[i].x, 1e-9);
    EXPECT_NEAR(d.y(), projected[i].y, 1e-9);
  }
}

TEST(Undistort, PixelRoundTrip) {
  const CameraIntrinsics cam = distorted();
  for (int v = 10; v < cam.height; v += 23) {
    for (int u = 10; u < cam.width; u += 29) {
      const Vec2 p(u + 0.25, v - 0.4);
      const Vec2 back = undistortPixel(distortPixel(p, cam), cam);
      EXPECT_LT((back - p).norm(), 0.02) << p.transpose();
    }
  }
  CameraIntrinsics ideal;  // no distortion: the identity
  EXPECT_LT((undistortPixel(Vec2(12.3, 200.1), ideal) - Vec2(12.3, 200.1)).norm(), 1e-9);
}

TEST(Undistort, RestoresThePinholeImage) {
  const CameraIntrinsics cam = distorted();
  Rng rng(3);
  const cv::Mat ideal = synthetic::randomTexture(cv::Size(cam.width, cam.height), rng, 500, 1.5);
  // The raw image the lens makes: raw(p_d) = ideal(undistort(p_d)).
  std::vector<cv::Point2f> raw_px, ideal_px;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) raw_px.emplace_back(float(u), float(v));
  }
  cv::Mat dist(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = cam.distortion[std::size_t(i)];
  cv::undistortPoints(raw_px, ideal_px, cameraMatrix(cam), dist, cv::noArray(), cameraMatrix(cam));
  cv::Mat mx(cam.height, cam.width, CV_32FC1), my(cam.height, cam.width, CV_32FC1);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      mx.at<float>(v, u) = ideal_px[std::size_t(v * cam.width + u)].x;
      my.at<float>(v, u) = ideal_px[std::size_t(v * cam.width + u)].y;
    }
  }
  cv::Mat raw;
  cv::remap(ideal, raw, mx, my, cv::INTER_LINEAR, cv::BORDER_REFLECT);

  const Undistorter und(cam);
  cv::Mat out;
  und.apply(raw, out);
  const cv::Rect inner(30, 30, cam.width - 60, cam.height - 60);
  auto mad = [&](const cv::Mat& a, const cv::Mat& b) {
    return cv::norm(a(inner), b(inner), cv::NORM_L1) / inner.area();
  };
  EXPECT_GT(mad(raw, ideal), 10.0);  // the lens matters
  EXPECT_LT(mad(out, ideal), 3.0);   // and is undone
  EXPECT_LT(mad(undistortImage(raw, cam), out), 1.0);

  // The pinhole model then holds: a corner of the ideal image is where the camera model puts it.
  const CameraIntrinsics none;
  const Undistorter identity(none);
  cv::Mat same;
  identity.apply(ideal, same);
  EXPECT_LT(cv::norm(same(inner), ideal(inner), cv::NORM_INF), 1.0);
}

TEST(Undistort, RejectsImagesOfTheWrongSize) {
  const Undistorter und(distorted());
  cv::Mat out;
  EXPECT_THROW(und.apply(cv::Mat(), out), std::invalid_argument);
  try {
    und.apply(cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)), out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("160x120"), std::string::npos);
  }
  CameraIntrinsics bad;
  bad.f = -1;
  EXPECT_THROW(Undistorter{bad}, std::invalid_argument);
  EXPECT_THROW(undistortImage(cv::Mat(), distorted()), std::invalid_argument);
}

}  // namespace
}  // namespace domo::vision
