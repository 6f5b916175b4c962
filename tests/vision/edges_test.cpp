#include "domo/vision/edges.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::vision {
namespace {

cv::Mat texture(cv::Size size, std::uint64_t seed) {
  Rng rng(seed);
  return synthetic::randomTexture(size, rng, 300, 1.0);
}

TEST(CannyEdgeDetector, SobelMatchesOpenCvOnTheInterior) {
  const cv::Mat img = texture(cv::Size(160, 120), 1);
  CannyEdgeDetector canny;
  ASSERT_EQ(canny.detect(img), Status::ok);
  cv::Mat dx, dy;
  cv::Sobel(img, dx, CV_16S, 1, 0, 3);
  cv::Sobel(img, dy, CV_16S, 0, 1, 3);
  const cv::Rect inner(1, 1, img.cols - 2, img.rows - 2);
  EXPECT_EQ(cv::countNonZero(canny.gradientX()(inner) != dx(inner)), 0);
  EXPECT_EQ(cv::countNonZero(canny.gradientY()(inner) != dy(inner)), 0);
}

TEST(CannyEdgeDetector, AgreesWithCvCanny) {
  for (std::uint64_t seed : {2u, 3u, 4u}) {
    const cv::Mat img = texture(cv::Size(320, 240), seed);
    CannyEdgeDetector canny(CannyParams{50, 150});
    ASSERT_EQ(canny.detect(img), Status::ok);
    cv::Mat ref;
    cv::Canny(img, ref, 50, 150);
    // Away from the border (where OpenCV replicates pixels and we do not) the maps agree.
    const cv::Rect inner(3, 3, img.cols - 6, img.rows - 6);
    const cv::Mat ours = canny.edgeMap()(inner), theirs = ref(inner);
    const double uni = cv::countNonZero(ours | theirs), inter = cv::countNonZero(ours & theirs);
    ASSERT_GT(uni, 1000);
    EXPECT_GT(inter / uni, 0.99) << "seed " << seed;
    // The edge list is the edge map in raster order.
    EXPECT_EQ(int(canny.edges().size()), cv::countNonZero(canny.edgeMap()));
    for (std::size_t i = 1; i < canny.edges().size(); ++i) {
      const EdgePixel& a = canny.edges()[i - 1];
      const EdgePixel& b = canny.edges()[i];
      ASSERT_TRUE(a.v < b.v || (a.v == b.v && a.u < b.u));
    }
  }
}

TEST(CannyEdgeDetector, StepEdgeIsOnePixelWideAndCarriesItsGradient) {
  cv::Mat img(40, 40, CV_8UC1, cv::Scalar(50));
  img.colRange(20, 40).setTo(200);  // vertical step between columns 19 and 20
  CannyEdgeDetector canny;
  ASSERT_EQ(canny.detect(img), Status::ok);
  ASSERT_FALSE(canny.edges().empty());
  for (const EdgePixel& e : canny.edges()) {
    EXPECT_TRUE(e.u == 19 || e.u == 20);
    EXPECT_EQ(e.gy, 0);
    EXPECT_EQ(e.gx, 4 * 150);  // Sobel: (1 + 2 + 1) × 150
    // The edge runs along v: θ = ±π/2, represented as −π/2.
    EXPECT_NEAR(edgeOrientation(e.gx, e.gy), -M_PI / 2, 1e-6);
  }
  // One column of edge pixels per row (rows 1-38; the border rows are never edges).
  EXPECT_EQ(int(canny.edges().size()), 38);
}

TEST(CannyEdgeDetector, FlatImageHasNoEdgesAndBadInputIsRejected) {
  CannyEdgeDetector canny;
  EXPECT_EQ(canny.detect(cv::Mat(30, 30, CV_8UC1, cv::Scalar(128))), Status::ok);
  EXPECT_TRUE(canny.edges().empty());
  EXPECT_EQ(canny.detect(cv::Mat()), Status::invalid_input);
  EXPECT_EQ(canny.detect(cv::Mat(30, 30, CV_8UC3, cv::Scalar(1, 2, 3))), Status::invalid_input);
  EXPECT_EQ(canny.detect(cv::Mat(30, 30, CV_16UC1, cv::Scalar(1))), Status::invalid_input);
  EXPECT_EQ(canny.detect(cv::Mat(2, 30, CV_8UC1, cv::Scalar(1))), Status::invalid_input);
  EXPECT_TRUE(canny.edges().empty());
}

TEST(CannyEdgeDetector, DoesNotAllocateAfterTheFirstFrame) {
  const cv::Mat a = texture(cv::Size(160, 120), 5), b = texture(cv::Size(160, 120), 6);
  CannyEdgeDetector canny;
  canny.detect(a);
  domo::test::AllocationCounter count;
  canny.detect(b);
  canny.detect(a);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(EdgeOrientation, FastAtan2IsAccurateEverywhere) {
  double worst = 0;
  for (int i = -200; i <= 200; ++i) {
    for (int j = -200; j <= 200; ++j) {
      if (i == 0 && j == 0) continue;
      const float y = float(i) * 0.37f, x = float(j) * 0.53f;
      worst = std::max(worst, std::abs(double(fastAtan2(y, x)) - std::atan2(double(y), double(x))));
    }
  }
  EXPECT_LT(worst, 2e-5);
  EXPECT_EQ(fastAtan2(0.0f, 0.0f), 0.0f);
}

TEST(EdgeOrientation, IsTheGradientAngleTurnedByNinetyDegrees) {
  // §6.2: θ is the direction of the edge's length, in [-π/2, π/2).
  EXPECT_NEAR(edgeOrientation(0.0f, 1.0f), 0.0f, 1e-6);       // horizontal edge
  EXPECT_NEAR(edgeOrientation(0.0f, -1.0f), 0.0f, 1e-6);      // same edge, opposite contrast
  EXPECT_NEAR(edgeOrientation(1.0f, 1.0f), -M_PI / 4, 2e-5);  // gradient at 45°: edge at −45°
  EXPECT_NEAR(edgeOrientation(-1.0f, 1.0f), M_PI / 4, 2e-5);
  for (int k = 0; k < 360; ++k) {
    const float a = float(k * M_PI / 180);
    const float t = edgeOrientation(std::cos(a), std::sin(a));
    EXPECT_GE(t, -float(M_PI / 2));  // the range in float
    EXPECT_LT(t, float(M_PI / 2));
    // The edge direction is perpendicular to the gradient.
    EXPECT_NEAR(std::cos(t) * std::cos(a) + std::sin(t) * std::sin(a), 0.0, 1e-4);
  }
}

}  // namespace
}  // namespace domo::vision
