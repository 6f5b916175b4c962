#include "domo/vision/interest_regions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.hpp"
#include "domo/vision/affine_motion.hpp"
#include "domo/vision/synthetic_scene.hpp"

namespace domo::vision {
namespace {

namespace syn = synthetic;

TEST(InterestRegions, ScalesAndBinLengthsFollowTheThesis) {
  InterestRegions ir;
  ir.detect(std::vector<WeightedEdge>{}, cv::Size(160, 120));
  ASSERT_EQ(ir.scaleCount(), 8);
  EXPECT_NEAR(ir.radius(0), 2.0, 1e-12);  // 8 scales from 2 to 30 px at 160×120 (§6.2)
  EXPECT_NEAR(ir.radius(7), 30.0, 1e-12);
  for (int s = 1; s < 8; ++s) EXPECT_NEAR(ir.radius(s) / ir.radius(s - 1), std::pow(15.0, 1.0 / 7), 1e-12);
  for (int s = 0; s < 8; ++s) EXPECT_EQ(ir.binLength(s), std::max(1, int(std::lround(ir.radius(s) / 4))));
  EXPECT_EQ(ir.binLength(7), 8);
  ir.detect(std::vector<WeightedEdge>{}, cv::Size(320, 240));  // scaled for 320×240
  EXPECT_NEAR(ir.radius(0), 4.0, 1e-12);
  EXPECT_NEAR(ir.radius(7), 60.0, 1e-12);
  EXPECT_EQ(ir.map(7).cols, int(std::lround(319.0 / ir.binLength(7))) + 1);
}

// Eq. 6.4 for one edge: at scale s its two votes land in bins round((x ± r_s n) / l_s), where n is
// the normal of its (quantised) orientation, and smoothing spreads each into a Gaussian whose peak
// is g0² · w / (2π r_s).
TEST(InterestRegions, OneEdgeVotesTwiceAtEveryScale) {
  InterestRegionParams p;
  p.max_regions = 100;
  InterestRegions ir(p);
  const float theta = float(M_PI / 64);  // the centre of orientation bin 16
  const float w = 2.5f;
  ir.detect({WeightedEdge{80.0f, 60.0f, theta, w}}, cv::Size(160, 120));
  double g[5], sum = 0;
  for (int k = -2; k <= 2; ++k) sum += g[k + 2] = std::exp(-0.5 * k * k);
  const double g0 = g[2] / sum;
  for (int s = 0; s < ir.scaleCount(); ++s) {
    const double r = ir.radius(s);
    const int l = ir.binLength(s);
    const cv::Mat m = ir.map(s);
    const double nx = std::cos(theta + M_PI / 2), ny = std::sin(theta + M_PI / 2);
    for (int sign : {-1, 1}) {
      // Eq. 6.4 (the implementation rounds the vote to a pixel first; identical for l_s = 1).
      const int bx = int(std::lround((80.0 + sign * std::lround(r * nx)) / l));
      const int by = int(std::lround((60.0 + sign * std::lround(r * ny)) / l));
      if (l == 1) {
        EXPECT_EQ(bx, int(std::lround(80.0 + sign * r * nx)));
        EXPECT_EQ(by, int(std::lround(60.0 + sign * r * ny)));
      }
      ASSERT_TRUE(by >= 0 && by < m.rows && bx >= 0 && bx < m.cols) << "scale " << s;
      EXPECT_NEAR(m.at<float>(by, bx), g0 * g0 * w / (2 * M_PI * r), 1e-6) << "scale " << s;
      double mx = 0;
      cv::minMaxLoc(m(cv::Rect(std::max(0, bx - 2), std::max(0, by - 2), 5, 5)), nullptr, &mx);
      EXPECT_NEAR(mx, m.at<float>(by, bx), 1e-9) << "the vote's bin is the local peak, scale " << s;
    }
    double total = cv::sum(m)[0];
    EXPECT_NEAR(total, 2 * w / (2 * M_PI * r), 1e-5) << "two votes of weight w at scale " << s;
  }
}

TEST(InterestRegions, FindsAnIsolatedCircleAtItsCentreAndRadius) {
  for (double r : {3.0, 7.0, 12.0, 25.0}) {
    const syn::CircleScene scene = syn::makeCircleScene(cv::Size(160, 120), {r}, 0, 1.0, 3 + int(r));
    InterestRegions ir;
    const auto& regions = ir.detect(scene.image);
    ASSERT_FALSE(regions.empty());
    const InterestRegion& top = regions.front();
    const syn::Circle& c = scene.circles[0];
    EXPECT_LT((top.centre - c.centre).norm(), std::max(0.75, 0.1 * r)) << "r = " << r;
    EXPECT_NEAR(top.radius / r, 1.0, 0.2) << "r = " << r;
  }
}

struct Recall {
  int circles = 0, found = 0, small = 0, small_found = 0;
  double centre_error = 0, radius_error = 0;  // means over found circles, px and relative
};

// A circle is found if a region's centre is within max(2 px, 0.3 r) and its radius within 1.5×.
Recall score(const std::vector<InterestRegion>& regions, const std::vector<syn::Circle>& circles, double k) {
  Recall out;
  for (const syn::Circle& c : circles) {
    const InterestRegion* best = nullptr;
    for (const InterestRegion& r : regions) {
      const double d = (r.centre - c.centre).norm();
      if (d <= std::max(2.0 * k, 0.3 * c.radius) && r.radius < 1.5 * c.radius && r.radius > c.radius / 1.5) {
        if (!best || d < (best->centre - c.centre).norm()) best = &r;
      }
    }
    ++out.circles;
    const bool small = c.radius <= 10 * k;
    out.small += small;
    if (best) {
      ++out.found;
      out.small_found += small;
      out.centre_error += (best->centre - c.centre).norm();
      out.radius_error += std::abs(best->radius - c.radius) / c.radius;
    }
  }
  return out;
}

void checkRecall(cv::Size size) {
  const double k = size.width / 160.0;
  Recall total;
  for (std::uint64_t seed = 10; seed < 20; ++seed) {
    std::vector<double> radii{2, 3, 4.5, 7, 10, 15, 22};
    for (double& r : radii) r *= k;
    const syn::CircleScene scene = syn::makeCircleScene(size, radii, 60, 2.0, seed);
    InterestRegions ir;
    const Recall r = score(ir.detect(scene.image), scene.circles, k);
    total.circles += r.circles;
    total.found += r.found;
    total.small += r.small;
    total.small_found += r.small_found;
    total.centre_error += r.centre_error;
    total.radius_error += r.radius_error;
  }
  const double recall = double(total.found) / total.circles;
  const double small = double(total.small_found) / total.small;
  std::printf(
      "[ %dx%d ] %d circles of r = %.0f-%.0f px over clutter, top 10 regions: recall %.2f (r <= %.0f px: %.2f), "
      "mean centre error %.2f px, mean radius error %.0f%%\n",
      size.width, size.height, total.circles, 2 * k, 22 * k, recall, 10 * k, small, total.centre_error / total.found,
      100 * total.radius_error / total.found);
  EXPECT_GE(recall, 0.8);
  EXPECT_GE(small, 0.7);
  EXPECT_LT(total.centre_error / total.found, 1.0 * k);
  EXPECT_LT(total.radius_error / total.found, 0.2);
}

TEST(InterestRegions, FindsDrawnCirclesOverClutter) {
  checkRecall(cv::Size(160, 120));
  checkRecall(cv::Size(320, 240));
}

TEST(InterestRegions, UnitWeightEdgesEqualTheImageOverload) {
  const syn::CircleScene scene = syn::makeCircleScene(cv::Size(160, 120), {4, 9, 16}, 40, 2.0, 4);
  CannyEdgeDetector canny;
  canny.detect(scene.image);
  std::vector<WeightedEdge> edges;
  for (const EdgePixel& e : canny.edges()) edges.push_back({float(e.u), float(e.v), edgeOrientation(e.gx, e.gy), 1.0f});
  InterestRegions a, b;
  const auto ra = a.detect(scene.image);
  const auto rb = b.detect(edges, scene.image.size());
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].centre, rb[i].centre);
    EXPECT_EQ(ra[i].radius, rb[i].radius);
  }
  // Weights scale the responses and leave the ranking unchanged.
  for (WeightedEdge& e : edges) e.weight = 3.0f;
  const auto rc = b.detect(edges, scene.image.size());
  ASSERT_EQ(rc.size(), ra.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_NEAR(rc[i].response, 3.0 * ra[i].response, 1e-5);
}

