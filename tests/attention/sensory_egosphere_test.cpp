#include "domo/attention/sensory_egosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "domo/core/random.hpp"

namespace domo::attention {
namespace {

const Vec3 kEyes(0.02, 0.0, 0.62);  // an eye midpoint in {W}

TEST(EgoSphereFrame, ProjectsWorldPointsAsSection63) {
  const EgoSphereFrame frame(kEyes);
  // Straight ahead, to the left, up: θ yaw (+ left), φ pitch (+ up), r the distance.
  SesPoint s = frame.fromWorld(kEyes + Vec3(2.0, 0.0, 0.0));
  EXPECT_NEAR(s.theta, 0.0, 1e-15);
  EXPECT_NEAR(s.phi, 0.0, 1e-15);
  EXPECT_NEAR(s.r, 2.0, 1e-15);
  s = frame.fromWorld(kEyes + Vec3(0.0, 0.5, 0.0));
  EXPECT_NEAR(s.theta, M_PI / 2, 1e-15);
  EXPECT_NEAR(s.phi, 0.0, 1e-15);
  s = frame.fromWorld(kEyes + Vec3(1.0, -1.0, std::sqrt(2.0)));
  EXPECT_NEAR(s.theta, -M_PI / 4, 1e-15);
  EXPECT_NEAR(s.phi, M_PI / 4, 1e-15);
  EXPECT_NEAR(s.r, 2.0, 1e-15);
  s = frame.fromWorld(kEyes);
  EXPECT_EQ(s.r, 0.0);
  EXPECT_TRUE(s.finite());
}

TEST(EgoSphereFrame, WorldRoundTrip) {
  const EgoSphereFrame frame(kEyes);
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 x = rng.uniformInBox(Vec3(-2, -2, -1), Vec3(2, 2, 2));
    EXPECT_LT((frame.toWorld(frame.fromWorld(x)) - x).norm(), 1e-12);
  }
}

Iso3 cameraPose(Rng& rng) {
  // A camera near the eyes (inside the 500 mm sphere), looking roughly forward.
  Iso3 T = Iso3::Identity();
  // {C}: z forward = +x_W, x right = −y_W, y down = −z_W.
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.linear() = Eigen::AngleAxisd(rng.uniform(-0.6, 0.6), Vec3::UnitZ()) *
               Eigen::AngleAxisd(rng.uniform(-0.4, 0.4), Vec3::UnitY()) * R;
  T.translation() = kEyes + Vec3(rng.uniform(-0.03, 0.03), rng.uniform(-0.05, 0.05), rng.uniform(-0.03, 0.03));
  return T;
}

TEST(EgoSphereFrame, PixelsOfUnknownDepthLieOnThe500mmSphereAndOnTheirRay) {
  const EgoSphereFrame frame(kEyes);
  const vision::PinholeCamera camera;
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const Iso3 T_W_C = cameraPose(rng);
    const Vec2 px(rng.uniform(0, 320), rng.uniform(0, 240));
    const auto s = frame.fromPixel(px, camera, T_W_C, 0.5);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(s->r, 0.5, 1e-12);  // §6.3: r = 500 mm
    const auto back = frame.toPixel(*s, camera, T_W_C);
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - px).norm(), 1e-8);  // the point stays on the pixel's ray
  }
  // A camera outside the sphere looking away from it sees no point of it.
  Iso3 far = Iso3::Identity();
  far.translation() = kEyes + Vec3(0, 0, 2.0);  // 2 m above, optical axis along +z_W
  EXPECT_FALSE(frame.fromPixel(Vec2(160, 120), camera, far, 0.5).has_value());
  EXPECT_FALSE(frame.fromPixel(Vec2(NAN, 120), camera, cameraPose(rng), 0.5).has_value());
}

TEST(SensoryEgoSphere, FeaturesTimeOutAfterOneSecond) {
  SensoryEgoSphere ses(EgoSphereParams{kEyes});
  const FeatureId face = ses.addFeature("face");
  EXPECT_EQ(ses.feature(face, 0.0).status, Status::no_estimate);  // never seen
  ASSERT_TRUE(ses.update(face, SesPoint{0.2, 0.1, 1.5}, 10.0));
  EXPECT_EQ(ses.feature(face, 10.0).status, Status::ok);
  EXPECT_EQ(ses.feature(face, 10.99).status, Status::ok);
  EXPECT_EQ(ses.feature(face, 11.0).status, Status::ok);       // exactly the timeout: still there
  EXPECT_EQ(ses.feature(face, 11.001).status, Status::stale);  // §6.3.1: removed after 1 s
  EXPECT_EQ(ses.feature(face, 11.001).stamp, 10.0);            // stamped with the last detection
  EXPECT_FALSE(ses.active(face, 12.0));
  // A detection re-triggers the monostable.
  ASSERT_TRUE(ses.update(face, SesPoint{0.2, 0.1, 1.5}, 10.8));
  EXPECT_TRUE(ses.active(face, 11.7));
}

