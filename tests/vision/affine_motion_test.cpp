#include "domo/vision/affine_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "allocation_counter.hpp"
#include "domo/vision/synthetic_scene.hpp"
#include "vision_test_util.hpp"

namespace domo::vision {
namespace {

namespace syn = synthetic;

Mat23 aboutCentre(double angle, double scale, double shear, Vec2 t, cv::Size size) {
  // prev → next: x' = c + S R (x − c) + t, with a shear along u.
  Mat2 R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  Mat2 Sh;
  Sh << 1.0, shear, 0.0, 1.0;
  const Mat2 L = scale * R * Sh;
  const Vec2 c(0.5 * (size.width - 1), 0.5 * (size.height - 1));
  Mat23 A;
  A.leftCols<2>() = L;
  A.col(2) = c + t - L * c;
  return A;
}

Mat23 translation(double du, double dv) {
  Mat23 A = identityAffine();
  A(0, 2) = du;
  A(1, 2) = dv;
  return A;
}

struct Case {
  const char* name;
  Mat23 A;
};

TEST(AffineMotionModel, RecoversBackgroundAffineAndWeightsForeground) {
  const cv::Size size(160, 120);
  const Case cases[] = {
      {"translation", translation(2.3, -1.6)},
      {"rotation", aboutCentre(2.0 * M_PI / 180, 1.0, 0.0, Vec2(0.4, 0.3), size)},
      {"scale", aboutCentre(0.0, 1.03, 0.0, Vec2(-0.5, 0.2), size)},
      {"shear", aboutCentre(0.0, 1.0, 0.03, Vec2(0.7, -0.4), size)},
  };
  AffineMotionModel model;
  int seed = 11;
  for (const Case& c : cases) {
    syn::MovingDisc disc;
    disc.centre = Vec2(108, 52);
    disc.radius = 16;
    disc.motion = translation(-3.0, 2.5);  // the object moves on its own
    const syn::AffinePair pair = syn::makeAffinePair(size, c.A, {disc}, 1.5, std::uint64_t(seed++));
    const MotionEstimate& est = model.estimate(pair.prev, pair.next);
    ASSERT_EQ(est.status, Status::ok) << c.name << ": " << est.message;
    const double epe = affineEndpointError(est.A, c.A, size.width, size.height);
    // The object's region in either frame: prev edges it covers or is about to cover.
    const cv::Mat fg = test::dilate(pair.disc_prev[0] | pair.disc_next[0], 2);
    const auto s = test::scoreSaliency(est, fg, model.params().salient_threshold);
    std::printf("[ %-11s ] edges %zu matched %d inliers %d fits %d | EPE %.3f px | top-%d precision %.2f, "
                "fg recall %.2f, bg false rate %.3f, mean weight fg %.2f bg %.2f px\n",
                c.name, est.edges.size(), est.matched, est.inliers, est.iterations, epe, s.salient, s.precision,
                s.recall, s.false_rate, s.mean_inside, s.mean_outside);
    EXPECT_LT(epe, 0.2) << c.name;
    EXPECT_EQ(s.salient, model.params().top_n) << c.name;
    EXPECT_GE(s.precision, 0.9) << c.name;
    EXPECT_GT(s.mean_inside, 4.0 * s.mean_outside) << c.name;
  }
}

}  // namespace
}  // namespace domo::vision