// Motion weights (§6.2, Fig. 6-4): a moving disc outranks static circles and clutter.
TEST(InterestRegions, AMovingCircleOutranksStaticClutterWithMotionWeights) {
  const cv::Size size(160, 120);
  const syn::CircleScene scene = syn::makeCircleScene(size, {6, 10, 14, 18}, 60, 0.0, 5);
  // A uniform disc of radius 9 px moving by (3, -2) px in front of the static scene.
  const int ss = 4;
  const Vec2 c1(40, 80), c2 = c1 + Vec2(3, -2);
  const double radius = 9;
  cv::Mat disc_tex(size.height * ss, size.width * ss, CV_8UC1, cv::Scalar(235));
  cv::Mat alpha(disc_tex.size(), CV_8UC1, cv::Scalar(0));
  cv::circle(alpha, cv::Point(int(size.width * ss / 2 * 16), int(size.height * ss / 2 * 16)), int(radius * ss * 16),
             cv::Scalar(255), cv::FILLED, cv::LINE_AA, 4);
  auto discMap = [&](const Vec2& c) {  // image pixel → sprite pixel, the sprite's centre at c
    Mat3 G = Mat3::Identity();
    G(0, 0) = G(1, 1) = ss;
    G(0, 2) = (size.width * ss / 2.0) - ss * c.x();
    G(1, 2) = (size.height * ss / 2.0) - ss * c.y();
    return G;
  };
  std::vector<syn::Layer> l1{syn::Layer{scene.image, cv::Mat(), Mat3::Identity()},
                             syn::Layer{disc_tex, alpha, discMap(c1)}};
  std::vector<syn::Layer> l2{syn::Layer{scene.image, cv::Mat(), Mat3::Identity()},
                             syn::Layer{disc_tex, alpha, discMap(c2)}};
  cv::Mat prev = syn::render(l1, size), next = syn::render(l2, size);
  Rng rng(6);
  syn::addNoise(prev, 1.5, rng);
  syn::addNoise(next, 1.5, rng);

  InterestRegions ir;
  auto rankOfDisc = [&](const std::vector<InterestRegion>& regions) {
    for (std::size_t i = 0; i < regions.size(); ++i) {
      if ((regions[i].centre - c1).norm() < 3.0 && std::abs(regions[i].radius / radius - 1.0) < 0.35) return int(i);
    }
    return -1;
  };
  const int unweighted = rankOfDisc(ir.detect(prev));
  AffineMotionModel model;
  const MotionEstimate& est = model.estimate(prev, next);
  ASSERT_EQ(est.status, Status::ok);
  const auto& weighted = ir.detect(est.edges, size);
  const int rank = rankOfDisc(weighted);
  auto onDisc = [&](const InterestRegion& r) { return (r.centre - c1).norm() < radius + 4.0; };
  const auto& plain = ir.detect(prev);
  const int static_plain = int(std::count_if(plain.begin(), plain.end(), [&](const auto& r) { return !onDisc(r); }));
  const auto& weighted2 = ir.detect(est.edges, size);
  const int static_weighted =
      int(std::count_if(weighted2.begin(), weighted2.end(), [&](const auto& r) { return !onDisc(r); }));
  std::printf(
      "[ motion weights ] moving disc: rank %d with w = 1 (%d of the top 10 elsewhere), rank %d with motion "
      "weights (%d of the top 10 elsewhere)\n",
      unweighted, static_plain, rank, static_weighted);
  EXPECT_GE(static_plain, 5);  // with w = 1 the static circles and clutter compete
  EXPECT_EQ(rank, 0);          // with motion weights the moving disc is the strongest region
  EXPECT_EQ(static_weighted, 0);
}