TEST(SensoryEgoSphere, LocationsAreLowPassFiltered) {
  EgoSphereParams p{kEyes};
  p.filter_time_constant = 0.1;
  SensoryEgoSphere ses(p);
  const FeatureId hand = ses.addFeature("hand");
  const SesPoint a{0.0, 0.0, 1.0}, b{0.0, 0.0, 2.0};  // straight ahead at 1 m, then at 2 m
  ses.update(hand, a, 0.0);
  EXPECT_NEAR(ses.feature(hand, 0.0).value.r, 1.0, 1e-12);  // a new feature starts at its detection
  // One step of τ: the first-order filter covers 1 − e⁻¹ of the jump.
  ses.update(hand, b, 0.1);
  EXPECT_NEAR(ses.feature(hand, 0.1).value.r, 1.0 + (1.0 - std::exp(-1.0)), 1e-12);
  for (int i = 2; i <= 30; ++i) ses.update(hand, b, 0.1 * i);
  EXPECT_NEAR(ses.feature(hand, 3.0).value.r, 2.0, 1e-9);
  // A momentary false detection moves the location only a little.
  ses.update(hand, SesPoint{0.8, 0.0, 2.0}, 3.02);
  EXPECT_LT(std::abs(ses.feature(hand, 3.02).value.theta), 0.2);
  // After a timeout the filter restarts at the new detection instead of blending with old data.
  ses.update(hand, SesPoint{-0.5, 0.3, 1.2}, 5.0);
  const SesPoint now = ses.feature(hand, 5.0).value;
  EXPECT_NEAR(now.theta, -0.5, 1e-12);
  EXPECT_NEAR(now.phi, 0.3, 1e-12);
  EXPECT_NEAR(now.r, 1.2, 1e-12);
}

TEST(SensoryEgoSphere, DetectionsFromWorldPointsAndPixels) {
  SensoryEgoSphere ses(EgoSphereParams{kEyes});
  const FeatureId tip = ses.addFeature("tip");
  const FeatureId fiducial = ses.addFeature("fiducial");
  ASSERT_TRUE(ses.updateWorld(tip, kEyes + Vec3(0.5, 0.5, 0.0), 1.0));
  EXPECT_NEAR(ses.feature(tip, 1.0).value.theta, M_PI / 4, 1e-12);
  Rng rng(4);
  const Iso3 T_W_C = cameraPose(rng);
  const vision::PinholeCamera camera;
  ASSERT_TRUE(ses.updatePixel(fiducial, Vec2(100, 80), camera, T_W_C, 1.0));
  const auto f = ses.feature(fiducial, 1.0);
  EXPECT_NEAR(f.value.r, 0.5, 1e-12);
  const auto px = ses.frame().toPixel(f.value, camera, T_W_C);
  ASSERT_TRUE(px.has_value());
  EXPECT_LT((*px - Vec2(100, 80)).norm(), 1e-8);
}

TEST(SensoryEgoSphere, RejectsBadDetectionsAndNames) {
  SensoryEgoSphere ses(EgoSphereParams{kEyes});
  const FeatureId face = ses.addFeature("face");
  EXPECT_FALSE(ses.update(face, SesPoint{NAN, 0, 1}, 0.0));
  EXPECT_FALSE(ses.update(face, SesPoint{0, 0, -1}, 0.0));
  EXPECT_FALSE(ses.update(face, SesPoint{0, 0, 1}, NAN));
  EXPECT_FALSE(ses.update(7, SesPoint{0, 0, 1}, 0.0));
  EXPECT_FALSE(ses.update(-1, SesPoint{0, 0, 1}, 0.0));
  EXPECT_FALSE(ses.updateWorld(face, Vec3(NAN, 0, 0), 0.0));
  EXPECT_EQ(ses.feature(face, 0.0).status, Status::no_estimate);  // nothing was recorded
  EXPECT_EQ(ses.feature(99, 0.0).status, Status::no_estimate);
  EXPECT_THROW(ses.addFeature("face"), std::invalid_argument);
  EXPECT_THROW(ses.addFeature(""), std::invalid_argument);
  EXPECT_EQ(ses.findFeature("face"), face);
  EXPECT_FALSE(ses.findFeature("hand").has_value());
  EXPECT_EQ(ses.featureName(face), "face");
  EgoSphereParams p{kEyes};
  p.max_features = 1;
  SensoryEgoSphere small(p);
  small.addFeature("a");
  EXPECT_THROW(small.addFeature("b"), std::invalid_argument);
  p = EgoSphereParams{kEyes};
  p.feature_timeout = 0.0;
  EXPECT_THROW(SensoryEgoSphere{p}, std::invalid_argument);
}

TEST(SensoryEgoSphere, UpdatesAndReadsDoNotAllocate) {
  SensoryEgoSphere ses(EgoSphereParams{kEyes});
  const FeatureId face = ses.addFeature("face");
  const GazeWriterId watch = ses.gaze().addWriter("WatchFace", 1.0);
  const vision::PinholeCamera camera;
  Rng rng(5);
  const Iso3 T_W_C = cameraPose(rng);
  domo::test::AllocationCounter count;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.01 * i;
    ses.updatePixel(face, Vec2(150 + i % 7, 100), camera, T_W_C, t);
    ses.feature(face, t);
    ses.requestGazeAt(watch, face, t, 0.5);
    ses.gaze().arbitrate(t);
  }
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(SensoryEgoSphere, GazeRequestsNeedAnActiveFeature) {
  SensoryEgoSphere ses(EgoSphereParams{kEyes});
  const FeatureId face = ses.addFeature("face");
  const GazeWriterId watch = ses.gaze().addWriter("WatchFace", 1.0);
  EXPECT_FALSE(ses.requestGazeAt(watch, face, 0.0));  // never seen
  ses.update(face, SesPoint{0.3, -0.1, 1.0}, 0.0);
  EXPECT_TRUE(ses.requestGazeAt(watch, face, 0.5));
  const auto x = ses.gaze().arbitrate(0.5);
  ASSERT_EQ(x.status, Status::ok);
  EXPECT_NEAR(x.value.theta, 0.3, 1e-12);
  EXPECT_FALSE(ses.requestGazeAt(watch, face, 1.5));  // timed out
  EXPECT_EQ(ses.gaze().arbitrate(1.5).status, Status::no_estimate);
}

}  // namespace
}  // namespace domo::attention
