// The synthetic sequences are ground truth for the other tests, so their truth is checked here
// independently: the next frame is the previous one moved by the stated motion.
#include "domo/vision/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "domo/vision/motion_prediction.hpp"

namespace domo::vision {
namespace {

namespace syn = synthetic;

double meanAbs(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d, mask)[0];
}

TEST(SyntheticScene, AffinePairMovesTheBackgroundByTheStatedMotion) {
  const cv::Size size(160, 120);
  Mat23 A;
  A << 1.01, -0.02, 1.3, 0.02, 1.01, -0.8;
  syn::MovingDisc disc;
  disc.centre = Vec2(100, 50);
  disc.radius = 15;
  disc.motion = identityAffine();
  disc.motion.col(2) = Vec2(-3, 2);
  const syn::AffinePair pair = syn::makeAffinePair(size, A, {disc}, 0.0, 1);
  ASSERT_EQ(pair.disc_prev.size(), 1u);
  // Warp prev by A and compare with next away from the disc and the borders.
  cv::Mat Acv(2, 3, CV_64F), warped;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) Acv.at<double>(r, c) = A(r, c);
  }
  cv::warpAffine(pair.prev, warped, Acv, size, cv::INTER_CUBIC);
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(10, 10, size.width - 20, size.height - 20)).setTo(255);
  cv::Mat disc_any = pair.disc_next[0].clone();
  cv::dilate(disc_any, disc_any, cv::Mat(), cv::Point(-1, -1), 6);
  mask.setTo(0, disc_any);
  EXPECT_LT(meanAbs(warped, pair.next, mask), 2.0);
  // A wrong motion is far worse, so the check can fail.
  Acv.at<double>(0, 2) += 1.0;
  cv::warpAffine(pair.prev, warped, Acv, size, cv::INTER_CUBIC);
  EXPECT_GT(meanAbs(warped, pair.next, mask), 5.0);
  // The disc masks have the disc's area and move by its motion.
  EXPECT_NEAR(cv::countNonZero(pair.disc_prev[0]), M_PI * 15 * 15, 40);
  const cv::Moments m1 = cv::moments(pair.disc_prev[0], true), m2 = cv::moments(pair.disc_next[0], true);
  EXPECT_NEAR(m1.m10 / m1.m00, 100, 0.3);
  EXPECT_NEAR(m2.m10 / m2.m00 - m1.m10 / m1.m00, -3, 0.3);
  EXPECT_NEAR(m2.m01 / m2.m00 - m1.m01 / m1.m00, 2, 0.3);
}

TEST(SyntheticScene, PanoramaViewsDifferByTheRotationHomography) {
  const CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);
  syn::PanoramaCamera world(cam, 2);
  const Mat3 R1 = Mat3::Identity();
  const Mat3 R2 = Eigen::AngleAxisd(0.06, Vec3(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const cv::Mat v1 = world.view(R1), v2 = world.view(R2);
  const Mat3 H = world.backgroundMotion(R1, R2);
  cv::Mat Hcv(3, 3, CV_64F), warped;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  }
  cv::warpPerspective(v1, warped, Hcv, v1.size(), cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat valid(v1.size(), CV_8UC1, cv::Scalar(255)), vw;
  cv::warpPerspective(valid, vw, Hcv, v1.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(vw, vw, cv::Mat(), cv::Point(-1, -1), 4);
  EXPECT_LT(meanAbs(warped, v2, vw), 2.0);
  EXPECT_GT(cv::countNonZero(vw), v1.total() / 2);
}

TEST(SyntheticScene, CirclesAreInsideAndApart) {
  const syn::CircleScene s = syn::makeCircleScene(cv::Size(160, 120), {2, 5, 10, 20}, 50, 1.0, 3);
  ASSERT_EQ(s.circles.size(), 4u);
  for (std::size_t i = 0; i < s.circles.size(); ++i) {
    const syn::Circle& c = s.circles[i];
    EXPECT_GE(c.centre.x() - c.radius, 0.0);
    EXPECT_LE(c.centre.y() + c.radius, 120.0);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GT((c.centre - s.circles[j].centre).norm(), c.radius + s.circles[j].radius);
    }
  }
  EXPECT_THROW(syn::makeCircleScene(cv::Size(40, 30), {30}, 0, 0.0, 1), std::invalid_argument);
}

TEST(SyntheticScene, BestAffineOfAnAffineHomographyIsItself) {
  Mat23 A;
  A << 0.98, 0.05, 3.0, -0.04, 1.02, -2.0;
  EXPECT_TRUE(syn::bestAffine(syn::homography(A), 160, 120).isApprox(A, 1e-9));
}

TEST(SyntheticScene, SameSeedSameFrames) {
  const auto a = syn::makeAffinePair(cv::Size(80, 60), identityAffine(), {}, 2.0, 9);
  const auto b = syn::makeAffinePair(cv::Size(80, 60), identityAffine(), {}, 2.0, 9);
  EXPECT_EQ(cv::norm(a.prev, b.prev, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.next, b.next, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace domo::vision