TEST(InterestRegions, BadInputGivesNoRegions) {
  InterestRegions ir;
  EXPECT_TRUE(ir.detect(cv::Mat()).empty());
  EXPECT_TRUE(ir.detect(cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 0))).empty());
  EXPECT_TRUE(ir.detect(cv::Mat(120, 160, CV_32FC1, cv::Scalar(0))).empty());
  EXPECT_TRUE(ir.detect(std::vector<WeightedEdge>{{1, 1, 0, 1}}, cv::Size(0, 0)).empty());
  // Edges outside the image, with NaN or non-positive weights, do not vote.
  const std::vector<WeightedEdge> junk{{-5, 10, 0, 1},   {10, 500, 0, 1}, {50, 50, NAN, 1},
                                       {50, 50, 0, NAN}, {50, 50, 0, -1}, {50, 50, 0, 0}};
  EXPECT_TRUE(ir.detect(junk, cv::Size(160, 120)).empty());
  EXPECT_TRUE(ir.detect(cv::Mat(120, 160, CV_8UC1, cv::Scalar(77))).empty());  // no edges
}

TEST(InterestRegions, DoesNotAllocateAfterTheFirstImage) {
  const syn::CircleScene a = syn::makeCircleScene(cv::Size(160, 120), {4, 9, 16}, 60, 2.0, 7);
  const syn::CircleScene b = syn::makeCircleScene(cv::Size(160, 120), {3, 12, 20}, 60, 2.0, 8);
  InterestRegions ir;
  ir.detect(a.image);
  domo::test::AllocationCounter count;
  ir.detect(b.image);
  ir.detect(a.image);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(InterestRegionParams, ValidateNamesTheBadField) {
  InterestRegionParams p;
  p.scales = 0;
  EXPECT_THROW(InterestRegions{p}, std::invalid_argument);
  p = InterestRegionParams{};
  p.max_radius = 1.0;
  try {
    InterestRegions ir(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_radius"), std::string::npos);
  }
}

}  // namespace
}  // namespace domo::vision
